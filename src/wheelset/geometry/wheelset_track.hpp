#pragma once
// A wheelset on a track, as rigid profiles placed in the frames of docs/conventions.md (docs/model.md §12.1-§12.3):
//   track frame:    y lateral positive to the LEFT, z up, origin on the centreline in the plane of the rail tops;
//   wheelset frame: axial coordinate Y along the axle (positive to the left), radius rho measured from the axle.
// Side sign s = +1 left, -1 right. A profile's local coordinate t points to the field side on both sides
// (profile.hpp), so the right side is the mirror image: Y = s (B/2 + t - t_back) for a wheel with flange back at
// t_back and flange-back spacing B; u = s (G/2 + t') for a rail whose gauge point is at t' = 0 after inclination
// (G the gauge), and the rail top (highest point after inclination) is at z = 0.
//
// Gauge: measured between the gauge points, the points of the gauge faces at `gauge_depth` below the rail top
// (EN 15302 / UIC: 14 mm; North America: 5/8 in = 15.875 mm below the top of rail, 49 CFR 213.53).
// Inclination: rails tilted towards the track centre by `inclination` [rad] (1:40 -> atan(1/40)); 0 for none, or
// for a profile whose file is already inclined.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/core/side.hpp"
#include "wheelset/profile/profile.hpp"

namespace wheelset::geometry {

using core::index;
using core::Side;
using core::side_sign;
using core::to_string;

/// The placement defaults of the two families of profiles the tool ships: the only place these numbers live (the
/// structs below take the European ones, a case file the North American ones of the paper, docs/cases.md).
struct SetupDefaults {
  double r0;                   ///< rolling radius at the taping line [m]
  double flange_back_spacing;  ///< distance between the flange backs [m]
  double gauge;                ///< track gauge [m]
  double gauge_depth;          ///< depth of the gauge points below the rail top [m]
};
/// S1002 wheels on UIC60 rails: 920 mm wheels, 1360 mm between the flange backs, gauge 1435 mm measured 14 mm
/// below the rail top (EN 13848-1).
inline constexpr SetupDefaults european{0.46, 1.360, 1.435, 0.014};
/// AAR wheels on AREMA rails, as in Haque et al. (1996): r0 0.42 m (their Table 1), 53 in between the flange backs
/// (AAR wheel mounting), gauge 56.5 in measured 5/8 in below the top of rail (49 CFR 213.53); data/facts/.
inline constexpr SetupDefaults north_american{0.42, 1.3462, 1.4351, 0.015875};

/// How the rails are placed laterally.
struct RailPlacement {
  enum class Mode {
    gauge,   ///< by the gauge measured `gauge_depth` below the rail top (the usual case)
    origin,  ///< the rail profile's origin (t = 0, after inclination) at +-origin_y (knife edges, pre-placed files)
  };
  Mode mode = Mode::gauge;
  double gauge = european.gauge;              ///< track gauge [m], > 0
  double gauge_depth = european.gauge_depth;  ///< depth of the gauge points below the rail top [m], > 0
  double origin_y = 0.75;      ///< origin mode: lateral distance of each rail origin from the centreline [m]
};

/// Everything that defines the geometry of a wheelset on a track.
struct SetupInput {
  std::array<profile::Profile, 2> wheel;  ///< [left, right] wheel profiles (canonical frames; may differ)
  std::array<profile::Profile, 2> rail;   ///< [left, right] rail profiles (upright or pre-inclined)
  std::array<double, 2> r0{european.r0, european.r0};     ///< rolling radius at each wheel's taping line [m], > 0
  double flange_back_spacing = european.flange_back_spacing;  ///< distance between the flange back faces [m], > 0
  double inclination = 0.024994793618920; ///< rail inclination towards the centre [rad] (atan(1/40)), |.| < 0.2
  RailPlacement placement;
};

/// Wheel profile in the wheelset frame at axial coordinate Y: rho(Y) and its Y-derivatives.
struct WheelEval {
  double rho = 0, d1 = 0, d2 = 0;
};
/// Rail profile in the track frame at lateral position u: height eta(u) and its u-derivatives.
struct RailEval {
  double eta = 0, d1 = 0, d2 = 0;
};

/// The assembled geometry (constant once built). Evaluation does not allocate.
class WheelsetTrack {
 public:
  WheelsetTrack() = default;
  /// Places the profiles; throws InputError for impossible set-ups (a rail without a gauge face at the gauge depth,
  /// a wheel without a flange back, non-positive dimensions).
  explicit WheelsetTrack(SetupInput input);

  const SetupInput& input() const { return in_; }
  double flange_back_spacing() const { return in_.flange_back_spacing; }
  double r0(Side s) const { return in_.r0[index(s)]; }
  /// Mean of the two nominal radii [m].
  double r0_mean() const { return 0.5 * (in_.r0[0] + in_.r0[1]); }

  WheelEval wheel(Side s, double Y, profile::CurveHint& hint) const;
  RailEval rail(Side s, double u, profile::CurveHint& hint) const;
  double wheel_Y_min(Side s) const { return wheel_Y_[index(s)][0]; }
  double wheel_Y_max(Side s) const { return wheel_Y_[index(s)][1]; }
  double rail_u_min(Side s) const { return rail_u_[index(s)][0]; }
  double rail_u_max(Side s) const { return rail_u_[index(s)][1]; }
  bool rail_contains(Side s, double u) const { return u >= rail_u_min(s) && u <= rail_u_max(s); }

  /// Wheel profile coordinate t (profile.hpp) of axial coordinate Y, and back.
  double wheel_t(Side s, double Y) const;
  double wheel_Y(Side s, double t) const;
  /// Rail coordinate of a track lateral position: distance from the rail's gauge point (or origin), positive
  /// towards the field side, along the inclined rail frame [m].
  double rail_local(Side s, double u) const;
  /// Track position of the gauge point (or rail origin) of side s [m].
  double rail_reference_y(Side s) const;
  /// The wheel's flange crown (largest radius), as an axial coordinate Y.
  double flange_crown_Y(Side s) const { return crown_Y_[index(s)]; }

  /// Scan positions for the global contact search: wheel Y samples (ascending) and rail u samples (ascending).
  const std::vector<double>& wheel_samples(Side s) const { return wheel_samples_[index(s)]; }
  /// rho at the wheel samples (same order).
  const std::vector<double>& wheel_sample_rho(Side s) const { return wheel_rho_[index(s)]; }
  const std::vector<double>& rail_samples(Side s) const { return rail_samples_[index(s)]; }
  /// The rail's height eta at the rail samples (same order).
  const std::vector<double>& rail_sample_eta(Side s) const { return rail_eta_[index(s)]; }

  /// Gauge measured on the placed rails at depth `depth` below the rail tops [m] (for reports and checks).
  double measured_gauge(double depth) const;
  /// One-line description of the set-up for file headers.
  std::string describe() const;

 private:
  SetupInput in_;
  std::array<profile::Curve, 2> rail_curve_;  // inclined, gauge point (or origin) at t' = 0, top at z = 0
  std::array<std::array<double, 2>, 2> wheel_Y_{}, rail_u_{};
  std::array<double, 2> crown_Y_{};
  std::array<double, 2> rail_ref_{};  // lateral distance of the rail reference from the centreline (> 0)
  std::array<std::vector<double>, 2> wheel_samples_, wheel_rho_, rail_samples_, rail_eta_;
};

/// Finds the gauge point of an inclined rail curve: the point on the gauge side (t < t_top) at depth below the top.
/// Returns t. Throws InputError naming the rail when the gauge face does not reach that depth.
double gauge_point_t(const profile::Curve& inclined, double depth, const std::string& rail_name);

}  // namespace wheelset::geometry
