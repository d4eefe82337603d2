#include "wheelset/dynamics/body.hpp"

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/model.hpp"

namespace wheelset::dynamics {

using Eigen::Vector3d;

void check_body(const ModelConfig& c) {
  const Inertia& in = c.inertia;
  require_positive(in.mass, "wheelset mass", "kg");
  require_positive(in.roll_inertia, "wheelset roll inertia", "kg m^2");
  require_positive(in.yaw_inertia, "wheelset yaw inertia", "kg m^2");
  require_positive(in.spin_inertia, "wheelset spin inertia", "kg m^2");
  // mu = 0 is allowed: a frictionless contact (no creep forces), used by the energy reference tests.
  require_non_negative(c.contact.mu_tread, "tread friction coefficient", "");
  require_non_negative(c.contact.mu_flange, "flange friction coefficient", "");
  const Suspension& s = c.suspension;
  require_non_negative(s.longitudinal_stiffness, "suspension longitudinal stiffness", "N/m");
  require_non_negative(s.longitudinal_damping, "suspension longitudinal damping", "N s/m");
  require_non_negative(s.lateral_stiffness, "suspension lateral stiffness", "N/m");
  require_non_negative(s.lateral_damping, "suspension lateral damping", "N s/m");
  require_positive(s.half_spacing, "suspension half spacing", "m");
  if (c.rails.flexible) {
    require_positive(c.rails.mass, "rail effective mass", "kg");
    require_positive(c.rails.stiffness, "rail lateral stiffness", "N/m");
    require_non_negative(c.rails.damping, "rail lateral damping", "N s/m");
  }
}

Frame frame_of(double psi, double phi) {
  const double cps = std::cos(psi), sps = std::sin(psi), cph = std::cos(phi), sph = std::sin(phi);
  const Vector3d e2(-sps, cps, 0), e3(0, 0, 1);
  return {Vector3d(cps, sps, 0), cph * e2 + sph * e3, -sph * e2 + cph * e3, cps, sps, cph, sph};
}

TrackMotion track_motion(const track::Track& track, double V, double t) {
  const track::TrackPoint tp = track.at(V * t);
  const track::Track::Roll c = track.cross_level_roll(V * t);  // zero on smooth rails
  TrackMotion m;
  m.kap = tp.curvature;
  m.cse = std::cos(tp.cant + c.angle);
  m.sse = std::sin(tp.cant + c.angle);
  m.cant_rate = V * (tp.dcant_ds + c.d);  // d(phi_se)/dt
  m.cant_acc = V * V * c.dd;
  m.cross_level = c.angle;
  const double kV_rate = V * V * tp.dcurvature_ds;  // d(kappa V)/dt at constant V
  m.omega_T = Vector3d(m.cant_rate, m.kap * V * m.sse, -m.kap * V * m.cse);
  m.omega_Tz_rate = -kV_rate * m.cse + m.kap * V * m.sse * m.cant_rate;  // d(omega_T,z)/dt
  return m;
}

AppliedLoads applied_loads(const Inputs& in, const Suspension& S, double m, double r0, const Frame& f,
                           const TrackMotion& tm, double t, double y, double yd, double z, double zd, double psid,
                           double phid) {
  const double V = in.speed;
  const Vector3d e3(0, 0, 1);
  AppliedLoads a;
  // Moments reach the axle through its bearings, which carry no torque about the axle: an applied yaw moment acts
  // about z_T with its axle component removed.
  const Loads& L = in.loads;
  const double rise = L.lateral_force_rise_time > 0 ? std::clamp(t / L.lateral_force_rise_time, 0.0, 1.0) : 1.0;
  a.F = Vector3d(0, L.lateral_force * rise + L.lateral_force_rate * t, 0);
  a.M = L.yaw_moment * (e3 - e3.dot(f.e2p) * f.e2p);
  if (L.mode == LoadMode::cg) {  // a constant vertical load at the cg is conservative: potential P z
    // Vertical in the design track frame: the body above does not roll with the cross level of the rails.
    a.F.y() -= L.cg_vertical * std::sin(tm.cross_level);
    a.F.z() -= L.cg_vertical * std::cos(tm.cross_level);
    a.P_potential = L.cg_vertical * z;
  } else {
    const double P[2] = {L.wheel_left, L.wheel_right};
    for (int i = 0; i < 2; ++i) {
      const double s = i == 0 ? 1.0 : -1.0;
      const Vector3d Fj = -P[i] * f.e3p, pj = s * L.journal_half_spacing * f.e2p;
      a.F += Fj;
      a.M += pj.cross(Fj);
    }
  }
  // Primary suspension: lateral spring-dampers at the cg, longitudinal ones at the journals +-b e2' acting along
  // x_T on the journals' longitudinal displacement -s b sin(psi) cos(phi).
  if (S.enabled) {
    a.F.y() -= 2 * (S.lateral_stiffness * y + S.lateral_damping * yd);
    a.suspension_energy += S.lateral_stiffness * y * y;
    const Vector3d e2p_rate = (psid * e3 + phid * f.e1).cross(f.e2p);
    for (int i = 0; i < 2; ++i) {
      const double s = i == 0 ? 1.0 : -1.0;
      const Vector3d pj = s * S.half_spacing * f.e2p;
      const double dx = pj.x(), dxd = s * S.half_spacing * e2p_rate.x();
      const Vector3d Fj(-S.longitudinal_stiffness * dx - S.longitudinal_damping * dxd, 0, 0);
      a.F += Fj;
      a.M += pj.cross(Fj);
      a.suspension_energy += 0.5 * S.longitudinal_stiffness * dx * dx;
    }
  }
  // Gravity and the track frame's centripetal acceleration (docs/model.md §12.1, §12.9).
  // The frame's roll about x_T at w = cant_rate: the inertial forces -m (w' x rho + 2 w x rho' + w x (w x rho)) on
  // the cg at rho = (0, y, r0 + z) (§12.9).
  const double w = tm.cant_rate, wd = tm.cant_acc, h = r0 + z;
  a.g_lat = m * (tm.kap * V * V * tm.cse - gravity * tm.sse + wd * h + 2 * w * zd + w * w * y);
  a.g_vert = -m * (tm.kap * V * V * tm.sse + gravity * tm.cse + wd * y + 2 * w * yd - w * w * h);
  return a;
}

}  // namespace wheelset::dynamics
