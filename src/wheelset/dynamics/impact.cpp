#include "wheelset/dynamics/impact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "wheelset/core/error.hpp"

namespace wheelset::dynamics {

ImpactSolution unilateral_impact(const Eigen::MatrixXd& M, const Eigen::MatrixXd& W, const Eigen::VectorXd& velocity,
                                 double restitution) {
  const auto n = static_cast<int>(W.cols());
  WHEELSET_ASSERT(n <= 8 && M.rows() == W.rows() && velocity.size() == W.rows());
  WHEELSET_ASSERT(restitution >= 0 && restitution <= 1);
  const Eigen::LDLT<Eigen::MatrixXd> Mf(M);
  const Eigen::MatrixXd MiW = Mf.solve(W);
  const Eigen::MatrixXd A = W.transpose() * MiW;
  const Eigen::VectorXd v0 = W.transpose() * velocity;
  // The target of each contact: v+ >= b with b = -e min(v-, 0).
  Eigen::VectorXd b(n);
  for (int c = 0; c < n; ++c) b(c) = -restitution * std::min(v0(c), 0.0);
  // Round-off scale of the velocities and impulses, for the sign tests.
  const double vs = std::max(v0.cwiseAbs().maxCoeff(), 1e-12), tol = 1e-9 * vs;
  const double Ps = vs / std::max(A.cwiseAbs().maxCoeff(), 1e-300);
  ImpactSolution best;
  double best_violation = std::numeric_limits<double>::infinity();
  for (unsigned set = 0; set < (1u << n); ++set) {
    Eigen::VectorXd P = Eigen::VectorXd::Zero(n);
    std::vector<int> idx;
    for (int c = 0; c < n; ++c)
      if (set & (1u << c)) idx.push_back(c);
    const auto m = static_cast<int>(idx.size());
    if (m > 0) {
      Eigen::MatrixXd As(m, m);
      Eigen::VectorXd rhs(m);
      for (int i = 0; i < m; ++i) {
        rhs(i) = b(idx[i]) - v0(idx[i]);
        for (int j = 0; j < m; ++j) As(i, j) = A(idx[i], idx[j]);
      }
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(As);
      if (!lu.isInvertible()) continue;
      const Eigen::VectorXd Ps_set = lu.solve(rhs);
      for (int i = 0; i < m; ++i) P(idx[i]) = Ps_set(i);
    }
    const Eigen::VectorXd v = v0 + A * P;
    // Violation: a pulling impulse, or a contact that penetrates past its target.
    double violation = 0;
    for (int c = 0; c < n; ++c) violation = std::max({violation, -P(c) / Ps * vs, b(c) - v(c)});
    if (violation < best_violation) {
      best_violation = violation;
      best.impulse = P;
      best.normal_after = v;
      best.active = set;
    }
    if (violation <= tol) break;
  }
  best.solved = best_violation <= tol;
  best.velocity = velocity + MiW * best.impulse;
  best.energy_lost = 0.5 * velocity.dot(M * velocity) - 0.5 * best.velocity.dot(M * best.velocity);
  return best;
}

}  // namespace wheelset::dynamics
