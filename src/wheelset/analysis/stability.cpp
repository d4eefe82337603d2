#include "wheelset/analysis/stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "wheelset/core/error.hpp"

namespace wheelset::analysis {

using dynamics::Evaluation;
using dynamics::WheelsetModel;

LinearMethod linear_method_from_name(const std::string& name) {
  if (name == "classical") return LinearMethod::classical;
  if (name == "full") return LinearMethod::full;
  throw InputError(fmt::format("unknown linear analysis '{}' (known: classical, full)", name));
}

dynamics::ModelConfig linear_config(dynamics::ModelConfig base, LinearMethod method) {
  if (method == LinearMethod::classical) {
    base.contact.law = "linear";
    base.contact.frozen_coefficients = true;
  }
  base.contact.normal_tolerance = 1e-13;
  base.contact.max_iterations = 200;
  return base;
}

namespace {

bool eval(const WheelsetModel& m, const dynamics::Inputs& in, double t, const std::vector<double>& x,
          std::vector<double>& dx) {
  Evaluation e;
  double N[3] = {0.5 * m.axle_load(), 0.5 * m.axle_load(), 0.0};
  dx.resize(x.size());
  return m.evaluate(in, t, x.data(), dx.data(), e, N);
}

}  // namespace

Equilibrium find_equilibrium(const WheelsetModel& model, const dynamics::Inputs& in, std::vector<double> guess) {
  using dynamics::kBeta, dynamics::kPsi, dynamics::kY, dynamics::kYd, dynamics::kPsid;
  // Unknowns: y, psi, beta (and the rail displacements); residuals: their accelerations.
  std::vector<int> idx = {kY, kPsi, kBeta};
  std::vector<int> res = {kYd, kPsid, kBeta};
  if (model.config().rails.flexible) {
    idx.insert(idx.end(), {dynamics::kRailL, dynamics::kRailR});
    res.insert(res.end(), {dynamics::kRailLd, dynamics::kRailRd});
  }
  const int n = static_cast<int>(idx.size());
  auto at = [](const std::vector<int>& v, int j) { return static_cast<std::size_t>(v[static_cast<std::size_t>(j)]); };
  Equilibrium eq;
  eq.x = std::move(guess);
  for (int i : {kYd, kPsid}) eq.x[static_cast<std::size_t>(i)] = 0;
  std::vector<double> x = eq.x, dx;
  const solve::Residual F = [&](const Eigen::VectorXd& u, Eigen::VectorXd& r) {
    for (int j = 0; j < n; ++j) x[at(idx, j)] = u(j);
    if (!eval(model, in, 0, x, dx)) return false;
    r.resize(n);
    for (int j = 0; j < n; ++j) r(j) = dx[at(res, j)];
    return true;
  };
  Eigen::VectorXd u(n);
  for (int j = 0; j < n; ++j) u(j) = eq.x[at(idx, j)];
  solve::NewtonOptions options;
  options.step = Eigen::VectorXd((Eigen::VectorXd(5) << 1e-7, 1e-7, 1e-5, 1e-7, 1e-7).finished().head(n));
  options.tolerance = 1e-11;
  options.max_iterations = 50;
  eq.summary = solve::solve_nonlinear(F, u, options);
  for (int j = 0; j < n; ++j) eq.x[at(idx, j)] = u(j);
  return eq;
}

std::optional<Eigen::MatrixXd> jacobian(const WheelsetModel& model, const dynamics::Inputs& in,
                                        const std::vector<double>& x, double t) {
  const int n = model.state_size();
  Eigen::MatrixXd J(n, n);
  std::vector<double> dp, dm;
  for (int j = 0; j < n; ++j) {
    double h = 1e-5;
    if (j == dynamics::kY || j == dynamics::kPsi || j == dynamics::kRailL || j == dynamics::kRailR) h = 1e-6;
    if (j == dynamics::kBeta) h = 1e-4;
    std::vector<double> xp = x, xm = x;
    xp[static_cast<std::size_t>(j)] += h;
    xm[static_cast<std::size_t>(j)] -= h;
    if (!eval(model, in, t, xp, dp) || !eval(model, in, t, xm, dm)) return std::nullopt;
    for (int i = 0; i < n; ++i) J(i, j) = (dp[static_cast<std::size_t>(i)] - dm[static_cast<std::size_t>(i)]) / (2 * h);
  }
  return J;
}

std::vector<Mode> modes(const Eigen::MatrixXd& J) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(J, false);
  std::vector<Mode> out;
  for (int i = 0; i < J.rows(); ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    if (l.imag() < 0) continue;
    Mode m;
    m.eigenvalue = l;
    m.oscillatory = l.imag() > 1e-9 * std::max(1.0, std::abs(l));
    m.frequency = m.oscillatory ? l.imag() / (2 * std::numbers::pi) : 0.0;
    m.damping_ratio = std::abs(l) > 0 ? -l.real() / std::abs(l) : 0.0;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const Mode& a, const Mode& b) { return a.eigenvalue.real() > b.eigenvalue.real(); });
  return out;
}

bool hunting_mode(const std::vector<Mode>& ms, Mode& out) {
  for (const Mode& m : ms)
    if (m.oscillatory && m.frequency < 30.0) {
      out = m;
      return true;
    }
  return false;
}

StabilityPoint stability_at(const WheelsetModel& model, double speed, const std::vector<double>* guess) {
  require_positive(speed, "speed", "m/s");
  dynamics::Inputs in = model.inputs();
  in.speed = speed;
  StabilityPoint p;
  p.speed = speed;
  const Equilibrium eq = find_equilibrium(
      model, in, guess ? *guess : std::vector<double>(static_cast<std::size_t>(model.state_size()), 0.0));
  p.equilibrium = eq.x;
  if (!eq.summary.converged()) {  // this speed's outcome, not the end of a sweep
    p.ok = false;
    p.message = "equilibrium: " + eq.summary.message;
    return p;
  }
  const std::optional<Eigen::MatrixXd> J = jacobian(model, in, p.equilibrium);
  if (!J) {
    p.ok = false;
    p.message = "linearisation: the normal forces cannot be solved next to the equilibrium";
    return p;
  }
  p.modes = modes(*J);
  p.has_hunting = hunting_mode(p.modes, p.hunting);
  return p;
}

void require_increasing_speeds(const std::vector<double>& speeds, const std::string& what) {
  for (std::size_t k = 1; k < speeds.size(); ++k)
    if (!(speeds[k] > speeds[k - 1]))
      throw InputError(fmt::format("{}: the speeds must increase ({} m/s after {} m/s)", what, speeds[k],
                                   speeds[k - 1]));
}

CriticalSpeed critical_speed(const WheelsetModel& model, double from, double to, int n, double tolerance) {
  if (n < 2) throw InputError("the critical-speed search needs at least two speeds");
  std::vector<double> grid(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) grid[static_cast<std::size_t>(k)] = from + (to - from) * k / (n - 1);
  return critical_speed(model, grid, tolerance);
}

CriticalSpeed critical_speed(const WheelsetModel& model, const std::vector<double>& speeds, double tolerance) {
  if (speeds.size() < 2)
    throw InputError("the critical-speed search needs at least two speeds (one speed gives only its modes)");
  require_positive(speeds.front(), "lowest speed", "m/s");
  require_increasing_speeds(speeds, "critical-speed search");
  require_positive(tolerance, "critical-speed tolerance", "m/s");
  const int n = static_cast<int>(speeds.size());
  const double from = speeds.front(), to = speeds.back();
  CriticalSpeed c;
  solve::SolverSummary& s = c.summary;
  auto finish = [&](solve::SolverTermination t, std::string message) {
    s.termination = t;
    s.message = std::move(message);
    return c;
  };
  // The hunting mode's growth rate at v; nullopt where the equilibrium or the linearisation failed. Each
  // equilibrium starts from the last one found, its spin perturbation scaled with the speed (beta ~ V: the
  // braking spin creepage is nearly independent of V), so that Newton mostly needs one iteration.
  std::vector<double> last;
  double v_last = 0;
  auto growth = [&](double v) -> std::optional<double> {
    ++s.evaluations;
    std::vector<double> guess = last;
    if (!guess.empty()) guess[dynamics::kBeta] *= v / v_last;
    const StabilityPoint p = stability_at(model, v, guess.empty() ? nullptr : &guess);
    if (!p.ok) return std::nullopt;
    last = p.equilibrium;
    v_last = v;
    return p.has_hunting ? p.hunting.eigenvalue.real() : -1e300;
  };
  // Grid points that fail are skipped: the bracket runs from the last speed that worked.
  int k = 0;
  std::optional<double> g0;
  double v0 = from;
  for (; k < n && !g0; ++k) {
    v0 = speeds[static_cast<std::size_t>(k)];
    g0 = growth(v0);
  }
  if (!g0)
    return finish(solve::SolverTermination::evaluation_failed,
                  fmt::format("the equilibrium could not be found at any speed from {} to {} m/s", from, to));
  if (*g0 >= 0)
    return finish(solve::SolverTermination::no_root,
                  fmt::format("the hunting mode is unstable already at the lowest speed, {} m/s", v0));
  int failed = 0;
  for (; k < n; ++k) {
    const double v1 = speeds[static_cast<std::size_t>(k)];
    const std::optional<double> g1 = growth(v1);
    if (!g1) {
      ++failed;
      continue;
    }
    if (*g1 < 0) {
      v0 = v1;
      continue;
    }
    double lo = v0, hi = v1;
    while (hi - lo > tolerance) {
      ++s.iterations;
      const double mid = 0.5 * (lo + hi);
      const std::optional<double> gm = growth(mid);
      if (!gm) break;  // (the bracket so far is the answer: said in the message below)
      (*gm >= 0 ? hi : lo) = mid;
    }
    c.found = true;
    c.speed = 0.5 * (lo + hi);
    c.frequency = stability_at(model, c.speed).hunting.frequency;
    ++s.evaluations;
    s.residual = hi - lo;
    if (hi - lo > tolerance)
      return finish(solve::SolverTermination::stalled,
                    fmt::format("hunting becomes unstable between {:.4f} and {:.4f} m/s (the equilibrium could not "
                                "be found at a speed between)", lo, hi));
    return finish(solve::SolverTermination::converged, fmt::format("hunting becomes unstable at {:.4f} m/s", c.speed));
  }
  return finish(solve::SolverTermination::no_root,
                failed == 0 ? fmt::format("the hunting mode is stable at every speed up to {} m/s", to)
                            : fmt::format("the hunting mode is stable at every speed where the equilibrium was found, "
                                          "up to {} m/s ({} of the speeds without an equilibrium)", v0, failed));
}

}  // namespace wheelset::analysis
