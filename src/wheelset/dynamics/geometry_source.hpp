#pragma once
// What the wheelset model needs to know of the wheel-rail contact geometry at a wheelset position, and nothing
// more: the kinematic constraint z(y, psi), phi(y, psi) with its derivatives, and each wheel's contact point.
// Implemented by the geometry layer's contact tables (geometry_adapter.hpp) and, in the tests, by exact
// reference problems. Frames and signs: docs/conventions.md.

namespace wheelset::dynamics {

/// The contact of one wheel with its rail.
struct WheelContact {
  double r = 0;       ///< rolling radius [m]
  double delta = 0;   ///< contact angle relative to the axle [rad]; > 0: normal force on the wheel points to the track centre
  double axial = 0;   ///< axial distance of the contact circle from the wheelset centre [m], > 0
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
};

/// The rigid constraint in relative coordinates at u_L = u_R = y: each y-derivative split equally between u_L and
/// u_R, so that the sums over u_L, u_R (the only combinations rigid rails see) are the y-derivatives.
RelativeConstraint split(const ConstraintGeometry& g);

/// Limits of the geometry that end or change the motion (events of the time integration).
struct GeometryLimits {
  double flange_onset_left = 1e9;    ///< y [m] (> 0) at which the left wheel's contact jumps from tread to flange
                                     ///< (two-point contact); 1e9 when the flange is reached without a jump
  double flange_onset_right = -1e9;  ///< y [m] (< 0) the same for the right wheel; -1e9 when there is no jump
  double climb_left = 1e9;           ///< y [m] beyond which the left wheel is on its flange crown (climb)
  double climb_right = -1e9;         ///< y [m] below which the right wheel is on its flange crown
  double max_flange_angle_left = 0;  ///< maximum contact angle of the left flange [rad] (for the Nadal limit)
  double max_flange_angle_right = 0; ///< same for the right flange [rad]
};

class GeometrySource {
 public:
  virtual ~GeometrySource() = default;
  /// The constraint at lateral displacement y [m] and yaw psi [rad]. Must be cheap and allocation-free.
  virtual void at(double y, double psi, ConstraintGeometry& out) const = 0;
  /// The constraint for rails displaced independently (flexible rails). The default is option (a) of spec §2.3:
  /// the rigid constraint at the mean displacement (u_L + u_R)/2, exact only for u_L = u_R (with unequal rail
  /// deflections the normal forces then do work); sources that know each wheel-rail pair override it.
  virtual void at_relative(double u_left, double u_right, double psi, RelativeConstraint& out) const {
    ConstraintGeometry g;
    at(0.5 * (u_left + u_right), psi, g);
    out = split(g);
  }
  /// True when at_relative treats the two rails independently (spec §2.3 option (b)).
  virtual bool independent_rails() const { return false; }
  virtual GeometryLimits limits() const = 0;
  /// Nominal rolling radius r0 [m] (the centred rolling radius).
  virtual double nominal_radius() const = 0;
};

inline RelativeConstraint split(const ConstraintGeometry& g) {
  RelativeConstraint r;
  r.z = g.z;
  r.phi = g.phi;
  r.z_q[0] = r.z_q[1] = 0.5 * g.z_y;
  r.phi_q[0] = r.phi_q[1] = 0.5 * g.phi_y;
  r.z_q[2] = g.z_psi;
  r.phi_q[2] = g.phi_psi;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      r.z_qq[i][j] = 0.25 * g.z_yy;
      r.phi_qq[i][j] = 0.25 * g.phi_yy;
    }
    r.z_qq[i][2] = r.z_qq[2][i] = 0.5 * g.z_ypsi;
    r.phi_qq[i][2] = r.phi_qq[2][i] = 0.5 * g.phi_ypsi;
  }
  r.z_qq[2][2] = g.z_psipsi;
  r.phi_qq[2][2] = g.phi_psipsi;
  r.wheel[0] = g.wheel[0];
  r.wheel[1] = g.wheel[1];
  return r;
}

}  // namespace wheelset::dynamics
