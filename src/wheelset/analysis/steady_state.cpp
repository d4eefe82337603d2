#include "wheelset/analysis/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"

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

SteadyState steady_state(const WheelsetModel& base, const SteadyInput& in) {
  require_finite(in.psi, "steady-state yaw", "rad");
  const bool flex = base.config().rails.flexible;
  const bool two = in.contact != ContactMode::single;
  const int k = in.contact == ContactMode::two_point_right ? 1 : 0;  // the two-point wheel
  const char* wheel = k == 0 ? "left" : "right";
  double y = in.y;
  if (two) {
    if (flex)
      throw InputError("two-point contact in the steady state is not supported yet with flexible rails "
                       "(rails.flexible = true); it is solved on rigid rails only");
    require_finite(in.lateral_force, "two-point steady-state lateral force", "N");
    const dynamics::GeometryLimits lim = base.geometry().limits();
    y = k == 0 ? lim.flange_onset_left : lim.flange_onset_right;
    if (std::abs(y) >= 1e8)
      throw InputError(fmt::format("the {} wheel's contact does not jump from tread to flange in this geometry: "
                                   "no two-point contact", wheel));
  } else {
    require_finite(in.y, "steady-state lateral displacement", "m");
  }
  // Unknowns u: single (beta, Q, M[, y_rL, y_rR]), residuals beta', y'', psi''(, rail accelerations);
  // two-point (beta, M) with Q = Q_in, residuals beta', psi'' (y'' is not a freedom: the lateral equation gives
  // the normal forces).
  const int n = two ? 2 : flex ? 5 : 3;
  const double V = base.config().speed, W = base.axle_load();
  const double t = in.station / V;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd scale = two ? Eigen::VectorXd((Eigen::VectorXd(2) << 1e-3, 1e-3 * W).finished())
                                    : Eigen::VectorXd((Eigen::VectorXd(5) << 1e-3, 1e-3 * W, 1e-3 * W, 1e-7, 1e-7)
                                                          .finished()
                                                          .head(n));
  auto lateral_of = [&](const Eigen::VectorXd& v) { return two ? in.lateral_force : v(1); };
  auto moment_of = [&](const Eigen::VectorXd& v) { return two ? v(1) : v(2); };

  SteadyState s;
  s.y = y;
  dynamics::Evaluation e;
  std::vector<double> x(static_cast<std::size_t>(base.state_size()), 0.0), dx(x.size());
  auto residual = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r) {
    dynamics::ModelConfig c = base.config();
    c.loads.lateral_force = lateral_of(v);
    c.loads.yaw_moment = moment_of(v);
    // Tight normal forces: the finite-difference Jacobian and the force balance of the result need them.
    c.contact.normal_tolerance = std::min(c.contact.normal_tolerance, 1e-12);
    const WheelsetModel m(c, std::shared_ptr<const dynamics::GeometrySource>(&base.geometry(), [](auto*) {}),
                          base.track());
    x[dynamics::kY] = y;
    x[dynamics::kPsi] = in.psi;
    x[dynamics::kBeta] = v(0);
    if (flex) {
      x[dynamics::kRailL] = v(3);
      x[dynamics::kRailR] = v(4);
    }
    double N[3] = {0.5 * W, 0.5 * W, 0.0};
    if (two) N[k] = N[2] = 0.25 * W;  // flange and tread of the two-point wheel
    if (!m.evaluate(t, x.data(), dx.data(), e, N, in.contact)) return false;
    r.resize(n);
    r(0) = dx[dynamics::kBeta];
    if (two) {
      r(1) = dx[dynamics::kPsid];
      return true;
    }
    r(1) = dx[dynamics::kYd];
    r(2) = dx[dynamics::kPsid];
    if (flex) {
      r(3) = dx[dynamics::kRailLd];
      r(4) = dx[dynamics::kRailRd];
    }
    return true;
  };

  Eigen::VectorXd r;
  int stalls = 0;
  for (s.iterations = 1; s.iterations <= 60; ++s.iterations) {
    if (!residual(u, r)) {
      s.message = "the normal forces cannot be solved at this position";
      return s;
    }
    if (r.cwiseAbs().maxCoeff() < 1e-10) {
      s.converged = true;
      break;
    }
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd up = u, um = u, rp, rm;
      up(j) += scale(j);
      um(j) -= scale(j);
      if (!residual(up, rp) || !residual(um, rm)) {
        s.message = "the normal forces cannot be solved next to this position";
        return s;
      }
      J.col(j) = (rp - rm) / (2 * scale(j));
    }
    // Backtracking on |r|: near saturation the spin residual flattens and a full step can run away (the spin
    // moment is monotone in beta but bounded).
    const Eigen::VectorXd step = J.fullPivLu().solve(r);
    const double norm = r.norm();
    double lambda = 1;
    Eigen::VectorXd trial, rt;
    bool decreased = false;
    for (int h = 0; h < 30 && !decreased; ++h, lambda *= 0.5) {
      trial = u - lambda * step;
      decreased = residual(trial, rt) && rt.norm() < (1 - 1e-4 * lambda) * norm;
    }
    if (decreased) {
      u = trial;
      continue;
    }
    // Stalled (a local minimum of |r|, seen where the tread saturates in two-point contact): put beta at the spin
    // equilibrium of the other unknowns by a bracketed root of beta' (monotone in beta), then go on with Newton.
    if (++stalls > 5) break;
    auto spin = [&](double beta) {
      Eigen::VectorXd v = u, rv;
      v(0) = beta;
      return residual(v, rv) ? rv(0) : std::numeric_limits<double>::quiet_NaN();
    };
    const double f0 = spin(u(0));
    double a = u(0), b = u(0), fb = f0;
    for (double d = 0.01; d < 1e3 && std::isfinite(fb) && (fb > 0) == (f0 > 0); d *= 2) {
      a = b;
      b = u(0) + (f0 > 0 ? d : -d);  // beta' decreases with beta
      fb = spin(b);
    }
    const core::RootResult root = core::brent(spin, a, b, 1e-13);
    if (!root.converged) break;
    u(0) = root.x;
  }
  if (!s.converged) {
    s.message = stalls > 0 ? "Newton stalled: no decrease of the residual, even after re-solving the spin equilibrium"
                           : "Newton did not converge in 60 iterations";
    return s;
  }
  residual(u, r);  // leaves e at the solution
  s.message = "converged";
  s.beta = u(0);
  s.beta_fraction = base.geometry().nominal_radius() * u(0) / V;
  s.required_lateral_force = lateral_of(u);
  s.required_yaw_moment = moment_of(u);
  if (flex) {
    s.rail_deflection[0] = u(3);
    s.rail_deflection[1] = u(4);
  }
  s.e = e;
  s.lateral_force_norm = base.normalized_lateral_force(e);
  s.yaw_moment_norm = base.normalized_yaw_moment(e);
  if (!two) return s;

  // Two-point contact: the range of Q_in with both tread and flange pressing. At its ends one of the two forces
  // vanishes, and the steady state is the single-point one just on the tread (flange force zero) or just on the
  // flange (tread force zero) side of the jump.
  const double side = k == 0 ? 1.0 : -1.0;
  for (int end = 0; end < 2; ++end) {
    SteadyInput single{y + (end == 0 ? -1.0 : 1.0) * side * 1e-9, in.psi, in.station};
    const SteadyState b = steady_state(base, single);
    if (b.converged) s.two_point_range[end] = b.required_lateral_force;
  }
  const double N_flange = e.contact[k].N, N_tread = e.contact[2].N, N_other = e.contact[1 - k].N;
  auto end_text = [](double Q) { return std::isfinite(Q) ? fmt::format("{:.6g} N", Q) : std::string("unsolved"); };
  const std::string range = fmt::format(" (tread and flange both press for Q_in between {} where the flange force "
                                        "vanishes and {} where the tread force vanishes)",
                                        end_text(s.two_point_range[0]), end_text(s.two_point_range[1]));
  if (N_other < 0) {
    s.two_point = TwoPointStatus::other_wheel_lifts;
    s.message = fmt::format("no two-point steady state at Q_in = {:.6g} N: the {} wheel's normal force would be "
                            "{:.6g} N < 0 (wheel lift){}", in.lateral_force, k == 0 ? "right" : "left", N_other, range);
  } else if (N_tread < 0) {
    s.two_point = TwoPointStatus::tread_lifts;
    s.message = fmt::format("no two-point steady state at Q_in = {:.6g} N: the {} tread's normal force would be "
                            "{:.6g} N < 0: flange-only contact, the wheel climbs the flange{}",
                            in.lateral_force, wheel, N_tread, range);
  } else if (N_flange < 0) {
    s.two_point = TwoPointStatus::flange_lifts;
    s.message = fmt::format("no two-point steady state at Q_in = {:.6g} N: the {} flange's normal force would be "
                            "{:.6g} N < 0: the wheelset leaves the flange (tread contact, single point){}",
                            in.lateral_force, wheel, N_flange, range);
  } else {
    s.two_point = TwoPointStatus::compressive;
    s.message = "converged" + range;
    return s;
  }
  s.converged = false;
  return s;
}

}  // namespace wheelset::analysis
