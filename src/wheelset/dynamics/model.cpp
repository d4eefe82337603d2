#include "wheelset/dynamics/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/impact.hpp"

namespace wheelset::dynamics {

using Eigen::Vector3d;

double nadal_limit(double flange_angle, double mu) {
  const double t = std::tan(flange_angle);
  return (t - mu) / (1 + mu * t);
}

void check_inputs(const Inputs& in) {
  require_positive(in.speed, "forward speed", "m/s");
  require_positive(in.normal_tolerance, "normal-force tolerance", "");
  const Loads& l = in.loads;
  require_non_negative(l.cg_vertical, "cg vertical load", "N");
  require_non_negative(l.wheel_left, "left wheel load", "N");
  require_non_negative(l.wheel_right, "right wheel load", "N");
  require_positive(l.journal_half_spacing, "journal half spacing", "m");
  require_finite(l.lateral_force, "external lateral force", "N");
  require_finite(l.lateral_force_rate, "external lateral force rate", "N/s");
  require_non_negative(l.lateral_force_rise_time, "external lateral force rise time", "s");
  require_finite(l.yaw_moment, "external yaw moment", "N m");
}

WheelsetModel::WheelsetModel(ModelConfig config, std::shared_ptr<const GeometrySource> geometry, track::Track track)
    : config_(std::move(config)),
      geometry_(std::move(geometry)),
      track_(std::move(track)),
      kalker_(config_.contact.elastic.nu) {
  WHEELSET_ASSERT(geometry_ != nullptr);
  check_body(config_);
  irregular_ = !track_.irregularity().empty();
  if (irregular_) {
    // The constraint z(u, psi), phi(u, psi) of the contact table holds the rails at their design gauge: it takes the
    // rails' common displacement (alignment, profile) and the cross level (the track frame's roll, track_motion),
    // not a lateral displacement of one rail against the other.
    const track::Irregularity& irr = track_.irregularity();
    if (irr.samples(0) != irr.samples(1))
      throw InputError(fmt::format(
          "track irregularity {}: the rigid constraint model (contact.normal = \"rigid\") takes alignment, profile "
          "and cross level, not gauge: its contact table holds the rails at their design gauge; gauge needs the "
          "elastic normal contact (contact.normal = \"elastic\"), or set irregularity.gauge = false "
          "(docs/model.md §5.10)",
          irr.describe()));
  }
  if (config_.contact.max_iterations < 1) throw InputError("normal-force iteration cap must be >= 1");
  if (!std::isnan(config_.contact.hop_tolerance))
    require_non_negative(config_.contact.hop_tolerance, "hop tolerance", "m");
  if (!(config_.contact.restitution >= 0 && config_.contact.restitution <= 1))
    throw InputError(fmt::format("restitution coefficient must be in [0, 1], got {}", config_.contact.restitution));
  inputs_ = {config_.speed, config_.loads, config_.contact.normal_tolerance};
  check_inputs(inputs_);
  law_ = contact::make_creep_law(config_.contact.law);
  r0_ = geometry_->nominal_radius();
  a0_ = geometry_->centred_half_spacing();
  limits_ = geometry_->limits();
  hop_tolerance_ = config_.contact.hop_tolerance;
  if (std::isnan(hop_tolerance_)) {  // the static Hertz approach of the centred tread contact at W/2 (docs/model.md §1)
    ConstraintGeometry g0;
    geometry_->at(0, 0, g0);
    const WheelContact& w = g0.wheel[0];
    const double N = 0.5 * axle_load(), n13 = std::cbrt(N);
    const double major = std::max(w.ka, w.kb) * n13, minor = std::min(w.ka, w.kb) * n13;
    const double e = std::sqrt(std::max(0.0, 1 - (minor / major) * (minor / major)));
    hop_tolerance_ = 3 * N * std::comp_ellint_1(e) / (2 * std::numbers::pi * major * config_.contact.elastic.contact_modulus());
  }
}

double WheelsetModel::axle_load() const {
  const Loads& l = config_.loads;
  const double P = l.mode == LoadMode::cg ? l.cg_vertical : l.wheel_left + l.wheel_right;
  return P + config_.inertia.mass * gravity;
}

double WheelsetModel::normalized_lateral_force(const Evaluation& e) const {
  return e.lateral_total / (config_.contact.mu_tread * axle_load());
}

double WheelsetModel::normalized_yaw_moment(const Evaluation& e) const {
  return e.yaw_total / (config_.contact.mu_tread * axle_load() * a0_);
}

namespace {

// Contact point, normal and tangents of one wheel (docs/model.md §12.3), with the exact contact-point lead angle theta
// (the wheel normal is perpendicular to the rail direction x_T).
struct ContactFrame {
  Vector3d p, n, t1, t2;
  double st, ct;  // sin and cos of theta
};

// f is the frame at the wheelset's yaw and roll.
ContactFrame contact_frame(const Frame& f, double s, const WheelContact& w, bool lead) {
  const double sd = std::sin(w.delta), cd = std::cos(w.delta);
  ContactFrame c;
  c.st = 0;
  c.ct = 1;
  if (lead) {
    // theta = alpha + beta with alpha = atan2(B, A) and beta = asin(C / h), h = |(A, B)|: its sine and cosine
    // from those of alpha (A / h, B / h) and beta (c, sqrt(1 - c^2)) without evaluating the angles.
    const double A = f.cps, B = f.sph * f.sps, C = s * (sd / cd) * f.cph * f.sps;
    const double h = std::sqrt(A * A + B * B);
    const double sb = std::clamp(C / h, -1.0, 1.0), cb = std::sqrt(1 - sb * sb);
    c.st = (B * cb + A * sb) / h;
    c.ct = (A * cb - B * sb) / h;
  }
  const double st = c.st, ct = c.ct;
  c.p = s * w.axial * f.e2p + w.r * (st * f.e1 - ct * f.e3p);
  c.n = cd * (ct * f.e3p - st * f.e1) - s * sd * f.e2p;
  c.t1 = ct * f.e1 + st * f.e3p;
  c.t2 = c.n.cross(c.t1);
  return c;
}

// Gaussian elimination with partial pivoting for the small linear system of an evaluation (at most 8 unknowns):
// factored once per evaluation, solved at every normal-force iteration. At these sizes Eigen's PartialPivLU spends
// more on its general (blocked, dynamic-size) code than on the arithmetic. The sizes that occur (4 on rigid rails,
// 6 and 7 on flexible ones) get loops of fixed length. A singular matrix gives non-finite solutions, which the
// iteration reports as not converged.
class SmallLU {
 public:
  static constexpr int kMax = 8;
  template <class Matrix>
  explicit SmallLU(const Matrix& A) : n_(static_cast<int>(A.rows())) {
    WHEELSET_ASSERT(A.rows() == A.cols() && n_ <= kMax);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) a_[i][j] = A(i, j);
    switch (n_) {
      case 4: factor<4>(); break;
      case 6: factor<6>(); break;
      case 7: factor<7>(); break;
      default: factor<0>(); break;
    }
  }
  /// x = A^-1 b (x may be b).
  void solve(const double* b, double* x) const {
    switch (n_) {
      case 4: solve<4>(b, x); break;
      case 6: solve<6>(b, x); break;
      case 7: solve<7>(b, x); break;
      default: solve<0>(b, x); break;
    }
  }

 private:
  // N = n_, or 0 for any n_.
  template <int N>
  void factor() {
    const int n = N > 0 ? N : n_;
    for (int k = 0; k < n; ++k) {
      int p = k;
      for (int i = k + 1; i < n; ++i)
        if (std::abs(a_[i][k]) > std::abs(a_[p][k])) p = i;
      perm_[k] = p;
      if (p != k)
        for (int j = 0; j < n; ++j) std::swap(a_[k][j], a_[p][j]);
      inv_diag_[k] = 1 / a_[k][k];
      for (int i = k + 1; i < n; ++i) {
        const double l = a_[i][k] * inv_diag_[k];
        a_[i][k] = l;
        for (int j = k + 1; j < n; ++j) a_[i][j] -= l * a_[k][j];
      }
    }
  }
  template <int N>
  void solve(const double* b, double* x) const {
    const int n = N > 0 ? N : n_;
    double y[kMax];
    for (int i = 0; i < n; ++i) y[i] = b[i];
    for (int k = 0; k < n; ++k) std::swap(y[k], y[perm_[k]]);
    for (int i = 1; i < n; ++i)
      for (int j = 0; j < i; ++j) y[i] -= a_[i][j] * y[j];
    for (int i = n - 1; i >= 0; --i) {
      for (int j = i + 1; j < n; ++j) y[i] -= a_[i][j] * y[j];
      y[i] *= inv_diag_[i];
    }
    for (int i = 0; i < n; ++i) x[i] = y[i];
  }

  int n_;
  double a_[kMax][kMax];  // L (unit diagonal, below) and U of the rows permuted as perm_ says
  double inv_diag_[kMax];  // 1 / U(k, k)
  int perm_[kMax];         // row k was swapped with row perm_[k] at step k
};

}  // namespace

void WheelsetModel::constraint(const double u[2], double psi, RelativeConstraint& g, const HeldBranches* held) const {
  if (!config_.rails.flexible) {
    ConstraintGeometry c;
    if (held) geometry_->held_at(u[0], psi, *held, c);
    else geometry_->at(u[0], psi, c);
    g = split(c);
    g.sample_y[0] = g.sample_y[1] = u[0];
  } else {
    geometry_->at_relative(u[0], u[1], psi, g, -1, 0, held);
  }
}

void WheelsetModel::locked_constraint(int k, const double u[2], double psi, RelativeConstraint& tread,
                                      RelativeConstraint& flange) const {
  constraint_at_jump(k, k == 0 ? limits_.flange_onset_left : limits_.flange_onset_right, u, psi, tread, flange);
}

void WheelsetModel::constraint_at_jump(int k, double yf, const double u[2], double psi, RelativeConstraint& tread,
                                       RelativeConstraint& flange) const {
  const double s = k == 0 ? 1.0 : -1.0, eps = GeometrySource::kJumpSide;
  for (const double side : {-1.0, 1.0}) {
    RelativeConstraint& g = side < 0 ? tread : flange;
    if (config_.rails.flexible) {
      // Wheel k's contact is held at the jump; the other wheel's follows u of its rail.
      geometry_->at_relative(u[0], u[1], psi, g, k, yf + side * s * eps);
    } else {  // rigid rails: y itself is at the jump
      const double v[2] = {yf + side * s * eps, 0};
      constraint(v, psi, g);
    }
  }
}

RailShift WheelsetModel::rail_shift(double t) const {
  RailShift r;
  if (!irregular_) return r;
  const double V = inputs_.speed;
  const track::RailOffset o = track_.rail(0, V * t);  // both rails alike (the constructor checks)
  r.a = o.y;
  r.ad = V * o.dy;
  r.add = V * V * o.ddy;
  r.v = o.z;
  r.vd = V * o.dz;
  r.vdd = V * V * o.ddz;
  return r;
}

double WheelsetModel::track_step(double t) const {
  if (!irregular_) return 0;
  const double V = inputs_.speed, reach = 10 * V;  // (a step of 10 s: no limit)
  const double L =
      track_.irregularity().vertical_resolution_length(V * t, reach, kRailAccelerationResolution / (V * V));
  return L < reach ? L / V : 0.0;
}

double WheelsetModel::contact_position(int k, double t, const double* x) const {
  const double a = rail_shift(t).a;
  if (!config_.rails.flexible) return x[kY] - a;
  RelativeConstraint g;
  const double u[2] = {x[kY] - a - x[kRailL], x[kY] - a - x[kRailR]};
  geometry_->at_relative(u[0], u[1], x[kPsi], g);
  return g.sample_y[k];
}

namespace {

// The outcome of a unilateral strike of wheel k from the contacts it leaves closed (0 the tread of wheel k, 1 its
// flange, 2 the other wheel's tread); closed: not opening after the impact (with restitution a struck contact
// carries an impulse and still opens).
void classify_strike(const ImpactSolution& sol, int k, WheelsetModel::JumpImpact& out) {
  using R = WheelsetModel::JumpImpact::Result;
  out.impulse = {sol.impulse(0), sol.impulse(1), sol.impulse(2)};
  out.separation = {sol.normal_after(0), sol.normal_after(1), sol.normal_after(2)};
  const double vtol = 1e-9 * std::max(1.0, sol.normal_after.cwiseAbs().maxCoeff());
  const bool tread_on = sol.normal_after(0) <= vtol, flange_on = sol.normal_after(1) <= vtol,
             other_on = sol.normal_after(2) <= vtol;
  if (!other_on || (!tread_on && !flange_on)) {
    out.result = R::lift;
    out.lifting_wheel = other_on ? k : 1 - k;
  } else if (tread_on && flange_on) {
    out.result = R::two_point;
  } else {
    out.result = flange_on ? R::flange : R::tread;
  }
}

}  // namespace

WheelsetModel::JumpImpact WheelsetModel::jump_impact(int k, double t, double* x) const {
  return jump_impact(k, t, x, k == 0 ? limits_.flange_onset_left : limits_.flange_onset_right,
                     config_.contact.two_point);
}

WheelsetModel::JumpImpact WheelsetModel::jump_impact(int k, double t, double* x, double y_jump,
                                                     bool two_point_allowed) const {
  const bool flex = config_.rails.flexible;
  const double psi = x[kPsi], s = k == 0 ? 1.0 : -1.0;
  // Everything relative to the frame that moves with the rails' common displacement (its lateral velocity ad taken
  // off here and put back at the end; the vertical one, vd, is no coordinate of the impact).
  const RailShift sh = rail_shift(t);
  const double yr[2] = {flex ? x[kRailL] : 0.0, flex ? x[kRailR] : 0.0};
  const double yrd[2] = {flex ? x[kRailLd] : 0.0, flex ? x[kRailRd] : 0.0};
  const double u[2] = {x[kY] - sh.a - yr[0], x[kY] - sh.a - yr[1]};
  const double yd = x[kYd] - sh.ad;
  RelativeConstraint tread, flange;  // the sides of smaller and of larger s y
  constraint_at_jump(k, y_jump, u, psi, tread, flange);
  // Where the wheelset comes from: the flange side if it is moving towards the centre relative to rail k.
  const bool from_flange = s * (yd - yrd[k]) < 0;
  const RelativeConstraint& before = from_flange ? flange : tread;

  // Coordinates Q = (y, z, phi, psi[, y_rL, y_rR]) with the kinetic-energy metric M; independent velocities
  // v = (y', psi'[, y_rL', y_rR']), Q' = J v with J from the constraint of a contact set.
  const int nq = flex ? 6 : 4, nv = flex ? 4 : 2;
  const Inertia& in = config_.inertia;
  Eigen::VectorXd Md(nq);
  // Yaw held by the bearings (loads.hold_yaw): an impact cannot change it, as if its inertia were infinite.
  const bool held = config_.loads.hold_yaw;
  Md.head(4) << in.mass, in.mass, in.roll_inertia, held ? 1e12 * in.yaw_inertia : in.yaw_inertia;
  if (flex) Md.tail(2).setConstant(config_.rails.mass);
  const Eigen::MatrixXd M = Md.asDiagonal();
  auto jac = [&](const RelativeConstraint& g) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nq, nv);
    J(0, 0) = 1;
    J(1, 0) = g.z_q[0] + g.z_q[1];
    J(2, 0) = g.phi_q[0] + g.phi_q[1];
    J(1, 1) = g.z_q[2];
    J(2, 1) = g.phi_q[2];
    J(3, 1) = 1;
    if (flex)
      for (int i = 0; i < 2; ++i) {
        J(1, 2 + i) = -g.z_q[i];
        J(2, 2 + i) = -g.phi_q[i];
        J(4 + i, 2 + i) = 1;
      }
    return J;
  };
  Eigen::VectorXd v0(nv);
  v0.head(2) << yd, x[kPsid];
  if (flex) v0.tail(2) << yrd[0], yrd[1];
  const Eigen::VectorXd qd = jac(before) * v0;
  const double T0 = 0.5 * qd.dot(M * qd);

  // Generalised directions of unit normal forces at the jump (columns of the normal-force system); on flexible
  // rails each normal force also pushes its rail.
  const Frame f = frame_of(psi, tread.phi);
  auto normal_direction = [&](const WheelContact& w, int wheel) {
    const double side = wheel == 0 ? 1.0 : -1.0;
    const ContactFrame c = contact_frame(f, side, w, config_.terms.contact_lead);
    const Vector3d pxn = c.p.cross(c.n);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(nq);
    d.head(4) << c.n.y(), c.n.z(), pxn.dot(f.e1), pxn.dot(f.e3p);
    if (flex) d(4 + wheel) = -c.n.y();
    return d;
  };
  Eigen::MatrixXd Wn(nq, 3);
  Wn.col(0) = normal_direction(tread.wheel[k], k);        // tread of wheel k
  Wn.col(1) = normal_direction(flange.wheel[k], k);       // flange of wheel k
  Wn.col(2) = normal_direction(tread.wheel[1 - k], 1 - k);  // the other wheel

  // Projection onto the velocities a contact set allows: Q'+ = J (J^T M J)^-1 J^T M Q'-.
  auto project = [&](const Eigen::MatrixXd& J) -> Eigen::VectorXd {
    return (J.transpose() * M * J).ldlt().solve(J.transpose() * (M * qd));
  };
  // Two-point contact: u_k locked, so y' = y_rk' (rigid rails: y' = 0); free: psi'[, the common velocity of the
  // wheelset and rail k, the other rail's velocity].
  Eigen::MatrixXd P2 = Eigen::MatrixXd::Zero(nv, flex ? 3 : 1);
  if (flex) {
    P2(0, 0) = P2(2 + k, 0) = 1;
    P2(1, 1) = 1;
    P2(3 - k, 2) = 1;
  } else {
    P2(1, 0) = 1;
  }
  const Eigen::MatrixXd J2 = jac(tread) * P2;
  const Eigen::VectorXd v2 = P2 * project(J2);
  const Eigen::VectorXd q2 = jac(tread) * v2;

  JumpImpact out;
  Eigen::VectorXd v;
  if (two_point_allowed) {
    // The unilateral impact over the striking wheel's tread and flange and the other wheel's tread (plastic or
    // with restitution): its active set decides the mode. A contact that opens with a positive separation velocity
    // leaves; a wheel left with no closed contact lifts (the rigid model stops).
    const ImpactSolution sol = unilateral_impact(M, Wn, qd, config_.contact.restitution);
    classify_strike(sol, k, out);
    // The hop of a contact the impact opens: a ballistic flight under the axle load (acceleration W/m back onto the
    // rail). Below contact.hop_tolerance it lands at once, and the landing's impact opens a contact again by less:
    // a Zeno sequence whose limit is two-point contact. Each impulse acts along the contacts' normal directions,
    // which the kinetic-energy projection onto two-point contact removes, so the limit velocity is that projection
    // of the velocity before the strike (v2), whatever the restitution below 1.
    if (out.result == JumpImpact::Result::lift || out.result == JumpImpact::Result::flange) {
      const double opening = out.result == JumpImpact::Result::flange ? out.separation[0]
                             : out.lifting_wheel == k ? std::max(out.separation[0], out.separation[1])
                                                      : out.separation[2];
      out.hop = opening * opening / (2 * axle_load() / in.mass);
      if (out.hop < hop_tolerance_) {
        out.result = JumpImpact::Result::two_point;
        out.lifting_wheel = -1;
        out.zeno = true;
      }
    }
    auto independent = [&](const Eigen::VectorXd& q) {  // (y', psi'[, y_rL', y_rR']) of Q'
      Eigen::VectorXd w(nv);
      w(0) = q(0);
      w(1) = q(3);
      if (flex) w.tail(2) = q.tail(2);
      return w;
    };
    if (out.zeno) {  // the limit of the hops: the projection onto two-point contact
      v = v2;
      out.energy_lost = T0 - 0.5 * q2.dot(M * q2);
    } else if (out.result == JumpImpact::Result::lift || config_.contact.restitution > 0) {  // Newton's law: the LCP's
      v = independent(sol.velocity);
      out.energy_lost = sol.energy_lost;
    } else if (out.result == JumpImpact::Result::two_point) {  // plastic: the projection onto the contact set
      v = v2;
      out.energy_lost = T0 - 0.5 * q2.dot(M * q2);
    } else {
      const Eigen::MatrixXd J = jac(out.result == JumpImpact::Result::flange ? flange : tread);
      v = project(J);
      const Eigen::VectorXd qp = J * v;
      out.energy_lost = T0 - 0.5 * qp.dot(M * qp);
    }
  } else {
    // One contact per wheel (the paper's switch) or a jump within the treads: a strike rides up the flange and a
    // descent lands on the tread (the plastic projection onto the contact on the far side).
    const Eigen::Vector3d P = Wn.colPivHouseholderQr().solve(M * (q2 - qd));
    out.impulse = {P(0), P(1), P(2)};
    out.result = from_flange ? JumpImpact::Result::tread : JumpImpact::Result::flange;
    const Eigen::MatrixXd J = jac(from_flange ? tread : flange);
    v = project(J);
    const Eigen::VectorXd qp = J * v;
    out.energy_lost = T0 - 0.5 * qp.dot(M * qp);
  }
  x[kYd] = v(0) + sh.ad;
  x[kPsid] = held ? x[kPsid] : v(1);
  if (flex) {
    x[kRailLd] = v(2);
    x[kRailRd] = v(3);
  }
  return out;
}

bool WheelsetModel::evaluate(double t, const double* x, double* dxdt, Evaluation& e, double N_guess[3],
                             ContactMode mode) const {
  return evaluate(inputs_, t, x, dxdt, e, N_guess, mode);
}

bool WheelsetModel::evaluate(double t, const double* x, double* dxdt, Evaluation& e, NormalForceMemory& memory,
                             ContactMode mode, const HeldBranches* held) const {
  return evaluate(inputs_, t, x, dxdt, e, memory, mode, held);
}

bool WheelsetModel::evaluate(const Inputs& in, double t, const double* x, double* dxdt, Evaluation& e,
                             double N_guess[3], ContactMode mode) const {
  NormalForceMemory memory;
  std::copy(N_guess, N_guess + 3, memory.N);
  const bool ok = evaluate(in, t, x, dxdt, e, memory, mode);
  if (ok) std::copy(memory.N, memory.N + 3, N_guess);
  return ok;
}

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;

// What one evaluation computes, stage by stage (kinematics -> loads -> assembly -> normal forces -> outputs).
struct WheelsetModel::Work {
  // The call's inputs.
  const Inputs* in = nullptr;
  double t = 0;
  ContactMode mode = ContactMode::single;
  const HeldBranches* held = nullptr;  // single contact: the branches the contacts are held on (or none)
  bool flex = false, locked = false;
  int k2 = 0;  // the two-point wheel
  // Track at the current station: curvature, cant (cos, sin), their rates, the track frame's rotation.
  TrackMotion tm;
  double kap = 0, cse = 1, sse = 0, cant_rate = 0, omega_Tz_rate = 0;
  Vector3d omega_T = Vector3d::Zero();
  // State, relative coordinates q = (u_L, u_R, psi) and their rates, and the constraint's.
  double y = 0, yd = 0, psi = 0, psid = 0, beta = 0;
  double yr[2] = {0, 0}, yrd[2] = {0, 0}, qd[3] = {0, 0, 0};  // the rails' deflections (flexible) and rates
  RailShift shift;       // the rails' common displacement (irregularities)
  double ydd_known = 0;  // locked on rigid rails: the wheelset's lateral acceleration, the alignment's [m/s^2]
  double z = 0, zd = 0, phid = 0, Qz = 0, Qphi = 0;  // Qz, Qphi: the constraint accelerations' known parts
  Frame f;
  double omega2 = 0;  // absolute axle spin
  int nc = 2;         // contacts
  ContactFrame cf[3];
  // Applied loads (track frame, about the cg) other than the contacts.
  Vector3d F_ext = Vector3d::Zero(), M_ext = Vector3d::Zero();
  double P_potential = 0, suspension_energy = 0, g_lat = 0, g_vert = 0;
  double psid_e = 0, phid_e = 0;  // frame rates with the track's rotation
  // The linear system A [accelerations, N, rail accelerations] = b0 + sum_c C_c (Fx, Fy, Mz)_c.
  bool has_ydd = true;
  int iy = 0, ipsi = 1, iN = 2, ir = 4, n = 4;
  Mat A;
  Vec b0, sol;
  Eigen::Matrix<double, 4, 3> C[3];
  contact::KalkerCoefficients kalker[3];
  double N[3] = {0, 0, 0};
};

bool WheelsetModel::evaluate(const Inputs& in, double t, const double* x, double* dxdt, Evaluation& e,
                             NormalForceMemory& memory, ContactMode mode, const HeldBranches* held) const {
  Work w;
  w.in = &in;
  w.t = t;
  w.mode = mode;
  w.held = held;
  if (!kinematics(x, e, w)) return false;
  applied_loads(w);
  assemble(e, w);
  if (!solve_normal_forces(e, memory, w)) return false;
  outputs(dxdt, e, w);
  return true;
}

// Track, relative coordinates, the contact constraint and its rates, the frame, and each contact's point, axes
// and creepages (independent of the normal forces). False when the constraint fails (flexible rails).
bool WheelsetModel::kinematics(const double* x, Evaluation& e, Work& w) const {
  const double V = w.in->speed;
  w.flex = config_.rails.flexible;
  // Two-point contact on wheel k: the relative displacement u is locked at the contact jump y_f of that wheel.
  w.locked = w.mode != ContactMode::single;
  w.k2 = w.mode == ContactMode::two_point_right ? 1 : 0;
  const bool flex = w.flex, locked = w.locked;
  const int k2 = w.k2;

  // Track at the current station (constant speed: s = V t).
  w.tm = track_motion(track_, V, w.t);
  w.kap = w.tm.kap;
  w.cse = w.tm.cse;
  w.sse = w.tm.sse;
  w.cant_rate = w.tm.cant_rate;
  w.omega_T = w.tm.omega_T;
  w.omega_Tz_rate = w.tm.omega_Tz_rate;

  w.y = x[kY], w.yd = x[kYd], w.psi = x[kPsi], w.psid = x[kPsid], w.beta = x[kBeta];
  for (int i = 0; i < 2; ++i) {
    w.yr[i] = flex ? x[i == 0 ? kRailL : kRailR] : 0.0;
    w.yrd[i] = flex ? x[i == 0 ? kRailLd : kRailRd] : 0.0;
  }
  // The rails' common displacement: rail i stands at a + y_ri laterally and v vertically. Locked on rigid rails the
  // wheelset follows the alignment (on smooth track it stands still).
  w.shift = rail_shift(w.t);
  const RailShift& sh = w.shift;
  if (locked && !flex) {
    w.yd = sh.ad;
    w.ydd_known = sh.add;
  }
  // Relative coordinates q = (u_L, u_R, psi), u_i = y - a - y_ri, and their rates. Locked: u_k (rigid rails: both).
  const double u[2] = {w.y - sh.a - w.yr[0], w.y - sh.a - w.yr[1]};
  w.qd[0] = w.yd - sh.ad - w.yrd[0];
  w.qd[1] = w.yd - sh.ad - w.yrd[1];
  w.qd[2] = w.psid;
  if (locked) {
    w.qd[k2] = 0;
    if (!flex) w.qd[1 - k2] = 0;
  }

  // Geometry. In two-point contact the constraint and the tread contact come from the tread side of the jump,
  // the flange contact from the flange side.
  RelativeConstraint& g = e.g;
  WheelContact extra{};
  bool geometry_ok = true;
  if (locked) {
    RelativeConstraint flange_side;
    locked_constraint(k2, u, w.psi, g, flange_side);
    extra = g.wheel[k2];                  // the tread contact of wheel k2
    g.wheel[k2] = flange_side.wheel[k2];  // its flange contact
    geometry_ok = flange_side.converged;
  } else {
    constraint(u, w.psi, g, w.held);
  }
  if (!geometry_ok || !g.converged) {  // a per-side solve of flexible rails failed: the evaluation fails
    e.converged = false;
    e.iterations = 0;
    return false;
  }
  w.z = g.z + sh.v;
  w.zd = sh.vd;
  if (irregular_) {
    // The known parts of the constraint accelerations: u_i'' = y'' - a'' - y_ri'' (locked on rigid rails y'' = a''),
    // and the profile's v''.
    const double udd = locked && !flex ? 0.0 : -sh.add;
    w.Qz = (g.z_q[0] + g.z_q[1]) * udd + sh.vdd;
    w.Qphi = (g.phi_q[0] + g.phi_q[1]) * udd;
  }
  for (int i = 0; i < 3; ++i) {
    w.zd += g.z_q[i] * w.qd[i];
    w.phid += g.phi_q[i] * w.qd[i];
    for (int j = 0; j < 3; ++j) {
      w.Qz += g.z_qq[i][j] * w.qd[i] * w.qd[j];
      w.Qphi += g.phi_qq[i][j] * w.qd[i] * w.qd[j];
    }
  }
  e.zd = w.zd;
  e.phid = w.phid;
  e.mode = w.mode;

  w.f = frame_of(w.psi, g.phi);
  const Frame& f = w.f;
  const Vector3d e3(0, 0, 1);
  w.omega2 = V / r0_ + w.beta;
  e.spin_rate = w.omega2;
  const Vector3d omega_F = w.omega_T + w.psid * e3 + w.phid * f.e1;
  const Vector3d omega_abs = omega_F + (w.omega2 - omega_F.dot(f.e2p)) * f.e2p;
  const Vector3d rho(0, w.y, r0_ + w.z);
  const Vector3d v_cg = Vector3d(V, 0, 0) + w.omega_T.cross(rho) + Vector3d(0, w.yd, w.zd);

  // Contact kinematics (independent of the normal forces). Contacts 0 and 1 are those of the left and right
  // wheels; contact 2, in two-point contact, the tread contact of wheel k2.
  w.nc = locked ? 3 : 2;
  e.contacts = w.nc;
  for (int c = 0; c < w.nc; ++c) {
    const int i = c < 2 ? c : k2;
    const double s = i == 0 ? 1.0 : -1.0;
    ContactState& cs = e.contact[c];
    cs.wheel = i;
    cs.geometry = c < 2 ? g.wheel[c] : extra;
    w.cf[c] = contact_frame(f, s, cs.geometry, config_.terms.contact_lead);
    // Relative to the rail's material: a flexible rail's deflection moves it, an irregularity does not (its
    // displacement is where the rail lies; the contact moving along it is in the constraint).
    const Vector3d v = v_cg + omega_abs.cross(w.cf[c].p) - Vector3d(0, w.yrd[i], 0);
    cs.xi = v.dot(w.cf[c].t1) / V;
    cs.eta = v.dot(w.cf[c].t2) / V;
    cs.spin = config_.contact.spin_creep ? omega_abs.dot(w.cf[c].n) / V : 0.0;
    cs.lead = cs.geometry.r * w.cf[c].st;
  }
  return true;
}

// External loads other than the contacts (force and moment about the cg, in the track frame), the primary
// suspension, gravity with the track frame's centripetal acceleration, and the frame rates with the track's.
void WheelsetModel::applied_loads(Work& w) const {
  const AppliedLoads a = dynamics::applied_loads(*w.in, config_.suspension, config_.inertia.mass, r0_, w.f, w.tm, w.t,
                                                 w.y, w.yd, w.z, w.zd, w.psid, w.phid);
  w.F_ext = a.F;
  w.M_ext = a.M;
  w.P_potential = a.P_potential;
  w.suspension_energy = a.suspension_energy;
  w.g_lat = a.g_lat;
  w.g_vert = a.g_vert;
  // Effective frame rates including the track's rotation (docs/model.md §12.1, §5.3).
  w.psid_e = w.psid + w.omega_T.z();
  w.phid_e = w.phid + w.cant_rate;
}

// The linear system. Unknowns: ydd (absent when locked on rigid rails), psidd, the normal forces, the rail
// accelerations (flexible). Rows: lateral, vertical, roll, yaw, the rails, and, when locked on flexible rails,
// the constraint ydd = ydd_rk. The matrix depends on the geometry only. Locked, the third normal force is the
// additional unknown: on rigid rails in place of ydd, on flexible rails with the constraint's row.
void WheelsetModel::assemble(const Evaluation& e, Work& w) const {
  const Inertia& in = config_.inertia;
  const double m = in.mass, Ix = in.roll_inertia, Iz = in.yaw_inertia;
  const double Iy_gyro = config_.terms.gyroscopic ? in.spin_inertia : 0.0;
  const RelativeConstraint& g = e.g;
  const Frame& f = w.f;
  const bool flex = w.flex;
  const int nc = w.nc;
  w.has_ydd = !w.locked || flex;
  w.iy = w.has_ydd ? 0 : -1;
  w.ipsi = w.has_ydd ? 1 : 0;
  w.iN = w.ipsi + 1;
  w.ir = w.iN + nc;
  w.n = w.ir + (flex ? 2 : 0);
  const int iy = w.iy, ipsi = w.ipsi, iN = w.iN, ir = w.ir, n = w.n;
  Mat& A = w.A;
  A = Mat::Zero(n, n);
  const double mr = config_.rails.mass;
  if (w.has_ydd) {
    A(0, iy) = m;
    A(1, iy) = m * (g.z_q[0] + g.z_q[1]);
    A(2, iy) = Ix * (g.phi_q[0] + g.phi_q[1]);
  }
  A(1, ipsi) = m * g.z_q[2];
  A(2, ipsi) = Ix * g.phi_q[2];
  A(3, ipsi) = Iz * f.cph;
  for (int c = 0; c < nc; ++c) {
    const Vector3d pxn = w.cf[c].p.cross(w.cf[c].n);
    A(0, iN + c) = -w.cf[c].n.y();
    A(1, iN + c) = -w.cf[c].n.z();
    A(2, iN + c) = -pxn.dot(f.e1);
    A(3, iN + c) = -pxn.dot(f.e3p);
    if (flex) A(4 + e.contact[c].wheel, iN + c) = w.cf[c].n.y();  // each rail carries its wheel's lateral force
  }
  if (flex) {
    for (int i = 0; i < 2; ++i) {
      // u_i = y - y_ri in the constraint accelerations.
      A(1, ir + i) = -m * g.z_q[i];
      A(2, ir + i) = -Ix * g.phi_q[i];
      A(4 + i, ir + i) = mr;
    }
    if (w.locked) {  // u_k locked: y'' = y_rk'' + a''
      A(6, iy) = 1;
      A(6, ir + w.k2) = -1;
    }
  }
  // Rows 0..3 are the body equations, 4, 5 the rails (when flexible), 6 the lock; as many as unknowns (4, 6 or 7).

  // Kalker's coefficients depend on the ellipse's shape a/b = ka/kb only, not on N: once per evaluation.
  for (int c = 0; c < nc; ++c) w.kalker[c] = kalker_.at(e.contact[c].geometry.ka / e.contact[c].geometry.kb);
  // The right-hand side is affine in the creep forces: b = b0 + sum_c C_c (Fx, Fy, Mz)_c. The columns of C_c are
  // the lateral and vertical components and the moments about e1 and e3' of a unit force along t1 and along t2 at
  // p and of a unit spin moment about n; on flexible rails the wheel's rail takes minus the lateral component.
  const double sph = f.sph, cph = f.cph, psid_e = w.psid_e, phid_e = w.phid_e, omega2 = w.omega2;
  Vec& b0 = w.b0;
  b0 = Vec::Zero(n);
  b0(0) = w.F_ext.y() + w.g_lat - (w.has_ydd ? 0.0 : m * w.ydd_known);
  b0(1) = w.F_ext.z() + w.g_vert - m * w.Qz;
  b0(2) = w.M_ext.dot(f.e1) - Ix * psid_e * psid_e * sph * cph + Iy_gyro * omega2 * psid_e * cph -
          Ix * (w.Qphi + w.tm.cant_acc * f.cps);
  b0(3) = w.M_ext.dot(f.e3p) + 2 * Iz * psid_e * phid_e * sph - Iy_gyro * omega2 * phid_e - Iz * cph * w.omega_Tz_rate;
  if (flex)
    for (int i = 0; i < 2; ++i) b0(4 + i) = -config_.rails.damping * w.yrd[i] - config_.rails.stiffness * w.yr[i];
  if (flex && w.locked) b0(6) = w.shift.add;
  for (int c = 0; c < nc; ++c) {
    const ContactFrame& cf = w.cf[c];
    const Vector3d pxt1 = cf.p.cross(cf.t1), pxt2 = cf.p.cross(cf.t2);
    w.C[c] << cf.t1.y(), cf.t2.y(), 0,         //
        cf.t1.z(), cf.t2.z(), 0,               //
        pxt1.dot(f.e1), pxt2.dot(f.e1), cf.n.dot(f.e1),  //
        pxt1.dot(f.e3p), pxt2.dot(f.e3p), cf.n.dot(f.e3p);
  }
  if (w.in->loads.hold_yaw) {  // the bearings hold the yaw: the yaw row becomes psi'' = 0
    A.row(3).setZero();
    A(3, ipsi) = 1;
    b0(3) = 0;
    for (int c = 0; c < nc; ++c) w.C[c].row(3).setZero();
  }
}

// The normal forces: a quasi-Newton iteration (docs/model.md §5.4) on the creep forces' dependence on N, carrying
// its memory from one evaluation to the next; then the accelerations of the accepted solution.
bool WheelsetModel::solve_normal_forces(Evaluation& e, NormalForceMemory& memory, Work& w) const {
  const double V = w.in->speed, W = axle_load(), t = w.t;
  const bool flex = w.flex;
  const int nc = w.nc;
  const SmallLU lu(w.A);
  const double tol = w.in->normal_tolerance * W;
  Vec& sol = w.sol;
  sol = Vec(w.n);
  e.converged = false;
  auto solve_for = [&](const double Nin[3], double Nout[3]) {
    Vec b = w.b0;
    for (int c = 0; c < nc; ++c) {
      ContactState& cs = e.contact[c];
      const double Ni = std::max(Nin[c], 0.0);
      const double n13 = std::cbrt(config_.contact.frozen_coefficients ? 0.5 * W : Ni);
      contact::ContactInput ci;
      ci.N = Ni;
      ci.a = cs.geometry.ka * n13;
      ci.b = cs.geometry.kb * n13;
      ci.elastic = config_.contact.elastic;
      ci.mu = cs.geometry.flange ? config_.contact.mu_flange : config_.contact.mu_tread;
      ci.speed = V;
      ci.kalker = &w.kalker[c];
      const contact::CreepForce F = ci.mu > 0 ? law_->evaluate({cs.xi, cs.eta, cs.spin}, ci) : contact::CreepForce{};
      cs.Fx = F.Fx;
      cs.Fy = F.Fy;
      cs.Mz = config_.contact.spin_moment ? F.Mz : 0.0;
      cs.a = ci.a;
      cs.b = ci.b;
      const Eigen::Vector4d bc = w.C[c] * Vector3d(cs.Fx, cs.Fy, cs.Mz);
      b.head<4>() += bc;
      if (flex) b(4 + cs.wheel) -= bc(0);
    }
    lu.solve(b.data(), sol.data());
    for (int c = 0; c < nc; ++c) Nout[c] = sol(w.iN + c);
  };

  // Quasi-Newton iteration on F(N) = G(N) - N, G(N) the normal forces of the linear solve with the creep forces at
  // N: N <- N - H F, with Broyden's update of H ~ (dF/dN)^-1, starting from the H of the previous evaluation (the
  // first time -I: the plain fixed point). A step that does not reduce |F| rebuilds H from a forward-difference
  // Jacobian and is retried. Every solve counts as an iteration.
  using V3 = Eigen::Vector3d;
  Eigen::Matrix3d H = memory.contacts == nc ? memory.H : Eigen::Matrix3d(-Eigen::Matrix3d::Identity());
  auto residual = [&](const V3& Nin, V3& F) {
    double Nout[3];
    solve_for(Nin.data(), Nout);
    F = V3::Zero();
    for (int c = 0; c < nc; ++c) F(c) = Nout[c] - Nin(c);
  };
  // The starting guess: the previous evaluation's normal forces, extrapolated in time (the evaluations of an
  // integration follow the solution; its stages lie within a step of each other) while that did better than the
  // plain previous value.
  const bool continued = memory.contacts == nc;  // N, H and dN_dt belong to this contact set
  V3 Nv = V3::Zero(), F, N_extrapolated = V3::Zero();
  for (int c = 0; c < nc; ++c) {
    N_extrapolated(c) = memory.N[c] + (continued ? memory.dN_dt[c] * (t - memory.t_N) : 0.0);
    Nv(c) = memory.extrapolate ? N_extrapolated(c) : memory.N[c];
  }
  residual(Nv, F);
  int it = 1;
  bool fresh = false;  // H was just rebuilt from differences: take its step whatever it gives
  for (;;) {
    const double res = F.cwiseAbs().maxCoeff();
    if (!std::isfinite(res)) break;
    if (res < tol) {
      e.converged = true;
      break;
    }
    if (it >= config_.contact.max_iterations) break;
    V3 step = V3::Zero();
    step.head(nc) = -(H.topLeftCorner(nc, nc) * F.head(nc));
    const V3 Nn = Nv + step;
    V3 Fn;
    residual(Nn, Fn);
    ++it;
    if (!fresh && !(Fn.cwiseAbs().maxCoeff() < res)) {
      const double h = 1e-6 * W;
      Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
      for (int j = 0; j < nc && it < config_.contact.max_iterations; ++j, ++it) {
        V3 Np = Nv, Fp;
        Np(j) += h;
        residual(Np, Fp);
        J.col(j).head(nc) = (Fp - F).head(nc) / h;
      }
      H = J.inverse();
      fresh = true;
      residual(Nv, F);  // sol back at Nv
      ++it;
      continue;
    }
    fresh = false;
    const V3 dF = Fn - F;
    const double d = step.dot(H * dF);
    if (std::abs(d) > 0) H += (step - H * dF) * (step.transpose() * H) / d;
    Nv = Nn;
    F = Fn;
  }
  e.iterations = it;
  if (!e.converged) return false;
  // sol, the creep forces and the accelerations are those of the accepted Nv (its residual is below tol).
  double* N = w.N;
  for (int c = 0; c < 3; ++c) N[c] = Nv(c);
  memory.H = H;
  // The rate from the previous evaluation to this one, where the change of N stands well above the iteration's
  // tolerance (between close evaluations, as in a root search, the difference is round-off: keep the rate).
  double dN = 0, miss = 0;
  for (int c = 0; c < nc; ++c) {
    dN = std::max(dN, std::abs(N[c] - memory.N[c]));
    miss = std::max(miss, std::abs(N[c] - N_extrapolated(c)));
  }
  memory.extrapolate = continued && miss < dN;
  const bool rate = continued && dN > 1e2 * tol && t != memory.t_N;
  for (int c = 0; c < 3; ++c) {
    if (rate) memory.dN_dt[c] = c < nc ? (N[c] - memory.N[c]) / (t - memory.t_N) : 0.0;
    if (!continued) memory.dN_dt[c] = 0;
  }
  std::copy(N, N + 3, memory.N);
  memory.t_N = t;
  memory.contacts = nc;

  e.ydd = w.has_ydd ? sol(w.iy) : w.ydd_known;
  e.psidd = sol(w.ipsi);
  e.rail_acc[0] = flex ? sol(w.ir) : 0.0;
  e.rail_acc[1] = flex ? sol(w.ir + 1) : 0.0;
  return true;
}

// Contact forces, L/V, the spin equation, the derivatives and the mechanical energy.
void WheelsetModel::outputs(double* dxdt, Evaluation& e, Work& w) const {
  const Inertia& in = config_.inertia;
  const double m = in.mass, Ix = in.roll_inertia, Iz = in.yaw_inertia, Iy = in.spin_inertia;
  const Frame& f = w.f;
  const bool flex = w.flex;
  Vector3d M_axle = w.M_ext;
  e.lateral_total = 0;
  e.yaw_total = 0;
  Vector3d wheel_force[2] = {Vector3d::Zero(), Vector3d::Zero()};
  for (int c = 0; c < w.nc; ++c) {
    ContactState& cs = e.contact[c];
    const ContactFrame& cf = w.cf[c];
    cs.N = w.N[c];
    cs.force = w.N[c] * cf.n + cs.Fx * cf.t1 + cs.Fy * cf.t2;
    const Vector3d M = cf.p.cross(cs.force) + cs.Mz * cf.n;
    M_axle += M;
    e.lateral_total += cs.force.y();
    e.yaw_total += M.z();
    wheel_force[cs.wheel] += cs.force;
  }
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? 1.0 : -1.0;
    e.L[i] = -s * wheel_force[i].y();  // the force of the wheel on the rail is -force; outward is s*y
    e.V[i] = wheel_force[i].z();
    e.LV[i] = e.V[i] > 0 ? e.L[i] / e.V[i] : 0.0;
  }
  // beta is the perturbation of the ABSOLUTE axle spin, so I_y d(omega_2)/dt = M . e2' holds exactly (the
  // reference formulation's -I_y d(kappa V sin phi_se)/dt term, docs/model.md §12.9, belongs to a spin measured
  // relative to the track frame).
  e.betad = M_axle.dot(f.e2p) / Iy;

  dxdt[kY] = w.yd;
  dxdt[kYd] = e.ydd;
  dxdt[kPsi] = w.psid;
  dxdt[kPsid] = e.psidd;
  dxdt[kBeta] = e.betad;
  if (flex) {
    dxdt[kRailL] = w.yrd[0];
    dxdt[kRailLd] = e.rail_acc[0];
    dxdt[kRailR] = w.yrd[1];
    dxdt[kRailRd] = e.rail_acc[1];
  }

  // Mechanical energy (tangent track; exact for the non-spinning-frame kinetic energy).
  const double omega1 = w.phid, omega3 = w.psid * f.cph;
  e.energy = 0.5 * m * (w.yd * w.yd + w.zd * w.zd) + 0.5 * Ix * omega1 * omega1 + 0.5 * Iz * omega3 * omega3 +
             0.5 * Iy * w.omega2 * w.omega2 + m * gravity * w.z + w.P_potential;
  if (flex) {
    const Rails& R = config_.rails;
    for (int i = 0; i < 2; ++i) e.energy += 0.5 * R.mass * w.yrd[i] * w.yrd[i] + 0.5 * R.stiffness * w.yr[i] * w.yr[i];
  }
  e.energy += w.suspension_energy;
}

}  // namespace wheelset::dynamics
