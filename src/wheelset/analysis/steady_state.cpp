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

namespace {

SteadyState solve(const WheelsetModel& base, const SteadyInput& in, bool with_range);

// Two-point contact on flexible rails: y where the normal force of contact c (the flange k or the tread 2) vanishes,
// by secant steps on the two-point solution from y0 (N is close to linear in y: the rail spring takes the split).
// NaN when it does not converge. `Q` receives the required lateral force there.
double flexible_end(const WheelsetModel& base, const SteadyInput& in, int c, double y0, double N0, double& Q) {
  const double W = base.axle_load();
  const int k = in.contact == ContactMode::two_point_right ? 1 : 0;
  const double side = k == 0 ? 1.0 : -1.0;
  double ya = y0, Na = N0, yb = y0 + side * 1e-5;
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

SteadyState solve(const WheelsetModel& base, const SteadyInput& in, bool with_range) {
  require_finite(in.psi, "steady-state yaw", "rad");
  const bool flex = base.config().rails.flexible;
  const bool two = in.contact != ContactMode::single;
  const int k = in.contact == ContactMode::two_point_right ? 1 : 0;  // the two-point wheel
  const char* wheel = k == 0 ? "left" : "right";
  double y = in.y;
  double yf = 0;  // two-point: the jump of wheel k
  if (two) {
    const dynamics::GeometryLimits lim = base.geometry().limits();
    yf = k == 0 ? lim.flange_onset_left : lim.flange_onset_right;
    if (std::abs(yf) >= 1e8)
      throw InputError(fmt::format("the {} wheel's contact does not jump from tread to flange in this geometry: "
                                   "no two-point contact", wheel));
    if (flex) {
      require_finite(in.y, "two-point steady-state lateral displacement", "m");
    } else {
      require_finite(in.lateral_force, "two-point steady-state lateral force", "N");
      y = yf;
    }
  } else {
    require_finite(in.y, "steady-state lateral displacement", "m");
  }
  // Unknowns u: single (beta, Q, M[, y_rL, y_rR]), residuals beta', y'', psi''(, rail accelerations);
  // two-point, rigid rails (beta, M) with Q = Q_in, residuals beta', psi'' (y'' is not a freedom: the lateral
  // equation gives the normal forces);
  // two-point, flexible rails (beta, Q, M, y_r,other), residuals beta', y'', psi'', y_r,other''. The flanging rail's
  // y_rk = y - u_k follows from the lock (wheel k's contact at the jump) and y_rk'' = y'' by the lock, so the
  // lateral and rail-k equations give y'' and the tread/flange split (k_r y_rk = -sum F_y on rail k).
  const bool rigid_two = two && !flex, flex_two = two && flex;
  const int n = rigid_two ? 2 : flex_two ? 4 : flex ? 5 : 3;
  const double V = base.config().speed, W = base.axle_load();
  const double t = in.station / V;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd scale = rigid_two ? Eigen::VectorXd((Eigen::VectorXd(2) << 1e-3, 1e-3 * W).finished())
                                          : Eigen::VectorXd((Eigen::VectorXd(5) << 1e-3, 1e-3 * W, 1e-3 * W, 1e-7, 1e-7)
                                                                .finished()
                                                                .head(n));
  auto lateral_of = [&](const Eigen::VectorXd& v) { return rigid_two ? in.lateral_force : v(1); };
  auto moment_of = [&](const Eigen::VectorXd& v) { return rigid_two ? v(1) : v(2); };
  const int rail_k = k == 0 ? dynamics::kRailL : dynamics::kRailR;
  const int rail_o = k == 0 ? dynamics::kRailR : dynamics::kRailL;
  double y_rk = 0;  // flexible two-point: the flanging rail's deflection, set by the lock in every residual
  double Phi_f = 0;  // flexible two-point: the rigid table's roll at wheel k's jump (continuous there) [rad]
  if (flex_two) {
    dynamics::ConstraintGeometry at_jump;
    base.geometry().at(yf, in.psi, at_jump);
    Phi_f = at_jump.phi;
  }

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
    if (flex_two) {
      // The lock: u_k = y - y_rk where the flexible-rail construction (docs/model.md §5.1) puts wheel k's contact at
      // the jump y_f, y_f + r0 Phi(y_f) = u_k + r0 phi with phi that of the locked constraint (wheel k sampled at
      // y_f, the other wheel at its own solution, which depends on u_other only). This is where solve::simulate's
      // place() puts it (contact_position(k) = y_f), solved directly: the construction's free iteration does not
      // converge for u_k just below the jump when the other wheel's sample lies beyond it.
      x[rail_o] = v(3);
      const double uu[2] = {k == 0 ? yf : y - v(3), k == 0 ? y - v(3) : yf};  // (u_k unused with k fixed)
      dynamics::RelativeConstraint locked;
      base.geometry().at_relative(uu[0], uu[1], in.psi, locked, k, yf);
      y_rk = y - (yf + base.geometry().nominal_radius() * (Phi_f - locked.phi));
      x[rail_k] = y_rk;
    } else if (flex) {
      x[dynamics::kRailL] = v(3);
      x[dynamics::kRailR] = v(4);
    }
    double N[3] = {0.5 * W, 0.5 * W, 0.0};
    if (two) N[k] = N[2] = 0.25 * W;  // flange and tread of the two-point wheel
    if (!m.evaluate(t, x.data(), dx.data(), e, N, in.contact)) return false;
    r.resize(n);
    r(0) = dx[dynamics::kBeta];
    if (rigid_two) {
      r(1) = dx[dynamics::kPsid];
      return true;
    }
    r(1) = dx[dynamics::kYd];
    r(2) = dx[dynamics::kPsid];
    if (flex_two) {
      r(3) = dx[rail_o + 1];  // y_rk'' = y'' by the lock
    } else if (flex) {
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
  if (flex_two) {
    s.rail_deflection[k] = y_rk;
    s.rail_deflection[1 - k] = u(3);
  } else if (flex) {
    s.rail_deflection[0] = u(3);
    s.rail_deflection[1] = u(4);
  }
  s.e = e;
  s.lateral_force_norm = base.normalized_lateral_force(e);
  s.yaw_moment_norm = base.normalized_yaw_moment(e);
  if (!two) return s;

  const double N_flange = e.contact[k].N, N_tread = e.contact[2].N, N_other = e.contact[1 - k].N;
  auto end_text = [](double v, const char* unit) {
    return std::isfinite(v) ? fmt::format("{:.6g} {}", v, unit) : std::string("unsolved");
  };
  std::string at, range;
  if (flex) {
    // The range of y with both tread and flange pressing: its ends by secant steps on the two-point solution.
    if (with_range) {
      s.two_point_y_range[0] = flexible_end(base, in, k, y, N_flange, s.two_point_range[0]);
      s.two_point_y_range[1] = flexible_end(base, in, 2, y, N_tread, s.two_point_range[1]);
    }
    at = fmt::format("y = {:.6g} m (rail deflection {:.6g} m)", y, y_rk);
    if (with_range)
    {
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
    const double side = k == 0 ? 1.0 : -1.0;
    for (int end = 0; end < 2; ++end) {
      SteadyInput single{y + (end == 0 ? -1.0 : 1.0) * side * 1e-9, in.psi, in.station};
      const SteadyState b = solve(base, single, false);
      if (b.converged) s.two_point_range[end] = b.required_lateral_force;
    }
    at = fmt::format("Q_in = {:.6g} N", in.lateral_force);
    range = fmt::format(" (tread and flange both press for Q_in between {} where the flange force vanishes and {} "
                        "where the tread force vanishes)",
                        end_text(s.two_point_range[0], "N"), end_text(s.two_point_range[1], "N"));
  }
  if (N_other < 0) {
    s.two_point = TwoPointStatus::other_wheel_lifts;
    s.message = fmt::format("no two-point steady state at {}: the {} wheel's normal force would be {:.6g} N < 0 "
                            "(wheel lift){}", at, k == 0 ? "right" : "left", N_other, range);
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
    s.message = "converged" + range;
    return s;
  }
  s.converged = false;
  return s;
}

}  // namespace

SteadyState steady_state(const WheelsetModel& base, const SteadyInput& in) { return solve(base, in, true); }

}  // namespace wheelset::analysis
