#include "wheelset/analysis/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"
#include "wheelset/core/side.hpp"

namespace wheelset::analysis {

using dynamics::ContactMode;
using dynamics::WheelsetModel;

const char* two_point_status_name(TwoPointStatus s) {
  switch (s) {
    case TwoPointStatus::none: return "none";
    case TwoPointStatus::compressive: return "compressive";
    case TwoPointStatus::tread_lifts: return "tread_lifts";
    case TwoPointStatus::flange_lifts: return "flange_lifts";
    case TwoPointStatus::other_wheel_lifts: return "other_wheel_lifts";
  }
  return "?";
}

namespace {

// One steady-state problem: the unknowns u and residuals r of the header's four layouts.
//   single: u = (beta, Q, M[, y_rL, y_rR]), r = (beta', y'', psi''[, rail accelerations]);
//   two-point, rigid rails: u = (beta, M) with Q = Q_in, r = (beta', psi'') (y'' is not a freedom: the lateral
//     equation gives the normal forces);
//   two-point, flexible rails: u = (beta, Q, M, y_r,other), r = (beta', y'', psi'', y_r,other''). The flanging
//     rail's y_rk = y - u_k follows from the lock (wheel k's contact at the jump) and y_rk'' = y'' by the lock, so the
//     lateral and rail-k equations give y'' and the tread/flange split (k_r y_rk = -sum F_y on rail k).
struct Problem {
  const WheelsetModel& model;
  const SteadyInput& in;
  bool flex = false, two = false, rigid_two = false, flex_two = false;
  int k = 0;         // the two-point wheel
  double y = 0;      // the lateral displacement (two-point, rigid: the jump)
  double yf = 0;     // two-point: the jump of wheel k
  double Phi_f = 0;  // flexible two-point: the rigid table's roll at wheel k's jump (continuous there) [rad]
  double t = 0;
  int n = 0;
  Eigen::VectorXd step;  // differencing steps, the scale of each unknown
  dynamics::Inputs inputs;
  // Filled by every residual: the evaluation, and (flexible two-point) the flanging rail's deflection.
  dynamics::Evaluation e;
  double y_rk = 0;
  std::vector<double> x, dx;

  Problem(const WheelsetModel& m, const SteadyInput& input);
  double lateral(const Eigen::VectorXd& v) const { return rigid_two ? in.lateral_force : v(1); }
  double moment(const Eigen::VectorXd& v) const { return rigid_two ? v(1) : v(2); }
  int rail(int wheel) const { return wheel == 0 ? dynamics::kRailL : dynamics::kRailR; }
  bool residual(const Eigen::VectorXd& v, Eigen::VectorXd& r);
};

Problem::Problem(const WheelsetModel& m, const SteadyInput& input) : model(m), in(input) {
  require_finite(in.psi, "steady-state yaw", "rad");
  flex = model.config().rails.flexible;
  two = in.contact != ContactMode::single;
  k = in.contact == ContactMode::two_point_right ? 1 : 0;
  rigid_two = two && !flex;
  flex_two = two && flex;
  y = in.y;
  if (two) {
    const dynamics::GeometryLimits lim = model.geometry().limits();
    yf = k == 0 ? lim.flange_onset_left : lim.flange_onset_right;
    if (!std::isfinite(yf))
      throw InputError(fmt::format("the {} wheel's contact does not jump from tread to flange in this geometry: "
                                   "no two-point contact", to_string(core::side_of(k))));
    if (flex) {
      require_finite(in.y, "two-point steady-state lateral displacement", "m");
    } else {
      require_finite(in.lateral_force, "two-point steady-state lateral force", "N");
      y = yf;
    }
  } else {
    require_finite(in.y, "steady-state lateral displacement", "m");
  }
  n = rigid_two ? 2 : flex_two ? 4 : flex ? 5 : 3;
  const double W = model.axle_load();
  step = rigid_two ? Eigen::VectorXd((Eigen::VectorXd(2) << 1e-3, 1e-3 * W).finished())
                   : Eigen::VectorXd((Eigen::VectorXd(5) << 1e-3, 1e-3 * W, 1e-3 * W, 1e-7, 1e-7).finished().head(n));
  inputs = model.inputs();
  // Tight normal forces: the finite-difference Jacobian and the force balance of the result need them.
  inputs.normal_tolerance = std::min(inputs.normal_tolerance, 1e-12);
  // A steady state has no load history: the lateral force is the unknown or the given one, as it is.
  inputs.loads.lateral_force_rate = 0;
  inputs.loads.lateral_force_rise_time = 0;
  t = in.station / inputs.speed;
  if (flex_two) {
    dynamics::ConstraintGeometry at_jump;
    model.geometry().at(yf, in.psi, at_jump);
    Phi_f = at_jump.phi;
  }
  x.assign(static_cast<std::size_t>(model.state_size()), 0.0);
  dx.resize(x.size());
}

bool Problem::residual(const Eigen::VectorXd& v, Eigen::VectorXd& r) {
  inputs.loads.lateral_force = lateral(v);
  inputs.loads.yaw_moment = moment(v);
  x[dynamics::kY] = y;
  x[dynamics::kPsi] = in.psi;
  x[dynamics::kBeta] = v(0);
  if (flex_two) {
    // The lock: u_k = y - y_rk where the flexible-rail construction (docs/model.md §5.1) puts wheel k's contact at
    // the jump y_f, y_f + r0 Phi(y_f) = u_k + r0 phi with phi that of the locked constraint (wheel k sampled at
    // y_f, the other wheel at its own solution, which depends on u_other only). This is where solve::simulate's
    // place() puts it (contact_position(k) = y_f), solved directly: the construction's free iteration does not
    // converge for u_k just below the jump when the other wheel's sample lies beyond it.
    const int other = rail(1 - k);
    x[other] = v(3);
    const double uu[2] = {k == 0 ? yf : y - v(3), k == 0 ? y - v(3) : yf};  // (u_k unused with k fixed)
    dynamics::RelativeConstraint locked;
    model.geometry().at_relative(uu[0], uu[1], in.psi, locked, k, yf);
    y_rk = y - (yf + model.geometry().nominal_radius() * (Phi_f - locked.phi));
    x[rail(k)] = y_rk;
  } else if (flex) {
    x[dynamics::kRailL] = v(3);
    x[dynamics::kRailR] = v(4);
  }
  const double W = model.axle_load();
  double N[3] = {0.5 * W, 0.5 * W, 0.0};
  if (two) N[k] = N[2] = 0.25 * W;  // flange and tread of the two-point wheel
  if (!model.evaluate(inputs, t, x.data(), dx.data(), e, N, in.contact)) return false;
  r.resize(n);
  r(0) = dx[dynamics::kBeta];
  if (rigid_two) {
    r(1) = dx[dynamics::kPsid];
    return true;
  }
  r(1) = dx[dynamics::kYd];
  r(2) = dx[dynamics::kPsid];
  if (flex_two) {
    r(3) = dx[rail(1 - k) + 1];  // y_rk'' = y'' by the lock
  } else if (flex) {
    r(3) = dx[dynamics::kRailLd];
    r(4) = dx[dynamics::kRailRd];
  }
  return true;
}

// Newton by KINSOL. Where it stalls (a local minimum of |r|, seen where the tread saturates in two-point contact:
// the spin moment is monotone in beta but bounded, so the spin residual flattens), beta is put at the spin
// equilibrium of the other unknowns by a bracketed root of beta' and Newton goes on, at most 5 times.
solve::SolverSummary newton(Problem& p, Eigen::VectorXd& u) {
  const solve::Residual F = [&p](const Eigen::VectorXd& v, Eigen::VectorXd& r) { return p.residual(v, r); };
  solve::NewtonOptions options;
  options.step = p.step;
  // The residuals are accelerations [m/s^2, rad/s^2]; the normal forces inside them are solved to 1e-12 W, which
  // leaves a floor of about 1e-12 W / m = 5e-11 m/s^2 on the paper's wheelset: 1e-10 stalled there now and then.
  options.tolerance = 1e-9;
  options.max_iterations = 60;
  solve::SolverSummary total;
  for (int restart = 0;; ++restart) {
    const solve::SolverSummary s = solve::solve_nonlinear(F, u, options);
    total.termination = s.termination;
    total.message = restart == 0 ? s.message
                                 : fmt::format("{} (after {} re-solve(s) of the spin equilibrium)", s.message, restart);
    total.iterations += s.iterations;
    total.evaluations += s.evaluations;
    total.residual = s.residual;
    if (s.termination != solve::SolverTermination::stalled || restart == 5) return total;
    auto spin = [&](double beta) {
      Eigen::VectorXd v = u, rv;
      v(0) = beta;
      ++total.evaluations;
      return p.residual(v, rv) ? rv(0) : std::numeric_limits<double>::quiet_NaN();
    };
    const double f0 = spin(u(0));
    double a = u(0), b = u(0), fb = f0;
    for (double d = 0.01; d < 1e3 && std::isfinite(fb) && (fb > 0) == (f0 > 0); d *= 2) {
      a = b;
      b = u(0) + (f0 > 0 ? d : -d);  // beta' decreases with beta
      fb = spin(b);
    }
    const core::RootResult root = core::brent(spin, a, b, 1e-13);
    if (!root.converged) return total;
    u(0) = root.x;
  }
}

SteadyState solve(const WheelsetModel& base, const SteadyInput& in, bool with_range);

// Two-point contact on flexible rails: y where the normal force of contact c (the flange k or the tread 2) vanishes,
// by secant steps on the two-point solution from y0 (N is close to linear in y: the rail spring takes the split).
// NaN when it does not converge. `Q` receives the required lateral force there.
double flexible_end(const WheelsetModel& base, const SteadyInput& in, int c, double y0, double N0, double& Q) {
  const double W = base.axle_load();
  const int k = in.contact == ContactMode::two_point_right ? 1 : 0;
  double ya = y0, Na = N0, yb = y0 + core::side_sign(core::side_of(k)) * 1e-5;
  for (int it = 0; it < 30; ++it) {
    SteadyInput at = in;
    at.y = yb;
    const SteadyState b = solve(base, at, false);
    if (b.two_point == TwoPointStatus::none) break;  // Newton failed (a solved state always has a status)
    const double Nb = b.e.contact[c].N;
    if (std::abs(Nb) < 1e-9 * W) {
      Q = b.required_lateral_force;
      return yb;
    }
    if (Nb == Na) break;
    const double next = yb - Nb * (yb - ya) / (Nb - Na);
    ya = yb;
    Na = Nb;
    yb = next;
    if (!std::isfinite(yb) || std::abs(yb - y0) > 0.05) break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Two-point contact: the range of the input with tread and flange both pressing, and the verdict on the normal
// forces of the solution s (converged by Newton).
void two_point_verdict(const WheelsetModel& base, const SteadyInput& in, const Problem& p, bool with_range,
                       SteadyState& s) {
  const int k = p.k;
  const double N_flange = s.e.contact[k].N, N_tread = s.e.contact[2].N, N_other = s.e.contact[1 - k].N;
  const std::string wheel = to_string(core::side_of(k)), other = to_string(core::side_of(1 - k));
  std::string at, range;
  if (p.flex) {
    // The range of y with both tread and flange pressing: its ends by secant steps on the two-point solution.
    at = fmt::format("y = {:.6g} m (rail deflection {:.6g} m)", p.y, p.y_rk);
    if (with_range) {
      s.two_point_y_range[0] = flexible_end(base, in, k, p.y, N_flange, s.two_point_range[0]);
      s.two_point_y_range[1] = flexible_end(base, in, 2, p.y, N_tread, s.two_point_range[1]);
      auto y_end = [&](int end) {
        return std::isfinite(s.two_point_y_range[end])
                   ? fmt::format("{:.6g} m (Q = {:.6g} N)", s.two_point_y_range[end], s.two_point_range[end])
                   : std::string("unsolved");
      };
      range = fmt::format(" (tread and flange both press for y between {} where the flange force vanishes and {} "
                          "where the tread force vanishes)", y_end(0), y_end(1));
    }
  } else {
    // Rigid rails: the range of Q_in with both tread and flange pressing. At its ends one of the two forces
    // vanishes, and the steady state is the single-point one just on the tread (flange force zero) or just on the
    // flange (tread force zero) side of the jump.
    const double side = core::side_sign(core::side_of(k));
    for (int end = 0; end < 2; ++end) {
      SteadyInput single{p.y + (end == 0 ? -1.0 : 1.0) * side * 1e-9, in.psi, in.station};
      const SteadyState b = solve(base, single, false);
      if (b.converged) s.two_point_range[end] = b.required_lateral_force;
    }
    auto end_text = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g} N", v) : std::string("unsolved"); };
    at = fmt::format("Q_in = {:.6g} N", in.lateral_force);
    range = fmt::format(" (tread and flange both press for Q_in between {} where the flange force vanishes and {} "
                        "where the tread force vanishes)", end_text(s.two_point_range[0]),
                        end_text(s.two_point_range[1]));
  }
  s.converged = false;
  if (N_other < 0) {
    s.two_point = TwoPointStatus::other_wheel_lifts;
    s.message = fmt::format("no two-point steady state at {}: the {} wheel's normal force would be {:.6g} N < 0 "
                            "(wheel lift){}", at, other, N_other, range);
  } else if (N_tread < 0) {
    s.two_point = TwoPointStatus::tread_lifts;
    s.message = fmt::format("no two-point steady state at {}: the {} tread's normal force would be {:.6g} N < 0: "
                            "flange-only contact, the wheel climbs the flange{}", at, wheel, N_tread, range);
  } else if (N_flange < 0) {
    s.two_point = TwoPointStatus::flange_lifts;
    s.message = fmt::format("no two-point steady state at {}: the {} flange's normal force would be {:.6g} N < 0: "
                            "the wheelset leaves the flange (tread contact, single point){}",
                            at, wheel, N_flange, range);
  } else {
    s.two_point = TwoPointStatus::compressive;
    s.converged = true;
    s.message = "converged" + range;
  }
}

SteadyState solve(const WheelsetModel& base, const SteadyInput& in, bool with_range) {
  Problem p(base, in);
  SteadyState s;
  s.y = p.y;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(p.n), r;
  s.solver = newton(p, u);
  if (!s.solver.converged()) {
    s.message = s.solver.termination == solve::SolverTermination::evaluation_failed
                    ? "the normal forces cannot be solved at or next to an iterate: " + s.solver.message
                    : "Newton: " + s.solver.message;
    return s;
  }
  p.residual(u, r);  // leaves p.e at the solution
  s.converged = true;
  s.message = "converged";
  s.beta = u(0);
  s.beta_fraction = base.geometry().nominal_radius() * u(0) / p.inputs.speed;
  s.required_lateral_force = p.lateral(u);
  s.required_yaw_moment = p.moment(u);
  if (p.flex_two) {
    s.rail_deflection[p.k] = p.y_rk;
    s.rail_deflection[1 - p.k] = u(3);
  } else if (p.flex) {
    s.rail_deflection[0] = u(3);
    s.rail_deflection[1] = u(4);
  }
  s.e = p.e;
  s.lateral_force_norm = base.normalized_lateral_force(p.e);
  s.yaw_moment_norm = base.normalized_yaw_moment(p.e);
  if (p.two) two_point_verdict(base, in, p, with_range, s);
  return s;
}

}  // namespace

SteadyState steady_state(const WheelsetModel& base, const SteadyInput& in) {
  if (in.contact == ContactMode::single) {  // (two-point: y is the jump, or within it on flexible rails)
    const dynamics::GeometryLimits lim = base.geometry().limits();
    if (!(in.y < lim.climb_left && in.y > lim.climb_right))
      throw InputError(fmt::format("y = {} m is beyond the contact geometry: a wheel is on its flange crown outside "
                                   "({:.6g}, {:.6g}) m", in.y, lim.climb_right, lim.climb_left));
  }
  return solve(base, in, true);
}

}  // namespace wheelset::analysis
