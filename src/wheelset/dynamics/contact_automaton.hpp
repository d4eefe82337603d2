#pragma once
// The hybrid contact logic of a wheelset run (docs/model.md §5.6, §5.7), in one place: the contact mode, the
// witness functions whose zero crossings are its guards, and the reset maps (on_event) that place the contact at
// its jump, apply the impact and change the mode when one crosses. The time integration (solve/simulate) sees a
// system with witnesses and resets and knows nothing of contacts.

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "wheelset/core/side.hpp"
#include "wheelset/dynamics/model.hpp"

namespace wheelset::dynamics {

/// The witness functions, in this order; the other jumps within the treads follow the last one.
enum class Witness : int {
  normal_left = 0,  ///< N of contact 0 / W (falling: wheel lift; two-point contact on that wheel: its flange leaving)
  normal_right,     ///< N of contact 1 / W
  jump_left,        ///< single contact: the left wheel's contact position minus its flange onset (rising: strike)
  jump_right,       ///< the right wheel's, mirrored
  climb_left,       ///< the contact position minus the climb limit (rising: the flange crown is reached)
  climb_right,
  tread_two_point,  ///< two-point contact: the two-point wheel's tread normal force / W (falling: tread lift)
  flange_climb_left,   ///< the contact position minus where it leaves the maximum flange angle (rising: the climb)
  flange_climb_right,
  other_jumps,      ///< the first of the jumps within the treads (GeometryLimits::other_jumps, left then right)
};

enum class EventKind {
  flange_contact_begin, two_point_contact_begin, flange_contact_end, tread_lift, wheel_lift, wheel_climb,
  wheel_land,    ///< elastic: a flying wheel touches its rail again
  flange_climb,  ///< elastic: the flange patch passes the maximum flange angle towards the tip
  derailed,      ///< elastic: the flange crown rises above the rail-top plane
};
std::string_view to_string(EventKind k);

struct ContactEvent {
  double t = 0;  ///< [s]
  EventKind kind = EventKind::flange_contact_begin;
  core::Side wheel = core::Side::left;
  double height = std::numeric_limits<double>::quiet_NaN();    ///< wheel_land: the flight's largest height [m]
  double duration = std::numeric_limits<double>::quiet_NaN();  ///< wheel_land: the flight's duration [s]
};

/// The normal force of wheel w (0 left, 1 right): its tread and, in two-point contact, its flange [N].
double wheel_normal_force(const Evaluation& e, int w);

class ContactAutomaton {
 public:
  struct Options {
    bool stop_on_wheel_lift = true;  ///< a wheel lift ends the run (otherwise its witness is inactive)
    bool stop_on_climb = true;       ///< reaching the flange crown ends the run
  };
  /// What a reset leads to: go on, or the run ends (a wheel lifts or climbs) with a message.
  struct Reset {
    enum class Stop { none, wheel_lift, wheel_climb } stop = Stop::none;
    std::string message;
  };

  ContactAutomaton(const WheelsetModel& model, Options options);

  ContactMode mode() const { return mode_; }
  /// Holds each wheel's contact on the branch of the contact geometry where it lies at (t, x) (HeldBranches): in
  /// single contact the evaluations continue that branch smoothly beyond its jumps, which are crossed only by their
  /// events. Called at the start of a run; the resets call it wherever they place a contact.
  void hold(double t, const double* x);
  /// The branches held in single contact (none in two-point contact).
  const HeldBranches* held() const { return mode_ == ContactMode::single ? &held_ : nullptr; }
  /// Evaluates the model in the current mode (and held branches), carrying the normal-force memory from one
  /// evaluation to the next.
  bool evaluate(double t, const double* x, double* dxdt, Evaluation& e);
  /// The same without touching the memory (points that the integration does not see).
  bool evaluate_aside(double t, const double* x, double* dxdt, Evaluation& e) const;

  int num_witnesses() const;
  /// The witnesses at (t, x), from the evaluation e there (ok: e is valid; otherwise the memory's normal forces).
  void witnesses(double t, const double* x, bool ok, const Evaluation& e, double* g) const;
  /// The reset maps for the witnesses that fired at t (fired[i]: +1 rising, -1 falling, 0 not): x changes
  /// (placement at the jump, impact velocities), the mode may change, the events are recorded.
  Reset on_event(double t, std::vector<double>& x, const std::vector<int>& fired);
  /// The state after a reset, evaluated in its new mode: a normal force that the change of contact left negative
  /// is a wheel lift at once (its witness starts below zero, so its root would never be seen).
  Reset after_reset(double t, const Evaluation& e);

  const std::vector<ContactEvent>& events() const { return events_; }
  double impact_energy() const { return impact_energy_; }  ///< kinetic energy lost at contact jumps [J]
  long tread_jumps() const { return tread_jumps_; }
  /// Strikes whose hop was below contact.hop_tolerance, resolved as the Zeno limit (two-point contact), and the
  /// largest such hop [m].
  long zeno_strikes() const { return zeno_strikes_; }
  double max_hop() const { return max_hop_; }
  long evaluations() const { return evaluations_; }
  long iterations() const { return iterations_; }

 private:
  double flange_onset(int k) const { return k == 0 ? lim_.flange_onset_left : lim_.flange_onset_right; }
  void place_at(double t, std::vector<double>& x, int k, double y_jump, double side);
  bool outward(double t, const std::vector<double>& x, int k) const;
  void cross_without_impulse(double t, std::vector<double>& x, int k, double y_jump);
  Reset strike(double t, std::vector<double>& x, int k);
  Reset on_event_single(double t, std::vector<double>& x, const std::vector<int>& fired);
  Reset on_event_two_point(double t, std::vector<double>& x, const std::vector<int>& fired);
  void record(double t, EventKind kind, int wheel) { events_.push_back({t, kind, core::side_of(wheel)}); }

  const WheelsetModel& model_;
  Options opt_;
  GeometryLimits lim_;
  ContactMode mode_ = ContactMode::single;
  HeldBranches held_;
  NormalForceMemory memory_;
  std::vector<double> dx_;
  Evaluation probe_;
  std::vector<ContactEvent> events_;
  double impact_energy_ = 0;
  long tread_jumps_ = 0, zeno_strikes_ = 0, evaluations_ = 0, iterations_ = 0;
  double max_hop_ = 0;
};

}  // namespace wheelset::dynamics
