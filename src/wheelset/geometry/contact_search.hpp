#pragma once
// Rigid contact search for a wheelset on a track (docs/geometry.md, "Contact search").
//
// For a lateral displacement y the wheelset centre height h and roll phi are found such that both wheels touch
// their rails without penetration. With the wheel meridian point P(Y) = (y + Y cos(phi) + rho(Y) sin(phi),
// h + Y sin(phi) - rho(Y) cos(phi)) (axial coordinate Y, radius rho), the vertical gap of wheel i is
//     G_i(Y; y, h, phi) = P_z(Y) - eta_i(P_y(Y)),
// and the contact is the global minimum over Y; the constraint is min_Y G_L = min_Y G_R = 0. Because G is linear in
// h with unit slope, this is one equation in phi (Newton with the envelope derivative dG/dphi), then h = -min G.
// The global minimum is found by a scan over the wheel and rail sample points (so that a knife edge or a thin rail
// feature is not missed) followed by a safeguarded Newton refinement of every local minimum within the secondary
// window. A contact jump (the global minimum moving to another local minimum) is located by bisection: at that y
// both minima are zero (two-point contact).
//
// Exact derivatives along y (implicit differentiation of the two constraints, envelope theorem):
//   [1  G_phi,L; 1  G_phi,R] [h'; phi'] = [eta'_L; eta'_R]
//   h'' + G_phi,i phi'' = -(G_yy + 2 G_yphi phi' + G_phiphi phi'^2 - (G_Yy + G_Yphi phi')^2 / G_YY)_i
//   Y_i' = -(G_Yy + G_Yphi phi')_i / G_YY,i
// Yaw: the same minimisation over the wheel surface of revolution (axial Y and angle theta on the wheel circle),
// p_y = y + Y cos(phi) cos(psi) + rho (sin(theta) sin(psi) + cos(theta) sin(phi) cos(psi)),
// p_z = h + Y sin(phi) - rho cos(theta) cos(phi), G = p_z - eta(p_y), minimised over (Y, theta) by Newton,
// following each branch; z_psipsi = (16 D(h) - D(2h)) / (6 h^2) with D(x) = z(y, x) - z(y, 0) (z is even in psi).

#include <optional>

#include "wheelset/geometry/contact_table.hpp"
#include "wheelset/geometry/wheelset_track.hpp"

namespace wheelset::geometry {

struct SearchOptions {
  double y_min = -0.060;                 ///< lower end of the range [m] (< 0); the table stops earlier at the
                                         ///< climb limit (flange crown) or a profile end
  double y_max = 0.060;                  ///< upper end [m] (> 0)
  double step = 5e-5;                    ///< table step [m], in (0, 1 mm]
  bool stop_at_climb_limit = true;       ///< end the table where a contact reaches a flange crown
  double two_point_tolerance = 1e-5;     ///< [m] a second contact within this vertical gap is touching
  double secondary_window = 0.005;       ///< [m] report the second candidate contact up to this gap
  double jump_separation = 1e-3;         ///< [m] a move of the contact point on the wheel larger than this between
                                         ///< two steps (beyond the predicted move) is a contact jump
  double flange_angle_threshold = 0.5235987755982988;  ///< [rad] delta >= this counts as flange contact (30 deg)
  bool yaw_terms = true;                 ///< compute z_psipsi, phi_psipsi by the exact 3-D contact
  double yaw_step = 5e-3;                ///< [rad] difference step for the yaw terms
};

/// Builds the contact table. Throws InputError for impossible set-ups (profiles that never touch, a gauge too
/// narrow for the flanges to fit, a flange-back spacing that puts a flange on the rail head).
ContactTable build_contact_table(const WheelsetTrack& track, const SearchOptions& options = {});

/// The rigid contact state at one lateral displacement (psi = 0), by a global search. For tests and tools.
struct ContactState {
  double y = 0;
  double z = 0;    ///< centre height above the rail-top plane minus the mean r0 [m]
  double phi = 0;  ///< roll [rad]
  std::array<WheelContacts, 2> wheel{};
};
ContactState solve_contact(const WheelsetTrack& track, double y, const SearchOptions& options = {});

/// The exact 3-D rigid contact of the yawed wheelset at (y, psi), following the contact branch found at psi = 0.
/// Returns z and phi, and per wheel the angular position theta of the contact on the wheel circle (the lead
/// q = r sin(theta)). For tests of the yaw terms and of contact_lead().
struct YawedState {
  double z = 0, phi = 0;
  std::array<double, 2> theta{};  ///< [rad], positive ahead of bottom-dead-centre
  std::array<double, 2> r{};      ///< rolling radius at the contact [m]
  std::array<double, 2> Y{};      ///< the contact's axial coordinate on the wheel [m]
  bool converged = false;
};
YawedState solve_yawed(const WheelsetTrack& track, double y, double psi, const SearchOptions& options = {});

/// Flange-contact onset y on each side [m] (the first y where the active contact angle reaches the threshold),
/// found without building a table: a march in 0.5 mm steps of |y| from march_from (left, right; again from the
/// centre where the wheel is not below the threshold angle there or no crossing follows), then the crossing to
/// 1e-10 m. [left (> 0), right (< 0)]; NaN if not reached within +-y_limit.
std::array<double, 2> flange_onset(const WheelsetTrack& track, const SearchOptions& options = {},
                                   double y_limit = 0.030, std::array<double, 2> march_from = {0.0, 0.0});

/// The flange-back spacing that gives the target flange clearance [m] (mean of the two onsets' |y|), by a secant
/// search; the returned input has flange_back_spacing set. Throws InputError when no spacing in
/// [spacing_min, spacing_max] reaches it.
struct ClearanceResult {
  double flange_back_spacing = 0;  ///< [m]
  double clearance_left = 0;       ///< achieved onset on the left [m]
  double clearance_right = 0;      ///< achieved onset on the right [m] (> 0, as a distance)
  int evaluations = 0;
};
ClearanceResult spacing_for_clearance(const SetupInput& input, double clearance, const SearchOptions& options = {});

}  // namespace wheelset::geometry
