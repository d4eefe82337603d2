#pragma once
// What the lateral motion does (docs/model.md §8): run the non-linear model from an initial state and classify
// the motion from its successive cycles: a limit cycle (amplitude, period and offset repeat over several cycles,
// possibly after 2 or 3 cycles: period doubling), decay (the amplitude has fallen below a threshold and kept
// falling), growth, irregular (bounded, not repeating), a derailment outcome from the run's events, or not settled.
// A run stops early only once its class is certain (limit cycle or decay), through the simulator's monitor.

#include <functional>
#include <string>
#include <vector>

#include "wheelset/dynamics/model.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"

namespace wheelset::analysis {

/// interrupted: SIGINT or SIGTERM stopped the run (core/interrupt.hpp); no verdict.
enum class CycleOutcome { limit_cycle, decay, growth, irregular, wheel_lift, wheel_climb, derailed, not_settled, failure,
                          interrupted };
std::string_view outcome_name(CycleOutcome o);

/// Every threshold of the classification. The defaults are the ones the CLI and the studies use.
struct LimitCycleOptions {
  int repeats = 4;               ///< a limit cycle repeats this many times; decay and growth hold over as many cycles
  int max_period_cycles = 3;     ///< a limit cycle may close after 1, 2 or up to this many oscillations
  double tolerance = 2e-3;       ///< relative agreement of amplitude, period and offset of repeating cycles [-]
  double decay_amplitude = 1e-5; ///< amplitude below which a falling motion has decayed [m]
  double hysteresis = 1e-6;      ///< a peak counts once the motion has turned back by this much [m]
  /// ... and by this fraction of the last swing's half height (peak to peak / 2), so that the few-micrometre rebounds
  /// of an elastic flange strike are not taken for swings [-]
  double relative_hysteresis = 0.1;
  double min_time = 1.0;         ///< no verdict from the cycles that end before this time [s] (transients)
  int irregular_cycles = 8;      ///< cycles after min_time without repetition or trend, whose amplitude or period
                                 ///< turns back and forth at least twice, make the motion irregular
};

/// One oscillation of y, from one upward crossing of its midline to the next.
struct Cycle {
  double t = 0;          ///< time of the upward midline crossing that ends it [s]
  double amplitude = 0;  ///< half the distance between its maximum and its minimum [m]
  double offset = 0;     ///< midline: the mean of its maximum and minimum [m]
  double period = 0;     ///< time since the previous crossing [s] (0 for the first)
};

/// The classification of a motion.
struct CycleVerdict {
  CycleOutcome outcome = CycleOutcome::not_settled;
  double amplitude = 0;      ///< limit cycle: mean amplitude of its oscillations; otherwise the last cycle's [m]
  double amplitude_min = 0;  ///< smallest and largest cycle amplitude after min_time (limit cycle: of the
  double amplitude_max = 0;  ///< repeating cycles) [m]
  double frequency = 0;      ///< [Hz] of the oscillations (limit cycle: their mean; otherwise the last cycle's)
  int period_cycles = 0;     ///< limit cycle: after how many oscillations it repeats (1 simple, 2 period doubling)
  std::string message;       ///< the reason, with the thresholds
};

/// Classifies a motion from the points of y(t), y'(t) fed in time order (every accepted step suffices: peaks and
/// crossings are located on the cubic Hermite interpolant between points).
class CycleDetector {
 public:
  explicit CycleDetector(const LimitCycleOptions& o) : opt_(o) {}
  /// Feeds one point; returns true when it completes a cycle.
  bool add(double t, double y, double yd);
  /// True once the class is certain (limit cycle or decay): the run may stop.
  bool decided() const { return decided_; }
  /// The decided class, or else what the motion is if the run ends here.
  CycleVerdict verdict() const;
  const std::vector<Cycle>& cycles() const { return cycles_; }

 private:
  void check();
  CycleVerdict repeating(int p) const;
  bool monotone(int sign) const;
  int turns() const;
  LimitCycleOptions opt_;
  int n_ = 0;
  double t0_ = 0, y0_ = 0, d0_ = 0;  // the previous point
  bool seek_max_ = true;             // direction of the current swing
  double cand_ = 0;                  // extreme value of the current swing so far
  bool have_max_ = false, have_min_ = false;
  double last_max_ = 0, last_min_ = 0;
  bool armed_ = false;               // a minimum is confirmed: waiting for the upward midline crossing
  double midline_ = 0, last_cross_ = -1;
  double recent_abs_ = 0;            // largest |y| since the last cycle (or the start)
  std::vector<Cycle> cycles_;
  bool decided_ = false;
  CycleVerdict verdict_;
};

struct LimitCycleResult {
  double speed = 0;        ///< [m/s]
  double initial_y = 0;    ///< [m]
  CycleVerdict verdict;
  double time = 0;         ///< time at which the run stopped [s]
  double max_abs_y = 0;    ///< over the whole run [m]
  double max_LV = 0;       ///< over the whole run, both wheels [-]
  int flange_strikes = 0;  ///< flange contacts that began
  std::string message;     ///< the simulation's own end (termination message)
  std::vector<Cycle> cycles;
  /// The state at the last upward midline crossing (on the tread, single contact): a start for the next speed of
  /// a continuation; has_section is false if the motion never crossed.
  solve::InitialState section;
  bool has_section = false;
};

/// Runs one case until its class is certain or `simulation.end_time`.
LimitCycleResult limit_cycle(const dynamics::WheelsetModel& model, const solve::InitialState& initial,
                             const solve::SimulationOptions& simulation, const LimitCycleOptions& options = {});
/// The same on the elastic normal contact: each run starts at rest on the rails at (y, psi) (z and phi solved) with
/// the initial rates; a flange strike is a flange patch that appears; a wheel lift does not end the run, a
/// derailment does.
LimitCycleResult limit_cycle(const dynamics::ElasticModel& model, const solve::InitialState& initial,
                             const solve::SimulationOptions& simulation, const LimitCycleOptions& options = {});

/// Follows the attractor in speed (a bifurcation diagram): the first speed from `initial`, each next one from the
/// previous run's section state. The branch ends after the first run whose motion is not sustained (decay,
/// derailment or a failure). `model_at(speed)` builds the model at a speed.
std::vector<LimitCycleResult> follow_attractor(
    const std::function<dynamics::WheelsetModel(double speed)>& model_at, const std::vector<double>& speeds,
    const solve::InitialState& initial, const std::function<solve::SimulationOptions(double speed)>& simulation_at,
    const LimitCycleOptions& options = {});
std::vector<LimitCycleResult> follow_attractor(
    const std::function<dynamics::ElasticModel(double speed)>& model_at, const std::vector<double>& speeds,
    const solve::InitialState& initial, const std::function<solve::SimulationOptions(double speed)>& simulation_at,
    const LimitCycleOptions& options = {});

/// Whether a motion is sustained (a limit cycle, growth, irregular or unsettled motion; not decay or derailment).
bool sustained(CycleOutcome o);

}  // namespace wheelset::analysis
