#pragma once
// Systems of non-linear equations F(u) = 0 by SUNDIALS KINSOL (6.4): Newton's method with a line search, the
// Jacobian by central differences of F with a step per unknown, refreshed at every iteration. The solvers of the
// analysis layer (equilibrium, steady state) use it; the normal-force iteration inside a model evaluation does not
// (docs/model.md §5.4: it is the inner loop of the time integration, where a KINSOL call's set-up would cost more
// than the ~2.4 passes it takes).
// Failures are results, not exceptions: every solve returns a SolverSummary.

#include <Eigen/Dense>
#include <functional>
#include <string>

namespace wheelset::solve {

enum class SolverTermination {
  converged,          ///< max |F_i| below the tolerance
  max_iterations,     ///< the iteration cap was reached
  stalled,            ///< no step reduces |F| (the line search failed, or the step fell below round-off)
  evaluation_failed,  ///< F could not be evaluated at an iterate or next to it (for its Jacobian)
  no_root,            ///< a search over a range found no sign change (root searches, e.g. the critical speed)
};
const char* to_string(SolverTermination t);

/// What a solve did (after Ceres' Solver::Summary): how it ended, in words, and what it cost.
struct SolverSummary {
  SolverTermination termination = SolverTermination::evaluation_failed;
  std::string message;   ///< the termination in words
  int iterations = 0;    ///< Newton iterations
  int evaluations = 0;   ///< evaluations of F (the Jacobian's included)
  double residual = 0;   ///< max |F_i| at the returned u (NaN if F could not be evaluated there)
  bool converged() const { return termination == SolverTermination::converged; }
};

/// F at u into r (resized by the callee to u's size); false when F cannot be evaluated at u.
using Residual = std::function<bool(const Eigen::VectorXd& u, Eigen::VectorXd& r)>;

struct NewtonOptions {
  Eigen::VectorXd step;    ///< central-difference step per unknown (units of u), > 0: also the scale of u
  double tolerance = 1e-10;  ///< converged when max |F_i| < tolerance (units of F)
  int max_iterations = 50;
};

/// Solves F(u) = 0 from the u given; u receives the last iterate (the solution when converged).
SolverSummary solve_nonlinear(const Residual& F, Eigen::VectorXd& u, const NewtonOptions& options);

}  // namespace wheelset::solve
