#pragma once
// ContactTable: the rigid wheel-rail contact constraint of a wheelset on a track as functions of the lateral
// displacement y (and the yaw angle psi), for the dynamics (docs/model.md §12.4, E1).
//
// CONVENTIONS (docs/conventions.md, docs/model.md §12.1-§12.3). Track frame: y positive to the LEFT, z up. Wheelset
// lateral displacement y > 0 to the left; roll phi > 0 raises the left wheel; yaw psi counter-clockwise seen from
// above. Side sign s = +1 left, -1 right. SI units (m, rad). z is the height of the wheelset centre above the plane of
// the rail tops minus the mean nominal rolling radius r0 (so z(0) ~ 0; only differences matter to the dynamics).
// Contact angle delta is measured relative to the AXLE (roll is NOT included), delta > 0 when the normal force on
// the wheel has a lateral component towards the track centre, on either wheel. The angle of the contact normal to
// the track z axis is delta_L + phi (left) and delta_R - phi (right): add phi once, in the dynamics, never here.
//
// WHAT at(y, psi) GIVES (no allocation, O(log n); about 0.1-0.3 us):
//   z, dz/dy, d2z/dy2, phi, dphi/dy, d2phi/dy2 at (y, psi), plus the yaw partials z_psi, z_psipsi, z_ypsi (and the
//   same for phi; docs/model.md §12.4, E1), so that  dz/dt = z_y ydot + z_psi psidot,
//   d2z/dt2 = z_y ydd + z_psi psidd + z_yy ydot^2 + 2 z_ypsi ydot psidot + z_psipsi psidot^2.
//   Inside a branch z and phi are C2 in y (quintic Hermite through exact derivatives); at a contact jump (branch
//   boundary) they are continuous with a corner. at() at exactly a jump returns the branch on the +|y| side (the
//   flange side for a jump to the flange), with both contacts of that wheel.
//   Per wheel: the active contact(s): rolling radius r, contact angle delta, axial distance a of the contact circle
//   from the wheelset centre (> 0), lateral position of the contact point on the rail (track frame and rail-local),
//   on the wheel (profile coordinate), signed transverse curvatures of wheel and rail (convex > 0) and the Hertz gap
//   coefficients A, B (h = A x^2 + B y^2; contact::hertz(N, A, B, elastic) gives a, b at a load N), the zone (tread
//   or flange), and the second (two-point) candidate contact with its vertical gap when it is within the table's
//   secondary window: gap == 0 (<= two_point_tolerance) means two-point contact.
//
// YAW (docs/model.md §12.4 E1, §12.3). By the mirror symmetry x -> -x of rails that are straight prisms and wheels that
// are surfaces of revolution, z and phi are EVEN in psi for any profiles: z(y, psi) = z(y) + 1/2 z_psipsi(y) psi^2 +
// O(psi^4). The table stores z_psipsi(y) and phi_psipsi(y) from the EXACT 3-D contact of the yawed wheelset (wheel
// surface of revolution on prismatic rails, contact point free to lead on the wheel circle), by a Richardson
// central difference in psi along each contact branch (h = 5 mrad). Checked against the cone closed form
// z_psipsi(0) = -tan(delta0) (a - r0 tan(delta0)) (tests/geometry). Contact data (r, delta, a, ...) are those at
// psi = 0 (their psi-dependence is O(psi^2)) except the rolling radius, r(y, psi) = r + 1/2 r_psipsi psi^2 (on a
// 70-degree flank r_psipsi is ~10 m/rad^2: 1 mm at 10 mrad); the lead of the contact point on the wheel circle is
// contact_lead(), exact given (delta, psi, phi): pass the yawed roll at(y, psi).phi.
//
// EVENTS: events() gives per side the flange-contact onset, the two-point-contact positions (contact jumps), the
// maximum flange contact angle and where it is first reached, and the climb limit (contact reaching the flange
// crown), all in m / rad.
//
// FLEXIBLE RAILS: the table is for rigid rails (u_L = u_R = y). For independent rail displacements use
// SideTable (side_table.hpp): one wheel on one rail versus the relative displacement u_i = y - y_rail_i, combined by
// solve_flexible() into z, phi and their partial derivatives (docs/model.md §12.5 option b).
//
// CSV: io/contact_table_file.hpp, columns and units in docs/geometry.md.

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "wheelset/core/spline.hpp"
#include "wheelset/geometry/wheelset_track.hpp"

namespace wheelset::geometry {

enum class Zone : std::uint8_t { tread = 0, flange = 1 };
const char* to_string(Zone z);

/// One contact point of one wheel (docs/conventions.md signs).
struct ContactPoint {
  double r = 0;              ///< rolling radius [m]
  double dr_dy = 0;          ///< dr/dy along the table [-]
  double delta = 0;          ///< contact angle relative to the axle [rad], > 0: normal force towards the centre
  double ddelta_dy = 0;      ///< [rad/m]
  double a = 0;              ///< axial distance of the contact circle from the wheelset centre [m], > 0
  double da_dy = 0;          ///< [-]
  double y_rail = 0;         ///< lateral position of the contact point, track frame [m] (y left)
  double rail_local = 0;     ///< the same from the rail's gauge point (or origin), towards the field side [m]
  double wheel_local = 0;    ///< lateral coordinate on the wheel profile from the taping line, field side + [m]
  double k_wheel = 0;        ///< wheel transverse curvature at the contact [1/m], convex > 0 (throat < 0)
  double k_rail = 0;         ///< rail transverse curvature at the contact [1/m], convex > 0
  double A = 0;              ///< Hertz gap coefficient, rolling direction: cos(delta)/(2 r) [1/m]
  double B = 0;              ///< Hertz gap coefficient, lateral: (k_wheel + k_rail)/2 [1/m]; <= 0: conformal
  double gap = 0;            ///< vertical gap [m]: 0 for an active contact, >= 0 for a candidate not touching
  double r_psipsi = 0;       ///< d2r/dpsi2 at psi = 0 [m/rad^2] (active contact; at() returns r + r_psipsi psi^2/2)
  Zone zone = Zone::tread;   ///< tread or flange (delta >= the table's flange angle threshold)
  bool hertzian() const { return A > 0 && B > 0; }
};

/// What the dynamics reads of an active contact (a part of ContactPoint).
struct ActiveContact {
  double r = 0, dr_dy = 0, delta = 0, ddelta_dy = 0, a = 0, da_dy = 0;  ///< as in ContactPoint
  double A = 0, B = 0;                                                  ///< Hertz gap coefficients [1/m]
};

/// The active contact at y between two tabulated points at x0 (`a`) and x1 (`b`): r, delta and a by cubic Hermite
/// with their y-derivatives, r raised by q r_psipsi (q = psi^2/2, the yaw term; r_psipsi and B linearly), and the
/// rolling-direction curvature A = cos(delta)/(2 r). In two parts: the terms at y, then the contact at q.
struct ActiveTerms {
  core::Eval3 r, delta, a;
  double r_psipsi = 0, B = 0, cos_delta = 1;
};
ActiveTerms active_terms(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1);
ActiveContact active_at(const ActiveTerms& t, double q);
inline ActiveContact interpolate_active(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1,
                                        double q = 0) {
  return active_at(active_terms(a, b, y, x0, x1), q);
}

/// The same with every other field of ContactPoint linearly (the zone of the nearer point).
ContactPoint interpolate_contact(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1,
                                 double q = 0);

/// The contacts of one wheel at one y: contact[0] is the active one; contact[1], if count == 2, the second
/// (two-point) candidate: touching when gap <= two_point_tolerance, else the nearest other gap minimum.
struct WheelContacts {
  int count = 0;
  std::array<ContactPoint, 2> contact{};
  bool two_point(double tolerance) const { return count == 2 && contact[1].gap <= tolerance; }
};

/// The constraint's shape at (y, psi): z, phi and their partial derivatives.
struct TableShape {
  double y = 0, psi = 0;                ///< the query [m], [rad]
  double z = 0, z_y = 0, z_yy = 0;      ///< [m], [-], [1/m]
  double phi = 0, phi_y = 0, phi_yy = 0;///< [rad], [rad/m], [rad/m^2]
  double z_psi = 0, z_psipsi = 0, z_ypsi = 0;        ///< [m/rad], [m/rad^2], [1/rad]
  double phi_psi = 0, phi_psipsi = 0, phi_ypsi = 0;  ///< [-], [1/rad], [1/(m rad)]
};

/// Result of ContactTable::constraint_at(): what the dynamics reads.
struct ConstraintSample : TableShape {
  std::array<ActiveContact, 2> wheel{};  ///< the active contacts [left, right]
  std::array<Zone, 2> zone{};            ///< their zones (delta against the table's flange angle threshold)
};

/// Result of ContactTable::at().
struct TableSample : TableShape {
  std::array<WheelContacts, 2> wheel{};  ///< [left, right]
  int branch = 0;                        ///< branch index (increasing with y)
  bool in_range = true;                  ///< false: y outside [y_min, y_max]; the values are those at the nearest end
};

/// Events along the table for one side (NaN when absent).
struct SideEvents {
  double flange_onset_y = std::numeric_limits<double>::quiet_NaN();  ///< first y (from 0 towards this side) where the
                                                                     ///< active contact reaches the flange angle
                                                                     ///< threshold (or jumps past it) [m]
  std::vector<double> jump_y;               ///< contact jumps on this wheel = two-point contact positions [m]
  double max_contact_angle = std::numeric_limits<double>::quiet_NaN();    ///< largest delta on this wheel [rad]
  double max_contact_angle_y = std::numeric_limits<double>::quiet_NaN();  ///< first y where delta >= max - 1e-4 rad
  double climb_limit_y = std::numeric_limits<double>::quiet_NaN();        ///< contact on the flange crown [m]
};

struct TableEvents {
  std::array<SideEvents, 2> side{};  ///< [left, right]
  std::string end_reason_min, end_reason_max;  ///< why the table stops at y_min / y_max
};

/// Parameters the table was built with (kept for the CSV header and for at()).
struct TableInfo {
  double two_point_tolerance = 1e-5;   ///< [m] vertical gap below which a second contact is "touching"
  double flange_angle_threshold = 0.5235987755982988;  ///< [rad] delta from which a contact counts as flange
  double r0 = 0.46;                    ///< mean nominal rolling radius [m] (reference of z)
  bool has_yaw = false;                ///< z_psipsi / phi_psipsi columns are present
  bool has_curvatures = false;         ///< k_wheel / k_rail / A / B columns are present
  std::string description;             ///< set-up (profiles, spacing, gauge, inclination)
};

/// One tabulated point (exact values from the contact search or from a CSV file).
struct TablePoint {
  double y = 0;
  core::Eval3 z{}, phi{};              ///< value, d/dy, d2/dy2
  double z_psipsi = 0, phi_psipsi = 0;
  std::array<WheelContacts, 2> wheel{};
};

class ContactTable {
 public:
  ContactTable() = default;
  /// Builds from tabulated points, one vector per branch (each sorted by y, at least 2 points; consecutive branches
  /// share their boundary y). Missing derivatives (NaN in z.d1 etc.) are filled by not-a-knot splines per branch.
  ContactTable(std::vector<std::vector<TablePoint>> branches, TableEvents events, TableInfo info);

  /// Interpolated sample at (y, psi). Never allocates; y outside the table is clamped (in_range = false).
  TableSample at(double y, double psi = 0.0) const noexcept;
  /// The part of at() the dynamics reads, for a third of its cost: the same numbers, bit for bit (y clamped alike).
  void constraint_at(double y, double psi, ConstraintSample& out) const noexcept;

  /// The terms of a sample at one y that do not depend on psi (everything but the yaw's multiples): prepared once
  /// for a y queried again and again (the model holds a wheel's contact at a jump while its flange is locked), then
  /// constraint_at(prepared, psi) for a tenth of the cost of the query at y, with the same numbers bit for bit.
  struct Prepared {
    double y = 0;  // the query
    std::size_t branch = 0, k = 0;
    bool in_range = true;
    double y_clamped = 0;
    core::Eval3 z, phi, z2, phi2;
    std::array<ActiveTerms, 2> contact{};
  };
  Prepared prepare(double y) const noexcept;
  void constraint_at(const Prepared& p, double psi, ConstraintSample& out) const noexcept;

  /// The roll phi and its y-derivatives at (y, psi) alone (at()'s numbers, bit for bit): what the solves of the
  /// flexible rails' constraint iterate on.
  core::Eval3 roll_at(double y, double psi) const noexcept;
  /// The shape (z, phi and their partials) and each wheel's axial distance a with da/dy, alone (at()'s numbers).
  void shape_at(double y, double psi, TableShape& s, core::Eval3 axial[2]) const noexcept;

  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }
  const TableEvents& events() const { return events_; }
  const TableInfo& info() const { return info_; }
  std::size_t branch_count() const { return branches_.size(); }
  /// The y of the branch boundaries (contact jumps), ascending.
  std::vector<double> branch_boundaries() const;
  /// The tabulated points (per branch).
  const std::vector<std::vector<TablePoint>>& branches() const { return branches_; }
  /// Number of tabulated points (boundary points counted once per branch).
  std::size_t size() const;

  /// Longitudinal lead of a contact point ahead of the wheel-centre plane [m] at yaw psi and roll phi (docs/model.md
  /// §12.3): sin(theta) = [s tan(delta) sin(psi) cos(phi) + cos(theta) sin(psi) sin(phi)] / cos(psi), q = r sin(theta),
  /// solved exactly (fixed point, 3 iterations). To first order q = s r tan(delta) tan(psi).
  static double contact_lead(const ContactPoint& c, Side side, double psi, double phi);
  /// sin(theta) of the same relation.
  static double contact_lead_sin(double delta, Side side, double psi, double phi);

  /// Rolling-radius difference r_L - r_R of the active contacts at y [m].
  double delta_r(double y) const;

 private:
  // The interval of y (br[k].y <= y < br[k + 1].y, clamped to the branch; find()), and with it the shape's terms
  // there (locate(): prepare() without the contacts); the shape at psi from them.
  Prepared find(double y) const noexcept;
  Prepared locate(double y) const noexcept;
  static void shape(const Prepared& p, double psi, TableShape& s) noexcept;

  std::vector<std::vector<TablePoint>> branches_;
  std::vector<core::CubicSpline> z2_, phi2_;  // per branch: z_psipsi(y), phi_psipsi(y)
  TableEvents events_;
  TableInfo info_;
  double y_min_ = 0, y_max_ = 0;
};

}  // namespace wheelset::geometry
