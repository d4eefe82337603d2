#include "wheelset/solve/method_choice.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace wheelset::solve {

namespace {
// Measured on the paper's case over 300 m (docs/model.md §5.7, "Stiff runs"): from y = 4 mm (no flange strikes)
// the implicit method took 2x (10 m/s) to 80x (1 m/s) less time; from 7 mm, with strikes, 5x less at 5 m/s (12
// strikes), 1.5x at 7 m/s (57), as much at 8 m/s (69, a ratio of 520 at the equilibrium) and 1.8x more at 10 m/s
// (84): every strike restarts it with a new Jacobian and short steps. Tighter, because the explicit method, held
// at its stability bound, is far more accurate than its tolerance asks (4 pm in y over 150 s at 2 m/s) and the
// implicit one at the same tolerance was not (0.05-0.33 um); so tightened, 3-15 nm (Cash-Karp's own error at
// 30 m/s is ~40 nm).
constexpr double kStiff = 500;
constexpr double kImplicitRtol = 0.01, kImplicitAtol = 0.1;

double stiffness_ratio(const RightHandSide& f, const std::vector<double>& x, const std::vector<double>& atol) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd J(n, n);
  std::vector<double> xp = x, fp(x.size()), fm(x.size());
  for (int j = 0; j < n; ++j) {
    const double h = 100 * (atol.empty() ? 1e-9 : atol[static_cast<std::size_t>(j)]);
    xp[j] = x[j] + h;
    const bool up = f(xp.data(), fp.data());
    xp[j] = x[j] - h;
    const bool down = f(xp.data(), fm.data());
    xp[j] = x[j];
    if (!up || !down) return 0;
    for (int i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2 * h);
  }
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
  double radius = 0, slowest = std::numeric_limits<double>::infinity();
  for (const auto& l : lambda) radius = std::max(radius, std::abs(l));
  for (const auto& l : lambda)
    if (std::abs(l.imag()) > 1e-9 * radius) slowest = std::min(slowest, std::abs(l.imag()));
  return std::isfinite(slowest) ? radius / slowest : 0.0;
}

}  // namespace

IntegratorOptions resolve_method(IntegratorOptions o, const RightHandSide& f, const std::vector<double>& x,
                                 double& stiffness) {
  if (o.method != Method::automatic) return o;
  stiffness = stiffness_ratio(f, x, o.atol);
  o.method = stiffness > kStiff ? Method::esdirk : Method::cash_karp;
  if (o.method == Method::esdirk) {
    o.rtol *= kImplicitRtol;
    for (double& a : o.atol) a *= kImplicitAtol;
  }
  return o;
}

}  // namespace wheelset::solve
