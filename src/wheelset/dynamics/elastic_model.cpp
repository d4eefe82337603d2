#include "wheelset/dynamics/elastic_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"
#include "wheelset/core/trig.hpp"
#include "wheelset/geometry/contact_search.hpp"

namespace wheelset::dynamics {

using Eigen::Vector3d;

double hunt_crossley_alpha(double e, double v) {
  if (!(e > 0 && e <= 1))
    throw InputError(fmt::format("elastic contact restitution coefficient must be in (0, 1], got {}", e));
  require_positive(v, "elastic contact impact velocity", "m/s");
  if (e == 1) return 0;
  // f(x) = x (1 + e) - ln(1 + x) + ln(1 - e x), x = alpha v: f ~ x^2 (1 - e^2)/2 > 0 near 0, -> -inf at x -> 1/e.
  auto f = [e](double x) { return x * (1 + e) - std::log1p(x) + std::log1p(-e * x); };
  const double hi = (1 - 1e-15) / e;
  double lo = 1e-6 * (1 - e);
  while (f(lo) <= 0) lo *= 0.5;
  const core::RootResult r = core::brent(f, lo, hi, 1e-15 * hi, 400);
  WHEELSET_ASSERT(r.converged);
  return r.x / v;
}

ElasticModel::ElasticModel(ModelConfig config, std::shared_ptr<const geometry::WheelsetTrack> profiles,
                           track::Track track)
    : config_(std::move(config)),
      profiles_(std::move(profiles)),
      gaps_(profiles_),
      track_(std::move(track)),
      kalker_(config_.contact.elastic.nu) {
  check_body(config_);
  require_positive(config_.contact.stiffness_scale, "elastic contact stiffness scale", "");
  alpha_ = hunt_crossley_alpha(config_.contact.restitution, config_.contact.impact_velocity);
  inputs_ = {config_.speed, config_.loads, config_.contact.normal_tolerance};
  check_inputs(inputs_);
  law_ = contact::make_creep_law(config_.contact.law);
  r0_ = profiles_->r0_mean();
  flange_threshold_ = geometry::SearchOptions{}.flange_angle_threshold;
  for (int i = 0; i < 2; ++i) {
    const core::Side s = core::side_of(i);
    const profile::Profile& w = profiles_->input().wheel[static_cast<std::size_t>(i)];
    try {
      const profile::WheelFeatures f = profile::wheel_features(w, 0.0);
      max_angle_t_[i] = f.max_flange_angle_t;
      crown_t_[i] = f.flange_tip_t;
    } catch (const InputError&) {  // a flangeless wheel: its inner end stands in
      max_angle_t_[i] = crown_t_[i] = w.curve().t_min();
    }
    crown_Y_[i] = profiles_->wheel_Y(s, crown_t_[i]);
    profile::CurveHint h;
    crown_rho_[i] = profiles_->wheel(s, crown_Y_[i], h).rho;
  }
}

double ElasticModel::axle_load() const {
  const Loads& L = config_.loads;
  const double P = L.mode == LoadMode::cg ? L.cg_vertical : L.wheel_left + L.wheel_right;
  return P + config_.inertia.mass * gravity;
}

bool ElasticModel::evaluate(const Inputs& in, double t, const double* x, double* dxdt, ElasticEvaluation& e) const {
  const bool flex = config_.rails.flexible;
  for (int i = 0; i < state_size(); ++i)
    if (!std::isfinite(x[i])) return false;
  const double yr[2] = {flex ? x[eRailL] : 0.0, flex ? x[eRailR] : 0.0};
  const double yrd[2] = {flex ? x[eRailLd] : 0.0, flex ? x[eRailRd] : 0.0};
  const Inertia& I = config_.inertia;
  const ContactModel& C = config_.contact;
  const double m = I.mass, Ix = I.roll_inertia, Iz = I.yaw_inertia, Iy = I.spin_inertia;
  const double Iy_gyro = config_.terms.gyroscopic ? Iy : 0.0;
  const double V = in.speed;
  const double y = x[eY], yd = x[eYd], z = x[eZ], zd = x[eZd], phi = x[ePhi], phid = x[ePhid];
  const double psi = x[ePsi], psid = x[ePsid], beta = x[eBeta];
  const TrackMotion tm = track_motion(track_, V, t);
  const Frame f = frame_of(psi, phi);
  const AppliedLoads ext = applied_loads(in, config_.suspension, m, r0_, f, tm, t, y, yd, z, zd, psid, phid);
  const Vector3d e3(0, 0, 1);
  const double omega2 = V / r0_ + beta;
  const Vector3d omega_F = tm.omega_T + psid * e3 + phid * f.e1;
  const Vector3d omega_abs = omega_F + (omega2 - omega_F.dot(f.e2p)) * f.e2p;
  const Vector3d v_cg = Vector3d(V, 0, 0) + tm.omega_T.cross(Vector3d(0, y, r0_ + z)) + Vector3d(0, yd, zd);
  // Each wheel's gap is searched relative to its own rail: the wheelset displaced by y - y_r,i.
  geometry::Pose pose{y, r0_ + z, phi, psi};
  const double Es = C.elastic.contact_modulus();

  Vector3d F = ext.F, M = ext.M;
  Vector3d wheel_force[2] = {Vector3d::Zero(), Vector3d::Zero()};
  double elastic_energy = 0;
  e.patches = 0;
  e.non_hertzian = 0;
  e.lateral_total = e.yaw_total = 0;
  for (int i = 0; i < 2; ++i) {
    const core::Side side = core::side_of(i);
    const double s = i == 0 ? 1.0 : -1.0;
    // The rail's place in the track frame (rolled by the cross level): its irregularity (docs/model.md §5.10) and,
    // on flexible rails, its deflection from there; its velocity (0, v_y, v_z) from both.
    const track::RailOffset irr = track_.rail(i, V * t);
    const double rail_vy = yrd[i] + V * irr.dy, rail_vz = V * irr.dz;
    pose.y = y - yr[i] - irr.y;
    pose.h = r0_ + z - irr.z;
    const geometry::WheelGap wg = gaps_.find(side, pose, {f.cph, f.sph, f.cps, f.sps});
    if (wg.count == 0) return false;  // the wheel is off its rail's profile
    e.height[i] = wg.point[0].gap;
    e.N[i] = 0;
    e.flange_t[i] = std::numeric_limits<double>::quiet_NaN();
    e.tip_height[i] = pose.h + crown_Y_[i] * f.sph - crown_rho_[i] * f.cph;
    double deepest_flange = 0;
    for (int k = 0; k < wg.count; ++k) {
      const geometry::GapPoint& g = wg.point[static_cast<std::size_t>(k)];
      if (!(g.gap < 0)) continue;
      Patch& P = e.patch[static_cast<std::size_t>(e.patches++)];
      P = Patch{};
      P.wheel = i;
      P.point = g;
      // Normal approach from the vertical overlap (to first order in the overlap), its rate from the gap's.
      const double cosg = 1 / std::sqrt(1 + g.eta_d1 * g.eta_d1);
      const double gap_rate = g.G_y * (yd - rail_vy) + g.G_h * (zd - rail_vz) + g.G_phi * phid + g.G_psi * psid;
      P.penetration = -g.gap * cosg;
      P.penetration_rate = -gap_rate * cosg;
      P.angle = std::atan(s * g.eta_d1);
      P.flange = P.angle >= flange_threshold_;
      P.wheel_t = profiles_->wheel_t(side, g.Y);
      P.rail_t = profiles_->rail_local(side, g.u);
      // Hertz: A from the wheel's rolling curvature cos(delta_w)/rho, B from the transverse curvatures (convex > 0).
      const double w1 = 1 + g.rho_d1 * g.rho_d1, r1 = 1 + g.eta_d1 * g.eta_d1;
      const double A = 0.5 / (g.rho * std::sqrt(w1));
      double B = 0.5 * (-g.rho_d2 / (w1 * std::sqrt(w1)) - g.eta_d2 / (r1 * std::sqrt(r1)));
      if (!(B > 1e-3 * A)) {  // conformal (a worn throat): outside Hertz's theory, held at a flat ellipse
        B = 1e-3 * A;
        P.hertzian = false;
        ++e.non_hertzian;
      }
      const contact::HertzCoefficients hc = hertz_->at(std::max(A, B) / std::min(A, B));
      // delta = C_d N^(2/3): c^3 = 3N/(4E*(A+B)), major = m c, delta = 3 N K/(2 pi major E*).
      const double Cd = 3 * hc.K / (2 * std::numbers::pi * hc.m * Es) * std::cbrt(4 * Es * (A + B) / 3);
      const double q = P.penetration / Cd;
      P.N_elastic = C.stiffness_scale * q * std::sqrt(q);
      P.N = std::max(0.0, P.N_elastic * (1 + alpha_ * P.penetration_rate));
      elastic_energy += 0.4 * P.N_elastic * P.penetration;
      const double c = std::cbrt(3 * P.N / (4 * Es * (A + B)));  // the ellipse of the physical modulus
      P.a = (A <= B ? hc.m : hc.n) * c;
      P.b = (A <= B ? hc.n : hc.m) * c;
      // Contact axes: t1 along the wheel circle's tangent at theta, t2 = n x t1.
      const Vector3d& n = g.n;
      const core::SinCos tc = core::sincos_small(g.theta);
      const double st = tc.s, ct = tc.c;
      Vector3d t1 = ct * f.e1 + st * f.e3p;
      t1 = (t1 - t1.dot(n) * n).normalized();
      const Vector3d t2 = n.cross(t1);
      // Relative to the rail's material, which a flexible rail's deflection moves and an irregularity does not (the
      // irregularity's rate enters the penetration rate above: the rail's surface under the moving wheel).
      const Vector3d v = v_cg + omega_abs.cross(g.p) - Vector3d(0, yrd[i], 0);
      P.xi = v.dot(t1) / V;
      P.eta = v.dot(t2) / V;
      P.spin = C.spin_creep ? omega_abs.dot(n) / V : 0.0;
      contact::ContactInput ci;
      ci.N = P.N;
      ci.a = P.a;
      ci.b = P.b;
      ci.elastic = C.elastic;
      ci.mu = P.flange ? C.mu_flange : C.mu_tread;
      ci.speed = V;
      contact::CreepForce cf;
      if (ci.mu > 0 && P.N > 0) {
        const contact::KalkerCoefficients kc = kalker_.at(P.a / P.b);
        ci.kalker = &kc;
        cf = law_->evaluate({P.xi, P.eta, P.spin}, ci);
      }
      P.Fx = cf.Fx;
      P.Fy = cf.Fy;
      P.Mz = C.spin_moment ? cf.Mz : 0.0;
      P.force = P.N * n + P.Fx * t1 + P.Fy * t2;
      const Vector3d Mc = g.p.cross(P.force) + P.Mz * n;
      F += P.force;
      M += Mc;
      e.lateral_total += P.force.y();
      e.yaw_total += Mc.z();
      wheel_force[i] += P.force;
      e.N[i] += P.N;
      if (P.flange && P.penetration > deepest_flange) {
        deepest_flange = P.penetration;
        e.flange_t[i] = P.wheel_t;
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? 1.0 : -1.0;
    e.L[i] = -s * wheel_force[i].y();
    e.V[i] = wheel_force[i].z();
    e.LV[i] = e.V[i] > 0 ? e.L[i] / e.V[i] : 0.0;
  }
  // The Euler equations of the axisymmetric body (docs/model.md §5.3), with the frame rates and the track's.
  const double psid_e = psid + tm.omega_T.z(), phid_e = phid + tm.cant_rate;
  e.spin_rate = omega2;
  e.ydd = (F.y() + ext.g_lat) / m;
  e.zdd = (F.z() + ext.g_vert) / m;
  e.phidd = (M.dot(f.e1) - Ix * psid_e * psid_e * f.sph * f.cph + Iy_gyro * omega2 * psid_e * f.cph) / Ix -
            tm.cant_acc * f.cps;
  e.psidd = in.loads.hold_yaw ? 0.0
                               : (M.dot(f.e3p) + 2 * Iz * psid_e * phid_e * f.sph - Iy_gyro * omega2 * phid_e -
                                  Iz * f.cph * tm.omega_Tz_rate) / (Iz * f.cph);
  e.betad = M.dot(f.e2p) / Iy;
  dxdt[eY] = yd;
  dxdt[eYd] = e.ydd;
  dxdt[eZ] = zd;
  dxdt[eZd] = e.zdd;
  dxdt[ePhi] = phid;
  dxdt[ePhid] = e.phidd;
  dxdt[ePsi] = psid;
  dxdt[ePsid] = e.psidd;
  dxdt[eBeta] = e.betad;
  if (flex) {
    const Rails& R = config_.rails;
    for (int i = 0; i < 2; ++i) {  // each rail takes minus its wheel's lateral contact force
      e.rail_acc[i] = (-wheel_force[i].y() - R.damping * yrd[i] - R.stiffness * yr[i]) / R.mass;
      elastic_energy += 0.5 * R.mass * yrd[i] * yrd[i] + 0.5 * R.stiffness * yr[i] * yr[i];
    }
    dxdt[eRailL] = yrd[0];
    dxdt[eRailLd] = e.rail_acc[0];
    dxdt[eRailR] = yrd[1];
    dxdt[eRailRd] = e.rail_acc[1];
  }
  const double omega3 = psid * f.cph;
  e.energy = 0.5 * m * (yd * yd + zd * zd) + 0.5 * Ix * phid * phid + 0.5 * Iz * omega3 * omega3 +
             0.5 * Iy * omega2 * omega2 + m * gravity * z + ext.P_potential + ext.suspension_energy + elastic_energy;
  return true;
}

}  // namespace wheelset::dynamics
