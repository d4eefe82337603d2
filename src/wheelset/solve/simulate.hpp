#pragma once
// Time simulation of the wheelset model: integration with events located by root finding (flange contact
// begins/ends, wheel lift, wheel climb), output samples at a fixed interval, and a summary with the termination
// reason. A failed or blown-up integration is a result: it stops with a reason and keeps every sample so far.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/dynamics/contact_automaton.hpp"
#include "wheelset/dynamics/model.hpp"
#include "wheelset/solve/integrator.hpp"

namespace wheelset::solve {

struct InitialState {
  double y = 0;       ///< lateral displacement [m]
  double yd = 0;      ///< lateral velocity [m/s]
  double psi = 0;     ///< yaw [rad]
  double psid = 0;    ///< yaw rate [rad/s]
  double beta = 0;    ///< spin perturbation [rad/s]
};

struct SimulationOptions {
  double end_time = 1.0;         ///< [s], > 0
  double output_interval = 1e-3; ///< time between output samples [s], > 0
  IntegratorOptions integrator;  ///< method and tolerances
  bool stop_on_wheel_lift = true;
  bool stop_on_climb = true;
};

/// How a run ended. `interrupted`: SIGINT or SIGTERM asked to stop (core/interrupt.hpp); the run ends after the
/// step in progress, with everything up to it.
enum class Termination { end_time, wheel_lift, wheel_climb, integrator_failure, model_failure, monitor, derailed, interrupted };
std::string_view termination_name(Termination t);

/// A change of contact during the run (time, kind, wheel): dynamics/contact_automaton.hpp.
using EventRecord = dynamics::ContactEvent;

/// One output sample: time, state and the model's evaluation there.
struct Sample {
  double t = 0;
  std::vector<double> x;
  dynamics::Evaluation e;
};

/// Watches the solution after every accepted integration step and at every event (before and after the event's
/// change of state), with the state and the model's evaluation there (no extra evaluation: the event functions
/// were evaluated at the same point). Returns a reason to stop the run (Termination::monitor) or nothing.
using Monitor = std::function<std::optional<std::string>(double t, const double* x, const dynamics::Evaluation& e)>;

struct SimulationResult {
  Termination termination = Termination::end_time;
  double t_end = 0;                 ///< time reached [s]
  std::string message;              ///< the reason in words
  std::vector<EventRecord> events;
  IntegratorCounts counts;
  Method method = Method::cash_karp;  ///< the integration method used ("auto" resolved)
  /// "auto": the stiffness ratio at the initial state that chose the method (docs/model.md §5.7, "Stiff runs");
  /// NaN otherwise.
  double stiffness_ratio = std::numeric_limits<double>::quiet_NaN();
  long normal_iterations = 0;       ///< total normal-force iterations over all evaluations
  long evaluations = 0;             ///< model evaluations (right-hand sides, events and outputs)
  // Extrema over every accepted step, every event (before and after it) and every output sample: they do not
  // depend on the output interval (docs/outputs.md).
  double max_abs_y = 0;             ///< [m]
  double impact_energy = 0;         ///< kinetic energy lost in contact-jump impacts [J]
  long tread_jumps = 0;             ///< crossings of contact jumps other than tread -> flange (plastic impacts)
  long zeno_strikes = 0;            ///< flange strikes whose hop was below contact.hop_tolerance (two-point limit)
  double max_hop = 0;               ///< the largest of their hops [m]
  double max_LV[2] = {0, 0};        ///< per wheel [-]
  double min_N[2] = {1e300, 1e300}; ///< per wheel [N]
};

/// Runs the simulation; `on_sample` receives every output sample in time order (including the first and the
/// last, at the termination time); `monitor` (optional) may stop the run. Throws InputError for invalid options
/// or an initial state outside the table.
SimulationResult simulate(const dynamics::WheelsetModel& model, const InitialState& initial,
                          const SimulationOptions& options, const std::function<void(const Sample&)>& on_sample,
                          const Monitor& monitor = {});

/// The initial state vector for the model (rails at rest in their unloaded position).
std::vector<double> initial_vector(const dynamics::WheelsetModel& model, const InitialState& initial);

}  // namespace wheelset::solve
