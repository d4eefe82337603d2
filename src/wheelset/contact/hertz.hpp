#pragma once
// Hertz's solution of the normal contact of two elastic bodies with an elliptic contact patch.
//
// Gap between the undeformed surfaces near the first point of contact: h = A x^2 + B y^2, x the rolling
// direction, y lateral (in the tangent plane), A, B > 0 for a Hertzian (non-conformal) contact.
// Exact relations, Johnson, "Contact Mechanics" (1985), eqs. 4.36-4.43, with e^2 = 1 - (minor/major)^2:
//   ratio of curvatures  B/A (>= 1) = [E(e)/(1-e^2) - K(e)] / [K(e) - E(e)]
//   c^3 = 3 N / (4 E* (A+B)),  major = m c, minor = n c,  m^3 = 2 E(e) / (pi (1 - e^2)),  n = m sqrt(1-e^2)
//   approach  delta = 3 N K(e) / (2 pi major E*),   maximum pressure  p0 = 3 N / (2 pi a b)
// K, E complete elliptic integrals of the first and second kind with modulus e (std::comp_ellint_1/2).
// The major semi-axis lies along the direction of the smaller relative curvature.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "wheelset/contact/elastic.hpp"

namespace wheelset::contact {

/// Result of the Hertz normal problem.
struct HertzPatch {
  double a = 0;         ///< semi-axis in the rolling direction x [m]
  double b = 0;         ///< semi-axis in the lateral direction y [m]
  double p0 = 0;        ///< maximum contact pressure [Pa]
  double approach = 0;  ///< mutual approach of distant points of the two bodies [m], > 0 when pressed
  double m = 1, n = 1;  ///< Hertz coefficients of the major, minor semi-axis [-] (Timoshenko's m, n)
};

/// Relative curvatures of h = A x^2 + B y^2 [1/m] from the radii of the two bodies.
/// Radii are signed: convex positive, concave negative (a wheel throat is concave laterally);
/// an infinite radius (flat direction) is allowed and gives zero curvature.
///   A = (1/R_wheel_rolling + 1/R_rail_rolling) / 2,  B = (1/R_wheel_lateral + 1/R_rail_lateral) / 2
/// The rail's rolling-direction radius is infinite for straight track.
struct Curvatures {
  double A = 0;  ///< [1/m]
  double B = 0;  ///< [1/m]
};
Curvatures curvatures_from_radii(double wheel_rolling_radius, double wheel_transverse_radius,
                                 double rail_transverse_radius);

/// Solves the Hertz problem for normal load N [N] >= 0 and gap coefficients A, B [1/m] (A + B > 0, both >= 0).
/// N = 0 gives a zero patch (a = b = p0 = approach = 0, m, n still set). Throws DomainError when A + B <= 0
/// or A or B < 0 (conformal contact, outside Hertz's theory) and InputError for N < 0 or non-finite inputs.
HertzPatch hertz(double N, double A, double B, const Elastic& elastic);

/// Throws InputError unless 0 <= N <= 1e7 N (10 MN; a wheel carries 0.05-0.2 MN): the domain of a contact's load.
double require_normal_load(double N);

/// Hertz coefficients for a given curvature ratio: ratio = max(A,B)/min(A,B) >= 1.
/// Returns m (major), n (minor) and the modulus e of the ellipse, to round-off (K and E from the arithmetic-geometric
/// mean; tests/contact/fast_coefficients_test.cpp checks Johnson's relations with std::comp_ellint_1/2).
struct HertzCoefficients {
  double m = 1, n = 1, e = 0;
  double K = 1.5707963267948966;  ///< K(e), the complete elliptic integral of the first kind (the approach)
};
HertzCoefficients hertz_coefficients(double curvature_ratio);

/// hertz_coefficients() tabulated in ln(ratio) for use inside right-hand sides (the exact inversion iterates).
/// Linear interpolation on 4096 points up to max_ratio: relative error below 1e-6 (tests/contact/hertz_test.cpp).
/// Filled on demand in chunks of 64 points (thread-safe): a run reads a few of them (wheel-rail contacts have
/// ratios of about 1 to 50), and the whole table took 2 ms, 40 % of a warm start's instructions (Newton's method on
/// the arithmetic-geometric mean, see hertz.cpp). Each point is the same number whenever its chunk is filled.
class HertzCoefficientTable {
 public:
  explicit HertzCoefficientTable(double max_ratio = 1e4, int points = 4096);
  HertzCoefficientTable(const HertzCoefficientTable&) = delete;
  HertzCoefficientTable& operator=(const HertzCoefficientTable&) = delete;
  /// The default table, shared by every model in the process (it depends on nothing else).
  static const HertzCoefficientTable& shared();
  /// Coefficients for curvature ratio >= 1 (clamped to max_ratio). Inline: called in every model evaluation,
  /// where e is often not needed.
  HertzCoefficients at(double ratio) const {
    const double t = std::clamp(std::log(std::max(ratio, 1.0)), 0.0, max_ln_) / step_;
    const auto i = std::min(static_cast<std::size_t>(t), m_.size() - 2);
    fill(i / kChunk);
    fill((i + 1) / kChunk);
    const double w = t - static_cast<double>(i);
    HertzCoefficients c;
    c.m = (1 - w) * m_[i] + w * m_[i + 1];
    c.n = (1 - w) * n_[i] + w * n_[i + 1];
    c.K = (1 - w) * K_[i] + w * K_[i + 1];
    c.e = std::sqrt(std::max(0.0, 1 - (c.n / c.m) * (c.n / c.m)));
    return c;
  }

 private:
  static constexpr std::size_t kChunk = 64;
  void fill(std::size_t chunk) const {
    if (!ready_[chunk].load(std::memory_order_acquire)) build(chunk);
  }
  void build(std::size_t chunk) const;  // computes the chunk's points under the mutex, then sets its flag
  double step_ = 0, max_ln_ = 0;
  // Written once per chunk (under mutex_, before the chunk's flag is set), read after the flag.
  mutable std::vector<double> m_, n_, K_;
  std::unique_ptr<std::atomic<bool>[]> ready_;
  mutable std::mutex mutex_;
};

/// The classical auxiliary angle theta [rad], cos(theta) = |B - A| / (A + B), as used by printed m, n tables.
double hertz_theta(double A, double B);

}  // namespace wheelset::contact
