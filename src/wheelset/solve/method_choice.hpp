#pragma once
// simulation.method = "auto" (docs/model.md §5.7, "Stiff runs"): Cash-Karp, or the implicit ESDIRK where the run is
// stiff at its start, judged by the stiffness ratio of its right-hand side there.

#include <functional>
#include <vector>

#include "wheelset/solve/integrator.hpp"

namespace wheelset::solve {

/// The right-hand side at x into dxdt, without side effects on the run; false where it cannot be evaluated.
using RightHandSide = std::function<bool(const double* x, double* dxdt)>;

/// The spectral radius of f's Jacobian at x over the angular frequency of its slowest oscillation (its smallest
/// |Im lambda| above 1e-9 of the radius): central differences with steps of 100 atol per state (1e-7 without
/// atol), eigenvalues by Eigen. 0 where f has no oscillation at x or cannot be evaluated next to it.
double stiffness_ratio(const RightHandSide& f, const std::vector<double>& x, const std::vector<double>& atol);

/// The method and tolerances "auto" stands for at stiffness ratio s (the others unchanged): ESDIRK with rtol a
/// hundred and atol ten times tighter above 500, otherwise Cash-Karp.
IntegratorOptions automatic_choice(IntegratorOptions o, double s);

}  // namespace wheelset::solve
