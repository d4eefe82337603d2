#pragma once
// What the wheelset model needs to know of the wheel-rail contact geometry at a wheelset position, and nothing
// more: the kinematic constraint z(y, psi), phi(y, psi) with its derivatives, and each wheel's contact point.
// Implemented by the geometry layer's contact tables (table_geometry.hpp) and, in the tests, by exact
// reference problems. Frames and signs: docs/conventions.md.

#include <limits>
#include <vector>

#include "wheelset/core/spline.hpp"

namespace wheelset::dynamics {

/// The contact of one wheel with its rail.
struct WheelContact {
  double r = 0;       ///< rolling radius [m]
  double delta = 0;   ///< contact angle relative to the axle [rad]; > 0: normal force on the wheel points to the track centre
  double axial = 0;   ///< axial distance of the contact circle from the wheelset centre [m], > 0
  double axial_y = 0; ///< d(axial)/dy along the rigid constraint [-]
  double r_y = 0;     ///< dr/dy along the rigid constraint [-]
  double delta_y = 0; ///< d(delta)/dy along the rigid constraint [rad/m]
  double ka = 0;      ///< Hertz semi-axis in the rolling direction per N^(1/3): a = ka N^(1/3) [m N^(-1/3)]
  double kb = 0;      ///< Hertz lateral semi-axis per N^(1/3) [m N^(-1/3)]
  bool flange = false;  ///< the contact is on the flange (friction mu_flange applies)
};

/// z(y, psi) and phi(y, psi) of the rigid two-contact constraint, their first and second partial derivatives, and
/// the two contacts. z is the rise of the centre of gravity above its centred height [m]; phi the roll [rad].
struct ConstraintGeometry {
  double z = 0, z_y = 0, z_psi = 0, z_yy = 0, z_ypsi = 0, z_psipsi = 0;
  double phi = 0, phi_y = 0, phi_psi = 0, phi_yy = 0, phi_ypsi = 0, phi_psipsi = 0;
  WheelContact wheel[2];  ///< [0] left, [1] right
};

/// The constraint in the relative coordinates q = (u_L, u_R, psi), u_i = y - y_r,i the wheelset's lateral
/// displacement relative to rail i (rigid rails: u_L = u_R = y): z, phi with their gradients and Hessians in q.
struct RelativeConstraint {
  double z = 0, phi = 0;
  double z_q[3] = {0, 0, 0}, phi_q[3] = {0, 0, 0};
  double z_qq[3][3] = {}, phi_qq[3][3] = {};
  WheelContact wheel[2];
  double sample_y[2] = {0, 0};  ///< where on the rigid constraint each wheel's contact was taken [m] (rigid: y)
  bool converged = true;        ///< the solve for sample_y converged (at_relative)
};

/// The rigid constraint in relative coordinates at u_L = u_R = y: each y-derivative split equally between u_L and
/// u_R, so that the sums over u_L, u_R (the only combinations rigid rails see) are the y-derivatives.
RelativeConstraint split(const ConstraintGeometry& g);

/// z, phi as functions of v = (y_L, y_R, psi) from the rigid constraint sampled at y_L (`left`) and y_R (`right`).
/// Each wheel's contact height, to first order in roll, is taken from its own sample with that sample's axial
/// distance a_i of the wheel's contact: h_L = Z_L + a_L Phi_L, h_R = Z_R - a_R Phi_R; then
///     z = (a_R h_L + a_L h_R)/(a_L + a_R),   phi = (h_L - h_R)/(a_L + a_R).
/// With a_i the sample's own, h_i holds nothing of the other wheel to first order in roll (with a fixed a it held a
/// share (a_i - a)/(2a) of the other wheel's height, ruinous beyond the other wheel's flange jump). Exact at
/// y_L = y_R for any a_i. The derivatives, with respect to v, are exact for a_i(y_i) with a_i'' = 0 (the table's
/// curvature of a is left out; it enters only off the diagonal, times Phi_L - Phi_R); wheel i's contact is that
/// of its own sample.
RelativeConstraint combine_sides(const ConstraintGeometry& left, const ConstraintGeometry& right);

/// Limits of the geometry that end or change the motion (events of the time integration).
struct GeometryLimits {
  static constexpr double none = std::numeric_limits<double>::infinity();  ///< (with its sign) no such limit
  double flange_onset_left = none;    ///< y [m] (> 0) at which the left wheel's contact jumps from tread to flange
                                      ///< (two-point contact); +none when the flange is reached without a jump
  double flange_onset_right = -none;  ///< y [m] (< 0) the same for the right wheel; -none when there is no jump
  double climb_left = none;           ///< y [m] beyond which the left wheel is on its flange crown (climb)
  double climb_right = -none;         ///< y [m] below which the right wheel is on its flange crown
  /// y [m] beyond which the left wheel's contact has passed the point of maximum flange angle towards the flange
  /// tip (the climb begins: flange_climb); +none without a flange
  double flange_climb_left = none;
  double flange_climb_right = -none;  ///< the same for the right wheel (< 0)
  double max_flange_angle_left = 0;  ///< maximum contact angle of the left flange [rad] (for the Nadal limit)
  double max_flange_angle_right = 0; ///< same for the right flange [rad]
  /// The other contact jumps (within the tread, or flange to flange) of each wheel, y [m]: crossed with a plastic
  /// impact onto the new contact, one contact per wheel.
  std::vector<double> other_jumps[2];
};

/// The branch of the rigid constraint each wheel's contact is held on in single contact (docs/model.md §5.7): wheel
/// k's contact position p_k between two consecutive jumps of that wheel, lo[k] < p_k < hi[k] (infinite: no jump
/// that way). Beyond its ends the constraint continues its branch by the second-order Taylor expansion from the end
/// (as side_sample does beyond the other wheel's jumps), so that a step reaching a jump sees no jump of the
/// right-hand side: the jump is an event, located on the step, and its reset moves the contact across.
struct HeldBranches {
  double lo[2] = {-GeometryLimits::none, -GeometryLimits::none};
  double hi[2] = {GeometryLimits::none, GeometryLimits::none};
};

class GeometrySource {
 public:
  /// A contact held at a jump y_j is sampled at y_j -/+ kJumpSide, on the tread's and on the flange's branch.
  static constexpr double kJumpSide = 1e-9;  // [m]
  virtual ~GeometrySource() = default;
  /// The constraint at lateral displacement y [m] and yaw psi [rad]. Must be cheap and allocation-free.
  virtual void at(double y, double psi, ConstraintGeometry& out) const = 0;
  /// The part of at() the roll iteration of at_relative reads: z and phi with their partial derivatives, and each
  /// wheel's axial distance with its y-derivative; the rest of the wheels' data as at() or left as they were. The
  /// default is at().
  virtual void shape_at(double y, double psi, ConstraintGeometry& out) const { at(y, psi, out); }
  /// The roll of at(y, psi) with its first and second y-derivatives, alone. The default evaluates at().
  virtual core::Eval3 roll_at(double y, double psi) const;
  /// The constraint for rails displaced independently (flexible rails, docs/model.md §12.5 option (b)). The default
  /// builds it from the rigid constraint (docs/model.md §5.1): wheel i's contact and axle-point height are those of the
  /// rigid constraint at y_i, where y_i is u_i shifted by the difference between the actual roll and the rigid
  /// roll at y_i (rolling moves a contact laterally by r0 phi): y_i + r0 Phi(y_i) = u_i + r0 phi, and z, phi
  /// follow from combine_sides. Exact for u_L = u_R (then y_i = y), derivatives exact by implicit
  /// differentiation. A sample beyond a jump of the other wheel (out of the branch on which the other wheel's own
  /// sample lies) continues the rigid constraint by its second-order Taylor expansion from that jump (side_sample).
  /// `fixed_side` >= 0 holds that side's sample at `fixed_y` (two-point contact at a jump).
  /// `held`: each free sample kept on its held branch (and on the other wheel's), continued beyond it as above.
  virtual void at_relative(double u_left, double u_right, double psi, RelativeConstraint& out, int fixed_side = -1,
                           double fixed_y = 0, const HeldBranches* held = nullptr) const;
  /// The rigid constraint at y with the contacts held on `held`: at(y, psi) where y lies inside both wheels' held
  /// branches, else the Taylor expansion of at() from the nearer end of them (taken kJumpSide inside, on the held
  /// side), with both wheels' contact data continued linearly.
  void held_at(double y, double psi, const HeldBranches& held, ConstraintGeometry& out) const;
  /// The branch of wheel k's jumps (jumps(k)) that holds its contact position p_k: at a jump itself the outer one,
  /// as at() takes it.
  HeldBranches branches_at(const double p[2]) const;
  /// Every contact jump of wheel `side` (0 left, 1 right) on the rigid constraint, ascending [m]: its flange onset
  /// and its other jumps. None by default. at_relative keeps a wheel's sample on the other wheel's branch.
  virtual const std::vector<double>& jumps(int side) const;
  /// Half the lateral distance of the centred contacts [m] (the default evaluates at(0, 0)).
  virtual double centred_half_spacing() const;
  virtual GeometryLimits limits() const = 0;
  /// The rigid constraint as wheel i sees it at y while the other wheel's sample is at y_other: at(y, psi) where y
  /// and y_other lie between the same two jumps of the other wheel, else the Taylor expansion of at() from the
  /// jump between them (taken on y_other's side), with wheel i's contact data continued linearly. Near that jump
  /// the rigid constraint holds the other wheel on the wrong branch: its kinks (and, with yaw, steps of the yaw
  /// terms) are not wheel i's.
  /// `whole` false: from shape_at(), what at_relative's roll iteration reads.
  /// `held`: the branches held instead of the other wheel's branch at y_other, wheel i's own branch too.
  void side_sample(int i, double y, double y_other, double psi, ConstraintGeometry& out, bool whole = true,
                   const HeldBranches* held = nullptr) const;
  /// The roll phi and phi_y of side_sample() alone (from roll_at()).
  core::Eval3 side_roll(int i, double y, double y_other, double psi, const HeldBranches* held = nullptr) const;
  /// Nominal rolling radius r0 [m] (the centred rolling radius).
  virtual double nominal_radius() const = 0;
};

}  // namespace wheelset::dynamics
