#pragma once
// Steady state (docs/model.md §6, §12.10): the model with the dynamic terms dropped. For a given lateral displacement y
// and yaw psi (angle of attack), all velocities zero and a constant curve, it solves for the spin equilibrium beta, the
// normal and creep forces, and the lateral force and yaw moment that must be applied to the wheelset (by a
// suspension) to hold it there. With flexible rails the rail deflections are solved too.
// Implementation: Newton (solve::solve_nonlinear, KINSOL) on (beta, Q, M[, y_rL, y_rR]) so that the spin, lateral and
// yaw accelerations (and the rail accelerations) of the full model vanish, with Q, M applied as the external lateral
// force and yaw moment of the evaluation's inputs (dynamics::Inputs: the model is not rebuilt).
//
// Two-point contact (tread and flange of one wheel k, docs/model.md §12.10 table). Rigid rails: y is locked at that
// wheel's contact jump, so the lateral equation determines the tread/flange split and Q must be given (Q_in). Newton
// then runs on (beta, M) so that the spin and yaw accelerations vanish. Flexible rails: y is given, u_k = y - y_rk is
// locked where wheel k's contact is at the jump (which fixes the flanging rail's deflection y_rk), the rail-k
// equation then splits tread and flange (k_r y_rk = -sum F_y on rail k) and Q is an output: Newton on
// (beta, Q, M, y_r,other) so that beta', y'' (= y_rk'' by the lock), psi'' and the other rail's acceleration vanish.

#include <limits>
#include <string>
#include <vector>

#include "wheelset/dynamics/model.hpp"
#include "wheelset/solve/nonlinear.hpp"

namespace wheelset::analysis {

struct SteadyInput {
  /// lateral displacement [m] (ignored in two-point contact on rigid rails: the wheelset sits at the jump; with
  /// flexible rails it is the input that sets the flanging rail's deflection y - u_k)
  double y = 0;
  double psi = 0;  ///< yaw, angle of attack [rad]
  double station = 0;  ///< position on the track [m] (selects curvature and cant; must be on a constant piece)
  /// single: one contact per wheel; two_point_left/right: tread and flange of that wheel.
  dynamics::ContactMode contact = dynamics::ContactMode::single;
  /// two-point contact on rigid rails: the applied lateral force Q_in along +y_T at the cg [N] (ignored with
  /// flexible rails, where the lateral force is an output)
  double lateral_force = 0;
};

/// Two-point contact: where the solution for the given Q_in (flexible rails: the given y) lies.
enum class TwoPointStatus {
  none,           ///< single-point contact
  compressive,    ///< tread, flange and the other wheel all press: a two-point steady state
  tread_lifts,    ///< N_tread < 0: Q_in (y) is beyond the flange-only limit (the wheel climbs the flange)
  flange_lifts,   ///< N_flange < 0: Q_in (y) is too small to hold the flange (the wheelset leaves it, tread contact)
  other_wheel_lifts  ///< the other wheel's normal force < 0 (wheel lift)
};
const char* two_point_status_name(TwoPointStatus s);

struct SteadyState {
  /// Newton converged and, in two-point contact, every normal force is compressive (otherwise false, with the
  /// numbers of the pulling solution kept and the reason in `message` and `two_point`).
  bool converged = false;
  std::string message;
  solve::SolverSummary solver;   ///< how Newton ended and what it cost
  double y = 0;                  ///< lateral displacement of the steady state (two-point, rigid: the jump) [m]
  double beta = 0;               ///< spin equilibrium perturbation [rad/s]
  double beta_fraction = 0;      ///< r0 beta / V: fractional change of the rolling speed [-]
  /// Q that holds the wheelset at y (along +y_T at the cg); two-point on rigid rails: Q_in [N]
  double required_lateral_force = 0;
  double required_yaw_moment = 0;     ///< M that holds it at psi (about z_T) [N m]
  double rail_deflection[2] = {0, 0}; ///< [m], flexible rails (two-point: the flanging rail's is y - u_k locked)
  dynamics::Evaluation e;        ///< forces, creepages, L/V at the steady state (two-point: contact[2] the tread)
  double lateral_force_norm = 0; ///< sum F_y / (mu W)
  double yaw_moment_norm = 0;    ///< sum M_z / (mu W a)
  TwoPointStatus two_point = TwoPointStatus::none;
  /// Two-point contact: Q_in at which the flange force vanishes and at which the tread force vanishes (the
  /// single-point required lateral forces on the tread and on the flange side of the jump) [N]; NaN if unsolved.
  /// Flexible rails: the required Q at the ends of two_point_y_range.
  double two_point_range[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  /// Two-point contact on flexible rails: y at which the flange force vanishes and at which the tread force
  /// vanishes [m]; NaN if unsolved (and on rigid rails).
  double two_point_y_range[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// Solves the steady state of `model` (its loads' lateral force and yaw moment are replaced by the unknowns, or in
/// two-point contact on rigid rails the lateral force by Q_in). Throws InputError for non-finite inputs or a wheel
/// whose geometry has no contact jump.
SteadyState steady_state(const dynamics::WheelsetModel& model, const SteadyInput& in);

}  // namespace wheelset::analysis
