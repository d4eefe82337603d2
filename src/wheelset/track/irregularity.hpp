#pragma once
// Track irregularities: prescribed displacements of each rail along the track (docs/model.md §5.10), from a measured
// file or synthesised from the FRA track-class spectra. Lateral displacement along +y (towards the left), vertical
// upwards, each a function of the distance s with its first and second s-derivatives.
//
// Left and right rails from the four classical components: alignment a (the mean lateral), gauge g (the lateral
// difference, left minus right: wider gauge moves the left rail left), profile v (the mean vertical) and cross level
// c (the vertical difference, left minus right):
//   y_left = a + g/2,  y_right = a - g/2,  z_left = v + c/2,  z_right = v - c/2.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wheelset/core/spline.hpp"

namespace wheelset::track {

/// One rail's displacement at a station: lateral y and vertical z [m] and their s-derivatives.
struct RailOffset {
  double y = 0, dy = 0, ddy = 0;  ///< [m], [-], [1/m]
  double z = 0, dz = 0, ddz = 0;
};

/// The FRA track-class spectra (Hamid et al. 1981, as reproduced by Garg & Dukkipati 1984): one-sided PSD
/// [m^2/(rad/m)] at spatial frequency Omega [rad/m] of profile and alignment,
///   S(Omega) = k A Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),
/// and of cross level and gauge, S(Omega) = 4 k A_v Omega_c^2 / ((Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2)),
/// k = 0.25 (docs/model.md §5.10 gives the table and what is unconfirmed).
struct FraSpectrum {
  double A_v = 0, A_a = 0;          ///< [m^2 rad/m]
  double Omega_s = 0, Omega_c = 0;  ///< [rad/m]
  static FraSpectrum of_class(int fra_class);  ///< classes 1..6; InputError otherwise
  double profile(double Omega) const;
  double alignment(double Omega) const;
  double cross_level(double Omega) const;
  double gauge(double Omega) const;
};

/// What to synthesise: the class, the seed of the random phases, a scale on every amplitude, the band of
/// wavelengths and the track length covered.
struct SynthesisOptions {
  int fra_class = 4;
  std::uint64_t seed = 1;
  double scale = 1;               ///< [-], >= 0 (0: smooth track)
  double wavelength_min = 2;      ///< [m], > 0
  double wavelength_max = 100;    ///< [m], > wavelength_min
  double length = 1000;           ///< [m], > 0: the irregularity repeats beyond it
  std::array<bool, 4> use{true, true, true, true};  ///< alignment, gauge, profile, cross level
};

class Irregularity {
 public:
  /// Smooth track.
  Irregularity() = default;
  /// Rails from samples at increasing stations s [m]: lateral and vertical displacements of the left and right rail
  /// [m] (interpolated by cubic splines; outside the samples' range the end values hold). InputError naming `where`
  /// (and the sample) on bad data: fewer than 4 samples, stations not increasing, a value not finite.
  static Irregularity from_samples(std::vector<double> s, std::array<std::vector<double>, 2> lateral,
                                   std::array<std::vector<double>, 2> vertical, const std::string& where);
  /// Sums of cosines at the harmonics Omega_n = 2 pi n / length inside the band, with seeded random phases and
  /// amplitudes sqrt(2 S(Omega_n) 2 pi / length) x scale, sampled every wavelength_min / 16 and splined; periodic
  /// with the length.
  static Irregularity synthesise(const SynthesisOptions& o);

  bool empty() const { return s_.empty(); }
  /// Rail i (0 left, 1 right) at station s.
  RailOffset at(int rail, double s) const;
  /// The longest distance from station s, at most ds_max [m], over which each rail's vertical curvature z''
  /// (piecewise linear in s: the splines are cubic) stays within tol [1/m] of its chord between the two ends, by the
  /// bound L (max z''' - min z''') / 4 over the spline intervals the distance covers: the longest step of the rigid
  /// constraint model, whose normal forces follow z'' at once (docs/model.md §5.10). It walks at most 256
  /// intervals a rail (the distance they cover is then the answer).
  double vertical_resolution_length(double s, double ds_max, double tol) const;
  /// The samples (for tests and the PSD check): stations and the four displacements [left y, right y, left z, right z].
  const std::vector<double>& stations() const { return s_; }
  const std::vector<double>& samples(int k) const { return v_[static_cast<std::size_t>(k)]; }
  std::string describe() const { return description_; }

 private:
  std::vector<double> s_;
  std::array<std::vector<double>, 4> v_;
  std::array<core::CubicSpline, 4> spline_;
  std::array<bool, 2> vertical_level_{true, true};  ///< rail k's vertical displacement is one value throughout
  static constexpr int kMaxIntervals = 256;         ///< vertical_resolution_length walks at most these a rail
  double period_ = 0;  ///< > 0: synthesised, periodic with this length [m]
  std::string description_;
};

}  // namespace wheelset::track
