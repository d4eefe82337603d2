#pragma once
// Linear stability of the wheelset about an equilibrium: numerical linearisation of the full non-linear
// right-hand side (central differences), eigenvalues (Eigen), modes, and the critical speed where the hunting
// mode's real part crosses zero (docs/model.md §7, §12.12-§12.14).

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "wheelset/dynamics/model.hpp"

namespace wheelset::analysis {

/// Which linear analysis (docs/model.md §12.12, E9).
enum class LinearMethod {
  classical,  ///< Kalker's linear law with coefficients frozen at the static loads (the "linear critical speed")
  full,       ///< the model as configured (creep law with saturation, load-dependent coefficients)
};
LinearMethod linear_method_from_name(const std::string& name);  ///< "classical" | "full"

/// The configuration used for a linear analysis of `base` by `method`.
dynamics::ModelConfig linear_config(dynamics::ModelConfig base, LinearMethod method);

/// Equilibrium with all velocities zero: solves for (y, psi, beta) so that their accelerations vanish, starting
/// from `guess` (a state vector). Throws DomainError if Newton does not converge.
std::vector<double> find_equilibrium(const dynamics::WheelsetModel& model, std::vector<double> guess);

/// Jacobian df/dx at x by central differences. Steps: 1e-6 m (y, rails), 1e-6 rad (psi), 1e-5 for rates and
/// 1e-4 rad/s for beta: small against the nonlinearity scales (mm, mrad), large against the normal-force
/// iteration noise (its tolerance is tightened to 1e-13 W for the linearisation).
Eigen::MatrixXd jacobian(const dynamics::WheelsetModel& model, const std::vector<double>& x, double t = 0);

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

/// A model factory: the analysis re-creates the model at each speed.
struct ModelFactory {
  dynamics::ModelConfig config;
  std::shared_ptr<const dynamics::GeometrySource> geometry;
  track::Track track;
  dynamics::WheelsetModel at_speed(double speed) const;
};

/// The linear analysis at one speed; a failed equilibrium or linearisation is that point's outcome (ok = false).
StabilityPoint stability_at(const ModelFactory& f, double speed);

struct CriticalSpeed {
  bool found = false;
  double speed = 0;      ///< [m/s]
  double frequency = 0;  ///< hunting frequency at the critical speed [Hz]
  std::string message;   ///< e.g. "unstable at every speed from ..." or "stable up to ..."
};

/// Smallest speed in [from, to] at which the hunting mode's real part crosses zero, located on a grid of n speeds
/// and refined by bisection to `tolerance` [m/s]. Speeds whose equilibrium fails are skipped.
CriticalSpeed critical_speed(const ModelFactory& f, double from, double to, int n, double tolerance = 1e-3);

}  // namespace wheelset::analysis
