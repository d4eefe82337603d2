#include "wheelset/contact/hertz.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"

namespace wheelset::contact {
namespace {

constexpr double pi = std::numbers::pi;

// The complete elliptic integrals of modulus e for the ellipse of axis ratio k' = minor/major = exp(s) (s <= 0,
// e^2 = 1 - k'^2), from one arithmetic-geometric mean (Abramowitz & Stegun 17.6.1-4): a_0 = 1, b_0 = k', c_0 = e,
// a_n, b_n the arithmetic and geometric means of a_(n-1), b_(n-1), K = pi / (2 a_N) and E = K (1 - S) with
// S = sum_n 2^(n-1) c_n^2 = e^2/2 + T. As a_n^2 - b_n^2 = c_n^2, c_n = c_(n-1)^2 / (4 a_n): with e^2 from expm1,
// no term cancels as e -> 0 (nor K - E = K S). Quadratic convergence: at most 7 means for k' >= 1e-12.
struct Ellipse {
  double kprime = 1, e2 = 0;  // k', e^2
  double T = 0;               // sum over n >= 1 of 2^(n-1) c_n^2
  double agm = 1;             // a_N: K = pi / (2 a_N)
  double S() const { return 0.5 * e2 + T; }  // 1 - E/K
};

Ellipse ellipse_of(double s) {
  Ellipse el;
  el.kprime = std::exp(s);
  el.e2 = -std::expm1(2 * s);
  double a = 1, b = el.kprime, c2 = el.e2;  // a_0, b_0, c_0^2
  double weight = 0.5;                      // 2^(n-1)
  for (int n = 1; n < 40; ++n) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
    c2 = c2 * c2 / (16 * a * a);
    weight *= 2;
    el.T += weight * c2;
    if (c2 < 1e-18 * a * a) break;  // c_n < 1e-9 a_n: the next term (~c_n^4) and a_n's next change are round-off
  }
  el.agm = a;
  return el;
}

// B/A of the ellipse (Johnson eq. 4.39): (E/k'^2 - K) / (K - E) = (e^2 - S) / (k'^2 S).
double curvature_ratio(const Ellipse& el) { return (0.5 * el.e2 - el.T) / (el.kprime * el.kprime * el.S()); }

// d ln(B/A) / d ln k' = (K - 2E/k'^2) / (E/k'^2 - K) + E / (K - E) (from dK/de = E/(e k'^2) - K/e and
// dE/de = (E - K)/e) = (3 S^2 - 2 T - 2 e^2 S) / (S (e^2 - S)), terms of one size as e -> 0 (the limit is -3/2).
double curvature_ratio_slope(const Ellipse& el) {
  const double S = el.S();
  return (3 * S * S - 2 * el.T - 2 * el.e2 * S) / (S * (0.5 * el.e2 - el.T));
}

}  // namespace

HertzCoefficients hertz_coefficients(double ratio) {
  WHEELSET_ASSERT(ratio >= 1.0 && std::isfinite(ratio));
  HertzCoefficients c;
  if (ratio == 1.0) return c;
  // B/A is monotone decreasing in k': solve ln(B/A)(s) = ln(ratio) for s = ln k' in [ln 1e-12, 0) by Newton's
  // method (safeguarded by bisection), from k' = ratio^(-2/3) (the near-circular limit of Hertz's solution).
  const double s_min = std::log(1e-12), target = std::log(ratio);
  if (curvature_ratio(ellipse_of(s_min)) < ratio)
    throw DomainError(fmt::format("Hertz: curvature ratio {} is too large (contact ellipse thinner than 1e-12)", ratio));
  auto f = [&](double s, double& df) {
    s = std::clamp(s, s_min, -1e-300);
    const Ellipse el = ellipse_of(s);
    df = curvature_ratio_slope(el);
    return std::log(curvature_ratio(el)) - target;
  };
  const core::RootResult root = core::safeguarded_newton(f, std::max(s_min, -2.0 / 3.0 * target), 1.0, 1e-14);
  WHEELSET_ASSERT(root.converged);
  const Ellipse el = ellipse_of(std::clamp(root.x, s_min, -1e-300));
  c.e = std::sqrt(el.e2);
  c.m = std::cbrt((1 - el.S()) / (el.agm * el.kprime * el.kprime));  // m^3 = 2 E / (pi k'^2), 2 K / pi = 1 / a_N
  c.n = c.m * el.kprime;
  c.K = 0.5 * pi / el.agm;
  return c;
}

HertzCoefficientTable::HertzCoefficientTable(double max_ratio, int points) {
  WHEELSET_ASSERT(max_ratio > 1 && points >= 2);
  max_ln_ = std::log(max_ratio);
  step_ = max_ln_ / (points - 1);
  m_.resize(static_cast<std::size_t>(points));
  n_.resize(static_cast<std::size_t>(points));
  K_.resize(static_cast<std::size_t>(points));
  const std::size_t chunks = (m_.size() + kChunk - 1) / kChunk;
  ready_ = std::make_unique<std::atomic<bool>[]>(chunks);
  for (std::size_t c = 0; c < chunks; ++c) ready_[c].store(false, std::memory_order_relaxed);
}

void HertzCoefficientTable::build(std::size_t chunk) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (ready_[chunk].load(std::memory_order_relaxed)) return;  // filled by another thread meanwhile
  for (std::size_t i = chunk * kChunk; i < std::min(m_.size(), (chunk + 1) * kChunk); ++i) {
    const HertzCoefficients c = hertz_coefficients(std::exp(static_cast<double>(i) * step_));
    m_[i] = c.m;
    n_[i] = c.n;
    K_[i] = c.K;
  }
  ready_[chunk].store(true, std::memory_order_release);
}

const HertzCoefficientTable& HertzCoefficientTable::shared() {
  static const HertzCoefficientTable table;
  return table;
}

double hertz_theta(double A, double B) { return std::acos(std::abs(B - A) / (A + B)); }

Curvatures curvatures_from_radii(double wheel_rolling_radius, double wheel_transverse_radius,
                                 double rail_transverse_radius) {
  require_positive(wheel_rolling_radius, "wheel rolling radius", "m");
  if (std::isnan(wheel_transverse_radius) || wheel_transverse_radius == 0.0)
    throw InputError(fmt::format("wheel transverse radius must be non-zero (inf for flat), got {} m",
                                 wheel_transverse_radius));
  if (std::isnan(rail_transverse_radius) || rail_transverse_radius == 0.0)
    throw InputError(fmt::format("rail transverse radius must be non-zero (inf for flat), got {} m",
                                 rail_transverse_radius));
  // 1/inf = 0: a flat direction has no curvature.
  return {0.5 / wheel_rolling_radius, 0.5 * (1.0 / wheel_transverse_radius + 1.0 / rail_transverse_radius)};
}

double require_normal_load(double N) {
  require_non_negative(N, "normal load", "N");
  if (N > 1e7) throw InputError(fmt::format("normal load must be at most 1e7 N (10 MN), got {} N", N));
  return N;
}

HertzPatch hertz(double N, double A, double B, const Elastic& elastic) {
  require_normal_load(N);
  require_finite(A, "gap coefficient A", "1/m");
  require_finite(B, "gap coefficient B", "1/m");
  if (!(A + B > 0.0) || A <= 0.0 || B <= 0.0)
    throw DomainError(fmt::format(
        "contact is not Hertzian: gap coefficients A = {} 1/m, B = {} 1/m must both be > 0 "
        "(A + B <= 0 is conformal contact; a zero coefficient is a line contact)", A, B));
  const double Es = elastic.contact_modulus();
  require_positive(Es, "contact modulus E*", "Pa");

  const HertzCoefficients k = hertz_coefficients(std::max(A, B) / std::min(A, B));
  HertzPatch p;
  p.m = k.m;
  p.n = k.n;
  if (N == 0.0) return p;
  const double c = std::cbrt(3.0 * N / (4.0 * Es * (A + B)));
  const double major = k.m * c, minor = k.n * c;
  // The major axis lies along the smaller curvature.
  if (A <= B) { p.a = major; p.b = minor; } else { p.a = minor; p.b = major; }
  p.p0 = 3.0 * N / (2.0 * pi * p.a * p.b);
  const double K = k.e < 1e-3 ? 0.5 * pi * (1.0 + 0.25 * k.e * k.e) : std::comp_ellint_1(k.e);
  p.approach = 3.0 * N * K / (2.0 * pi * major * Es);
  return p;
}

}  // namespace wheelset::contact
