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

WheelsetModel ModelFactory::at_speed(double speed) const {
  dynamics::ModelConfig c = config;
  c.speed = speed;
  return WheelsetModel(c, geometry, track);
}

namespace {

bool eval(const WheelsetModel& m, double t, const std::vector<double>& x, std::vector<double>& dx) {
  Evaluation e;
  double N[3] = {0.5 * m.axle_load(), 0.5 * m.axle_load(), 0.0};
  dx.resize(x.size());
  return m.evaluate(t, x.data(), dx.data(), e, N);
}

}  // namespace

std::vector<double> find_equilibrium(const WheelsetModel& model, std::vector<double> x) {
  using dynamics::kBeta, dynamics::kPsi, dynamics::kY, dynamics::kYd, dynamics::kPsid;
  // Unknowns: y, psi, beta (and the rail displacements); residuals: their accelerations.
  std::vector<int> idx = {kY, kPsi, kBeta};
  std::vector<int> res = {kYd, kPsid, kBeta};
  if (model.config().rails.flexible) {
    idx.insert(idx.end(), {dynamics::kRailL, dynamics::kRailR});
    res.insert(res.end(), {dynamics::kRailLd, dynamics::kRailRd});
  }
  const int n = static_cast<int>(idx.size());
  for (int i : {kYd, kPsid}) x[static_cast<std::size_t>(i)] = 0;
  std::vector<double> dx;
  const double steps[] = {1e-7, 1e-7, 1e-5, 1e-7, 1e-7};
  for (int it = 0; it < 50; ++it) {
    if (!eval(model, 0, x, dx)) throw DomainError("equilibrium: the normal forces cannot be solved");
    Eigen::VectorXd r(n);
    for (int k = 0; k < n; ++k) r(k) = dx[static_cast<std::size_t>(res[static_cast<std::size_t>(k)])];
    if (r.cwiseAbs().maxCoeff() < 1e-11) return x;
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      std::vector<double> xp = x, xm = x, dp, dm;
      const double h = steps[j];
      xp[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] += h;
      xm[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] -= h;
      if (!eval(model, 0, xp, dp) || !eval(model, 0, xm, dm)) throw DomainError("equilibrium: evaluation failed");
      for (int k = 0; k < n; ++k) {
        const auto rk = static_cast<std::size_t>(res[static_cast<std::size_t>(k)]);
        J(k, j) = (dp[rk] - dm[rk]) / (2 * h);
      }
    }
    const Eigen::VectorXd d = J.fullPivLu().solve(r);
    for (int j = 0; j < n; ++j) x[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] -= d(j);
  }
  throw DomainError("equilibrium: Newton did not converge in 50 iterations");
}

Eigen::MatrixXd jacobian(const WheelsetModel& model, const std::vector<double>& x, double t) {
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
    if (!eval(model, t, xp, dp) || !eval(model, t, xm, dm))
      throw DomainError("linearisation: the normal forces cannot be solved next to the equilibrium");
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

StabilityPoint stability_at(const ModelFactory& f, double speed) {
  const WheelsetModel m = f.at_speed(speed);
  StabilityPoint p;
  p.speed = speed;
  try {
    p.equilibrium = find_equilibrium(m, std::vector<double>(static_cast<std::size_t>(m.state_size()), 0.0));
    p.modes = modes(jacobian(m, p.equilibrium));
  } catch (const DomainError& e) {  // this speed's outcome, not the end of a sweep
    p.ok = false;
    p.message = e.what();
    return p;
  }
  p.has_hunting = hunting_mode(p.modes, p.hunting);
  return p;
}

CriticalSpeed critical_speed(const ModelFactory& f, double from, double to, int n, double tolerance) {
  require_positive(from, "lowest speed", "m/s");
  if (!(to > from)) throw InputError(fmt::format("speed range {}:{} m/s must increase", from, to));
  if (n < 2) throw InputError("the speed grid needs at least 2 speeds");
  require_positive(tolerance, "critical-speed tolerance", "m/s");
  // The hunting mode's growth rate at v; nullopt where the equilibrium or the linearisation failed.
  auto growth = [&](double v) -> std::optional<double> {
    const StabilityPoint p = stability_at(f, v);
    if (!p.ok) return std::nullopt;
    return p.has_hunting ? p.hunting.eigenvalue.real() : -1e300;
  };
  CriticalSpeed c;
  // Grid points that fail are skipped: the bracket runs from the last speed that worked.
  int k = 0;
  std::optional<double> g0;
  double v0 = from;
  for (; k < n && !g0; ++k) {
    v0 = from + (to - from) * k / (n - 1);
    g0 = growth(v0);
  }
  if (!g0) {
    c.message = fmt::format("the equilibrium could not be found at any speed from {} to {} m/s", from, to);
    return c;
  }
  if (*g0 >= 0) {
    c.message = fmt::format("the hunting mode is unstable already at the lowest speed, {} m/s", v0);
    return c;
  }
  int failed = 0;
  for (; k < n; ++k) {
    const double v1 = from + (to - from) * k / (n - 1);
    const std::optional<double> g1 = growth(v1);
    if (!g1) {
      ++failed;
      continue;
    }
    if (*g1 >= 0) {
      double lo = v0, hi = v1;
      while (hi - lo > tolerance) {
        const double mid = 0.5 * (lo + hi);
        const std::optional<double> gm = growth(mid);
        if (!gm) break;  // (the bracket so far is the answer: said in the message below)
        (*gm >= 0 ? hi : lo) = mid;
      }
      c.found = true;
      c.speed = 0.5 * (lo + hi);
      const StabilityPoint p = stability_at(f, c.speed);
      c.frequency = p.hunting.frequency;
      c.message = hi - lo > tolerance
                      ? fmt::format("hunting becomes unstable between {:.4f} and {:.4f} m/s (the equilibrium could not "
                                    "be found at a speed between)", lo, hi)
                      : fmt::format("hunting becomes unstable at {:.4f} m/s", c.speed);
      return c;
    }
    v0 = v1;
  }
  c.message = failed == 0 ? fmt::format("the hunting mode is stable at every speed up to {} m/s", to)
                           : fmt::format("the hunting mode is stable at every speed where the equilibrium was found, up "
                                         "to {} m/s ({} of the speeds without an equilibrium)", v0, failed);
  return c;
}

}  // namespace wheelset::analysis
