#pragma once
// A rigid impact at several unilateral contacts (docs/model.md §5.6): Newton's impact law per contact in the
// kinetic-energy metric. With M the mass matrix of the coordinates Q, W the generalised directions of unit normal
// impulses (column c: the direction of contact c; W^T Q' is each contact's normal approach velocity, positive
// separating) and Q'- the velocity before, the velocity after is Q'+ = Q'- + M^-1 W P with impulses P and
//   P_c >= 0,   v_c+ = (W^T Q'+)_c >= -e min(v_c-, 0),   P_c (v_c+ + e min(v_c-, 0)) = 0     (complementarity)
// for a restitution coefficient e in [0, 1] (0: plastic). This linear complementarity problem in P has the
// Delassus matrix A = W^T M^-1 W; with A positive definite its solution is unique, found here by enumerating the
// active sets (at most 2^n for n contacts; n <= 4 in this model).

#include <Eigen/Dense>

namespace wheelset::dynamics {

struct ImpactSolution {
  bool solved = false;           ///< an active set satisfied every condition (within round-off)
  Eigen::VectorXd impulse;       ///< P per contact [N s] (generalised units of W)
  Eigen::VectorXd velocity;      ///< Q'+
  Eigen::VectorXd normal_after;  ///< v+ per contact (>= 0: separating or in contact)
  unsigned active = 0;           ///< bit c set: contact c carries an impulse (P_c > 0) or stays closed
  double energy_lost = 0;        ///< kinetic energy before minus after [J] (>= 0 for e = 0)
};

/// Solves the impact. `M` symmetric positive definite (nq x nq), `W` nq x n, `velocity` Q'- (nq), 0 <= e <= 1.
ImpactSolution unilateral_impact(const Eigen::MatrixXd& M, const Eigen::MatrixXd& W, const Eigen::VectorXd& velocity,
                                 double restitution = 0);

}  // namespace wheelset::dynamics
