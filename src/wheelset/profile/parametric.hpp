#pragma once
// Parametric wheel and rail profiles, written as functions of their defining dimensions, in the canonical local
// frame of profile.hpp (t outward/field side, z up, SI units).
//
// Sources of the dimensions (tags: [C2] two public sources, [C1] one, [U] uncertain or a
// placeholder chosen here; docs/geometry.md lists them all):
//  * S1002 (EN 13715 / UIC 510-2): the published piecewise definition (sections A..H) credited to H. Netter
//    (DLR), coefficients as printed in the header of data/profiles/wheel_S1002.txt. Exact.
//  * AAR 1:20 new wheel: taper 1:20 [C2], flange angle 70 deg [C1], throat radius 0.75 in [C1] (TTCI 2018, see
//    docs/geometry.md §2); flange height 1 in [U], flange thickness 1-5/16 in at 3/8 in from the tread [U value,
//    C2 gauge point], tip radius, back-corner radius, back-to-taping-line distance 2-3/4 in and rim width 5-3/4 in
//    [U]. NO public coordinate table exists: this contour is a reconstruction, not the AAR drawing.
//  * AREMA 136RE / 132RE rail heads: head width 2-15/16 in (136RE) [C2], 3 in (132RE) [C1]; crown 10 in,
//    intermediate 1-1/4 in and gauge-corner 7/16 in radii [U] (unconfirmed notes, used for both sections); the
//    width of the crown arc and the head side angle are not published [U]. A reconstruction, not the AREMA drawing.
//  * Analytic test shapes: exact by construction.
//
// All builders throw InputError for inconsistent dimensions, naming the dimension and its unit.

#include <string>

#include "wheelset/profile/profile.hpp"

namespace wheelset::profile {

/// Dimensions of a wheel made of a conical tread, a circular throat, a straight flank, a circular flange tip, a flat
/// crown, a circular back corner and a steep back face (all lengths in m, angles in rad).
struct FlangedWheelDims {
  double taper = 0.05;                ///< tread slope dz/dt = tan(cone half-angle) [-], >= 0 (1:20 = 0.05)
  double field_width = 0.065;         ///< tread extent on the field side of the taping line [m], > 0
  double flange_back = -0.070;        ///< t of the flange back face at the thickness level [m], < 0
  double flange_height = 0.028;       ///< crown below the taping-line level [m], > 0
  double flange_angle = 1.2217304763960306;  ///< flank slope angle [rad] (70 deg), in (taper angle, 89 deg)
  double throat_radius = 0.015;       ///< throat (fillet) radius [m], > 0
  double tip_radius = 0.012;          ///< flank-side flange-tip radius [m], > 0
  double back_radius = 0.006;         ///< back-corner radius between crown and back face [m], > 0
  double flange_thickness = 0.0325;   ///< flank-to-back-face distance at thickness_depth [m], > 0
  double thickness_depth = 0.010;     ///< level of the thickness measurement below the taping line [m], > 0
  double back_face_angle = 1.4835298641951802;  ///< slope angle of the back face [rad] (85 deg; a function z(t)
                                                ///< cannot hold a vertical face)
};

/// A flanged wheel from its dimensions (see FlangedWheelDims). The tread is the cone z = taper * t from the
/// throat to the field side. `name` and `source` are stored in the profile.
Profile flanged_wheel(const FlangedWheelDims& d, std::string name, std::string source);

/// A cone of any taper with a flange (FlangedWheelDims defaults otherwise): the reference shape for the
/// cone-on-knife-edge closed form.
Profile cone_wheel(double taper, double flange_back = -0.070, double flange_height = 0.028);

/// A cone without a flange over [t_min, t_max] (t_min < 0 < t_max): z = taper * t.
Profile plain_cone_wheel(double taper, double t_min = -0.060, double t_max = 0.060);

/// Knife-edge rail: the limit of a rail head of radius tip_radius -> 0, built as a half circle of radius
/// tip_radius [m] with its apex at (0, 0). The contact is always at the apex to O(tip_radius).
Profile knife_edge_rail(double tip_radius = 1e-5);

/// Circular rail head: arc of radius R [m] with its apex at (0, 0), over |t| <= half_width (< R).
Profile circular_rail(double R, double half_width);

/// Circular (laterally concave, "worn") wheel profile of radius R [m] through (0, 0) with slope tan(delta0) there,
/// over [t_min, t_max]: z = -R cos(delta0) + sqrt(R^2 - (t - R sin(delta0))^2). Reference shape for the
/// circular-wheel-on-circular-rail closed form (internal tangency: the centres stay R_wheel - R_rail apart).
Profile circular_wheel(double R, double delta0, double t_min = -0.030, double t_max = 0.030);

/// Dimensions of the AAR 1:20 wheel reconstruction (defaults as tagged in the header comment).
FlangedWheelDims aar_1in20_dims();
/// The AAR 1:20 new wheel (reconstruction; notes name the approximate dimensions).
Profile aar_1in20_wheel(const FlangedWheelDims& d = aar_1in20_dims());

/// Dimensions of a three-radius rail head with steep sides (symmetric about t = 0, apex at (0, 0)).
struct RailHeadDims {
  double head_width = 0.074613;        ///< width over the head sides [m]
  double crown_radius = 0.254;         ///< [m]
  double intermediate_radius = 0.03175;///< [m]
  double corner_radius = 0.0111125;    ///< gauge-corner radius [m]
  double crown_half_width = 0.0127;    ///< lateral extent of the crown arc on each side of the centre [m]
  double side_angle = 1.5358897417550099;  ///< slope angle of the head sides [rad] (88 deg, "vertical")
  double depth = 0.030;                ///< how far the sides are drawn below the apex [m]
};

/// A three-radius rail head (crown, intermediate, gauge corner, steep side) from its dimensions.
Profile rail_head(const RailHeadDims& d, std::string name, std::string source);

/// AREMA 136RE and 132RE heads (reconstructions; see the header comment for which values are uncertain).
RailHeadDims arema_136re_dims();
RailHeadDims arema_132re_dims();
Profile arema_136re_rail();
Profile arema_132re_rail();

/// S1002 wheel from its published piecewise definition (EN 13715 / UIC 510-2, sections A..H), t = S / 1000,
/// z = -F(S) / 1000 (S, F in mm), t in [-0.070, 0.060], flange back at t = -0.070. The polynomial section C is
/// corrected by a linear term of at most 1.2e-4 mm so that the curve is continuous at S = -26 and S = -35 (the
/// printed coefficients leave steps of 3.6e-5 mm and 1.2e-4 mm there).
Profile s1002_wheel();

/// The S1002 function F(S) [mm] of the printed definition, without the continuity correction (for tests).
double s1002_formula_mm(double S);

}  // namespace wheelset::profile
