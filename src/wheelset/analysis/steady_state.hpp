#pragma once
// Steady state (spec §6): the model with the dynamic terms dropped. For a given lateral displacement y and yaw
// psi (angle of attack), all velocities zero and a constant curve, it solves for the spin equilibrium beta, the
// normal and creep forces, and the lateral force and yaw moment that must be applied to the wheelset (by a
// suspension) to hold it there. With flexible rails the rail deflections are solved too.
// Implementation: Newton on (beta, Q, M[, y_rL, y_rR]) so that the spin, lateral and yaw accelerations (and the
// rail accelerations) of the full model vanish, with Q, M applied as external lateral force and yaw moment.
//
// Two-point contact (tread and flange of one wheel, spec §6 table, rigid rails only): y is locked at that wheel's
// contact jump, so the lateral equation determines the tread/flange split and Q must be given (Q_in). Newton then
// runs on (beta, M) so that the spin and yaw accelerations vanish.

#include <limits>
#include <string>
#include <vector>

#include "wheelset/dynamics/model.hpp"

namespace wheelset::analysis {

struct SteadyInput {
  double y = 0;    ///< lateral displacement [m] (ignored in two-point contact: the wheelset sits at the jump)
  double psi = 0;  ///< yaw, angle of attack [rad]
  double station = 0;  ///< position on the track [m] (selects curvature and cant; must be on a constant piece)
  /// single: one contact per wheel; two_point_left/right: tread and flange of that wheel (rigid rails only; a
  /// flexible-rail model throws InputError).
  dynamics::ContactMode contact = dynamics::ContactMode::single;
  double lateral_force = 0;  ///< two-point contact: the applied lateral force Q_in along +y_T at the cg [N]
};

/// Two-point contact: where the solution for the given Q_in lies.
enum class TwoPointStatus {
  none,           ///< single-point contact
  compressive,    ///< tread, flange and the other wheel all press: a two-point steady state
  tread_lifts,    ///< N_tread < 0: Q_in is beyond the flange-only limit (the wheel climbs the flange)
  flange_lifts,   ///< N_flange < 0: Q_in is too small to hold the flange (the wheelset leaves it, tread contact)
  other_wheel_lifts  ///< the other wheel's normal force < 0 (wheel lift)
};
const char* two_point_status_name(TwoPointStatus s);

struct SteadyState {
  /// Newton converged and, in two-point contact, every normal force is compressive (otherwise false, with the
  /// numbers of the pulling solution kept and the reason in `message` and `two_point`).
  bool converged = false;
  std::string message;
  double y = 0;                  ///< lateral displacement of the steady state (two-point: the contact jump) [m]
  double beta = 0;               ///< spin equilibrium perturbation [rad/s]
  double beta_fraction = 0;      ///< r0 beta / V: fractional change of the rolling speed [-]
  double required_lateral_force = 0;  ///< Q that holds the wheelset at y (along +y_T at the cg); two-point: Q_in [N]
  double required_yaw_moment = 0;     ///< M that holds it at psi (about z_T) [N m]
  double rail_deflection[2] = {0, 0}; ///< [m], flexible rails
  dynamics::Evaluation e;        ///< forces, creepages, L/V at the steady state (two-point: contact[2] the tread)
  double lateral_force_norm = 0; ///< sum F_y / (mu W)
  double yaw_moment_norm = 0;    ///< sum M_z / (mu W a)
  int iterations = 0;
  TwoPointStatus two_point = TwoPointStatus::none;
  /// Two-point contact: Q_in at which the flange force vanishes and at which the tread force vanishes (the
  /// single-point required lateral forces on the tread and on the flange side of the jump) [N]; NaN if unsolved.
  double two_point_range[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// Solves the steady state of `model` (its loads' lateral force and yaw moment are replaced by the unknowns, or in
/// two-point contact the lateral force by Q_in). Throws InputError for non-finite inputs, two-point contact on
/// flexible rails, or a wheel whose geometry has no contact jump.
SteadyState steady_state(const dynamics::WheelsetModel& model, const SteadyInput& in);

}  // namespace wheelset::analysis
