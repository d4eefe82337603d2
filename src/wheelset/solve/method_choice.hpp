#pragma once
// simulation.method = "auto" (docs/model.md §5.7, "Stiff runs"): Cash-Karp, or the implicit ESDIRK where the run is
// stiff at its start, judged by the stiffness ratio of its right-hand side there.

#include <functional>
#include <vector>

#include "wheelset/solve/integrator.hpp"

namespace wheelset::solve {

/// The right-hand side at x into dxdt, without side effects on the run; false where it cannot be evaluated.
using RightHandSide = std::function<bool(const double* x, double* dxdt)>;

/// The options a run integrates with: o itself, unless its method is "auto"; then the stiffness ratio of f at x
/// into `stiffness` (the spectral radius of f's Jacobian over the angular frequency of its slowest oscillation, its
/// smallest |Im lambda| above 1e-9 of the radius; central differences with steps of 100 atol per state, 1e-7
/// without atol; eigenvalues by Eigen; 0 where f has no oscillation at x or cannot be evaluated next to it), and
/// the method it stands for: ESDIRK with rtol a hundred and atol ten times tighter above 500, otherwise Cash-Karp.
IntegratorOptions resolve_method(IntegratorOptions o, const RightHandSide& f, const std::vector<double>& x,
                                 double& stiffness);

}  // namespace wheelset::solve
