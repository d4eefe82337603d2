#pragma once
// Time simulation of the wheelset on elastic normal contacts (dynamics/elastic_model.hpp, docs/model.md §5.8):
// no contact modes and no impacts, a wheel flies when its lowest gap opens and lands when it closes. Events,
// located by root finding: a wheel's lowest gap through zero (wheel_lift, wheel_land with the flight's height and
// duration), the flange patch passing the maximum flange angle towards the tip (flange_climb) and the flange crown
// rising above the rail-top plane (derailed: the run stops). Every sample is kept; a failed integration stops
// with integrator_failure.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/dynamics/elastic_model.hpp"
#include "wheelset/solve/simulate.hpp"

namespace wheelset::solve {

struct ElasticSample {
  double t = 0;
  std::vector<double> x;
  dynamics::ElasticEvaluation e;
};

struct ElasticResult {
  Termination termination = Termination::end_time;
  double t_end = 0;
  std::string message;
  std::vector<EventRecord> events;
  IntegratorCounts counts;
  Method method = Method::cash_karp;  ///< the integration method used ("auto" resolved)
  /// "auto": the stiffness ratio at the initial state that chose the method; NaN otherwise.
  double stiffness_ratio = std::numeric_limits<double>::quiet_NaN();
  long evaluations = 0;
  // Extrema over every accepted step's end, every event and every output sample (max |y| also inside the steps).
  double max_abs_y = 0;                    ///< [m]
  double max_LV[2] = {0, 0};               ///< per wheel [-]
  double min_N[2] = {1e300, 1e300};        ///< per wheel [N]
  double max_penetration = 0;              ///< [m]
  double max_height[2] = {0, 0};           ///< largest lowest gap while flying, per wheel [m]
  double flight_time[2] = {0, 0};          ///< total time in flight, per wheel [s]
  long non_hertzian = 0;                   ///< accepted steps with a conformal patch (held at a flat ellipse)
};

/// The state at rest on the rails at lateral displacement y and yaw psi: z and phi (and, with solve_spin, beta)
/// such that the vertical and roll (and spin) accelerations vanish at the model's speed, from a Newton iteration.
/// Throws InputError when no such state is found (the pose is off the rails).
std::vector<double> elastic_rest_state(const dynamics::ElasticModel& model, double y, double psi, double beta = 0,
                                       bool solve_spin = false);

/// The initial state: at rest on the rails at (y, psi) (z and phi solved), with the given velocities.
std::vector<double> elastic_initial_vector(const dynamics::ElasticModel& model, const InitialState& initial);

/// Sees the state and the evaluation at the end of every accepted step; returns a reason to stop the run
/// (Termination::monitor) or nothing.
using ElasticMonitor =
    std::function<std::optional<std::string>(double t, const double* x, const dynamics::ElasticEvaluation& e)>;

/// Runs from x0 (size ElasticModel::state_size()).
ElasticResult simulate_elastic(const dynamics::ElasticModel& model, const std::vector<double>& x0,
                               const SimulationOptions& options,
                               const std::function<void(const ElasticSample&)>& on_sample,
                               const ElasticMonitor& monitor = {});

}  // namespace wheelset::solve
