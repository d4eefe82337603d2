#pragma once
// Linear stability of the wheelset about an equilibrium: numerical linearisation of the full non-linear
// right-hand side (central differences), eigenvalues (Eigen), modes, and the critical speed where the hunting
// mode's real part crosses zero (docs/model.md §7, §12.12-§12.14).

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/dynamics/model.hpp"
#include "wheelset/solve/nonlinear.hpp"

namespace wheelset::analysis {

/// Which linear analysis (docs/model.md §12.12, E9).
enum class LinearMethod {
  classical,  ///< Kalker's linear law with coefficients frozen at the static loads (the "linear critical speed")
  full,       ///< the model as configured (creep law with saturation, load-dependent coefficients)
};
LinearMethod linear_method_from_name(const std::string& name);  ///< "classical" | "full"

/// The configuration used for a linear analysis of `base` by `method`.
dynamics::ModelConfig linear_config(dynamics::ModelConfig base, LinearMethod method);

/// An equilibrium with all velocities zero and how its solve ended.
struct Equilibrium {
  std::vector<double> x;         ///< state vector (the last iterate when not converged)
  solve::SolverSummary summary;  ///< Newton (KINSOL) on (y, psi, beta[, y_rL, y_rR]), their accelerations zero
};
/// The equilibrium at the inputs `in` (speed, loads), from the state `guess`.
Equilibrium find_equilibrium(const dynamics::WheelsetModel& model, const dynamics::Inputs& in,
                             std::vector<double> guess);

/// Jacobian df/dx at x by central differences. Steps: 1e-6 m (y, rails), 1e-6 rad (psi), 1e-5 for rates and
/// 1e-4 rad/s for beta: small against the nonlinearity scales (mm, mrad), large against the normal-force
/// iteration noise (linear_config tightens its tolerance to 1e-13 W). Nullopt where the normal forces cannot be
/// solved next to x.
std::optional<Eigen::MatrixXd> jacobian(const dynamics::WheelsetModel& model, const dynamics::Inputs& in,
                                        const std::vector<double>& x, double t = 0);

struct Mode {
  std::complex<double> eigenvalue;  ///< [1/s]
  double frequency = 0;             ///< damped frequency |Im|/(2 pi) [Hz]
  double damping_ratio = 0;         ///< -Re/|lambda| [-]
  bool oscillatory = false;         ///< Im != 0
};
/// Modes sorted by decreasing real part; conjugate pairs reported once (Im > 0).
std::vector<Mode> modes(const Eigen::MatrixXd& J);
/// The hunting mode: the oscillatory mode with the largest real part (frequency below 30 Hz). Returns false if none.
bool hunting_mode(const std::vector<Mode>& m, Mode& out);

struct StabilityPoint {
  double speed = 0;                 ///< [m/s]
  bool ok = true;                   ///< false: the equilibrium or the linearisation failed (message says why)
  std::string message;
  std::vector<double> equilibrium;  ///< state vector
  std::vector<Mode> modes;
  Mode hunting;
  bool has_hunting = false;
};

/// The linear analysis of `model` (made with linear_config) at one speed; a failed equilibrium or linearisation is
/// that point's outcome (ok = false). The equilibrium's Newton starts from `guess` (a state vector), or from rest.
StabilityPoint stability_at(const dynamics::WheelsetModel& model, double speed,
                            const std::vector<double>* guess = nullptr);

struct CriticalSpeed {
  bool found = false;
  double speed = 0;      ///< [m/s]
  double frequency = 0;  ///< hunting frequency at the critical speed [Hz]
  /// The search: converged (found to the tolerance), no_root (stable over the range, or unstable at its start),
  /// stalled (the bracket could not be refined: a speed between has no equilibrium), evaluation_failed (no speed
  /// has one). Its message says which in words ("hunting becomes unstable at ...", "stable up to ..."); iterations
  /// are the bisection steps, evaluations the linear analyses.
  solve::SolverSummary summary;
};

/// InputError ("<what>: the speeds must increase (b m/s after a m/s)") unless each speed exceeds the one before.
void require_increasing_speeds(const std::vector<double>& speeds, const std::string& what);

/// Smallest speed in [speeds.front(), speeds.back()] at which the hunting mode's real part crosses zero, located
/// on the grid `speeds` (at least two, increasing, else InputError) and refined by bisection to `tolerance` [m/s].
/// Speeds whose equilibrium fails are skipped.
CriticalSpeed critical_speed(const dynamics::WheelsetModel& model, const std::vector<double>& speeds,
                             double tolerance = 1e-3);
/// The same on n speeds evenly spaced from `from` to `to`.
CriticalSpeed critical_speed(const dynamics::WheelsetModel& model, double from, double to, int n, double tolerance = 1e-3);

}  // namespace wheelset::analysis
