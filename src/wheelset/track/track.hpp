#pragma once
// Track alignment along the distance travelled s: tangent, transitions (linear ramps of curvature and cant) and
// constant curves, all RIGHT-HAND curves (centre of curvature on the right, -y side; docs/conventions.md).
// Curvature kappa = 1/R >= 0; superelevation angle phi_se >= 0 raises the left (outer) rail.
// docs/model.md §12.1: the track frame's angular velocity, origin acceleration and gravity follow from kappa(s),
// phi_se(s) and their s-derivatives, which this class supplies.

#include <string>
#include <vector>

#include "wheelset/track/irregularity.hpp"

namespace wheelset::track {

/// One piece of alignment. A transition ramps curvature and cant linearly from the values at the end of the
/// previous segment to its own end values; a curve or tangent holds them constant.
struct Segment {
  enum class Kind { tangent, transition, curve };
  Kind kind = Kind::tangent;
  double length = 0;       ///< [m], > 0
  double radius = 0;       ///< radius at the END of the segment [m], > 0, or 0 = straight (infinite radius)
  double cant = 0;         ///< superelevation angle at the END of the segment [rad], >= 0 (0 on a tangent)
};

/// Local track geometry at a station s.
struct TrackPoint {
  double curvature = 0;       ///< kappa [1/m], >= 0 (right-hand curve)
  double dcurvature_ds = 0;   ///< dkappa/ds [1/m^2]
  double cant = 0;            ///< phi_se [rad]
  double dcant_ds = 0;        ///< dphi_se/ds [rad/m]
};

class Track {
 public:
  /// Tangent track (no segments).
  Track() = default;
  /// Throws InputError for a non-positive length, negative radius or cant, or a tangent with a radius, or a
  /// non-positive rail-centre spacing (the lever of the cross level, [m]).
  explicit Track(std::vector<Segment> segments, double rail_centre_spacing = 1.5);

  /// Geometry at station s [m]; before the first segment and after the last, the end values hold.
  TrackPoint at(double s) const;
  /// Total length of the defined segments [m].
  double length() const { return length_; }
  bool is_tangent() const { return segments_.empty(); }
  /// Stations where the curvature or cant ramp starts or stops (corners of kappa(s), phi_se(s)).
  std::vector<double> breakpoints() const;

  /// The rails' irregularities (empty: smooth rails).
  const Irregularity& irregularity() const { return irregularity_; }
  void set_irregularity(Irregularity i) { irregularity_ = std::move(i); }
  double rail_centre_spacing() const { return rail_centre_spacing_; }

  /// The roll of the rail pair by the cross level c at station s (docs/model.md §5.10): angle c / b_c [rad] with
  /// b_c the rail-centre spacing, and its s-derivatives [rad/m], [rad/m^2]. Zero on smooth rails.
  struct Roll {
    double angle = 0, d = 0, dd = 0;
  };
  Roll cross_level_roll(double s) const;
  /// Rail i's (0 left, 1 right) irregular displacement in the track frame rolled by the cross level: lateral
  /// y_i = a +- g/2, vertical the profile v (the same for both rails; the cross level is the frame's roll).
  RailOffset rail(int i, double s) const;

 private:
  struct Piece {
    double s0, s1;
    double k0, k1, c0, c1;  // curvature and cant at both ends
  };
  std::vector<Segment> segments_;
  std::vector<Piece> pieces_;
  double length_ = 0;
  double rail_centre_spacing_ = 1.5;
  Irregularity irregularity_;
};

/// Superelevation angle from the cant height h [m] and the rail-centre spacing [m]: phi_se = asin(h / spacing).
double cant_angle(double cant_height, double rail_centre_spacing);

/// Parses "tangent" | "transition" | "curve" (throws InputError listing the known kinds).
Segment::Kind segment_kind(const std::string& name);

}  // namespace wheelset::track
