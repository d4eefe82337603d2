#pragma once
// Small interpolation tools used by the profile and geometry layers.
//
//  * CubicSpline: the C2 piecewise cubic through (x_i, y_i), with natural, clamped or not-a-knot end conditions
//    (de Boor, "A Practical Guide to Splines", 1978/2001, ch. IV), or the smoothing spline of Reinsch (Numer. Math.
//    10 (1967) 177-183), which minimises  sum_i ((y_i - f(x_i)) / sigma_i)^2 + lambda * int f''^2 dx.
//  * Hermite segments of degree 3 (value + slope at both ends, C1) and 5 (value + slope + second derivative, C2),
//    the standard Hermite basis (e.g. de Boor ch. I).
//
// Evaluation never allocates. Outside [x_front, x_back] the end cubic is extrapolated (callers that care check the
// range themselves).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace wheelset::core {

/// Value and first two derivatives of a function at a point.
struct Eval3 {
  double f = 0;   ///< value
  double d1 = 0;  ///< first derivative
  double d2 = 0;  ///< second derivative
};

enum class SplineEnd {
  natural,     ///< zero second derivative at the end
  clamped,     ///< given first derivative at the end
  not_a_knot,  ///< third derivative continuous across the second (and last but one) knot
};

class CubicSpline {
 public:
  CubicSpline() = default;
  /// Interpolating spline. x strictly increasing, at least 2 points (3 for not-a-knot; with 2 or 3 points the
  /// not-a-knot spline degenerates to the interpolating polynomial). Throws InputError on bad data.
  /// slope_front / slope_back are used only with SplineEnd::clamped.
  CubicSpline(std::span<const double> x, std::span<const double> y, SplineEnd front = SplineEnd::not_a_knot,
              SplineEnd back = SplineEnd::not_a_knot, double slope_front = 0, double slope_back = 0);

  /// Reinsch smoothing spline with natural ends. sigma: standard deviation of each y_i (> 0; one value for all
  /// points if sigma.size() == 1); lambda >= 0 the smoothing weight (0 = interpolation) in the units of
  /// sigma^2 * x^3 / y^2 ... i.e. the functional above.
  static CubicSpline smoothing(std::span<const double> x, std::span<const double> y, std::span<const double> sigma,
                               double lambda);

  bool empty() const { return x_.empty(); }
  std::size_t size() const { return x_.size(); }
  double x_front() const { return x_.front(); }
  double x_back() const { return x_.back(); }
  const std::vector<double>& knots() const { return x_; }

  /// Value at x.
  double operator()(double x) const;
  /// Value, slope and second derivative at x.
  Eval3 eval(double x) const;
  /// As eval(); `hint` is the interval index of a previous call (speeds up sorted or nearby queries).
  Eval3 eval(double x, std::size_t& hint) const;
  /// Third derivative on the interval that contains x (piecewise constant).
  double third(double x) const;
  /// Third derivative on interval i (x_i to x_{i+1}), i < size() - 1.
  double third_in(std::size_t i) const { return 6 * d_[i]; }
  /// Interval index i with x_i <= x < x_{i+1} (clamped to [0, size-2]).
  std::size_t interval(double x) const;

 private:
  std::size_t locate(double x, std::size_t hint) const;
  Eval3 eval_in(std::size_t i, double x) const;
  void set_from_second_derivatives(const std::vector<double>& y, const std::vector<double>& m);

  std::vector<double> x_;
  // On [x_i, x_{i+1}]: f = a_i + b_i t + c_i t^2 + d_i t^3 with t = x - x_i.
  std::vector<double> a_, b_, c_, d_;
};

// The Hermite segments are inline: the contact table evaluates several on one interval at one point, and the
// compiler then shares their basis functions.

/// Cubic Hermite segment on [x0, x1] with values f and slopes s at the ends.
inline Eval3 hermite3(double x, double x0, double x1, double f0, double s0, double f1, double s1) {
  const double h = x1 - x0, t = (x - x0) / h;
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t, d11 = 3 * t2 - 2 * t;
  const double e00 = 12 * t - 6, e10 = 6 * t - 4, e01 = -12 * t + 6, e11 = 6 * t - 2;
  return {h00 * f0 + h * h10 * s0 + h01 * f1 + h * h11 * s1, (d00 * f0 + d01 * f1) / h + d10 * s0 + d11 * s1,
          (e00 * f0 + e01 * f1) / (h * h) + (e10 * s0 + e11 * s1) / h};
}

/// The stationary points inside (0, 1) of the cubic Hermite on the unit interval with values f0, f1 and slopes
/// v0, v1 (slopes per unit of that interval: the step's length times the rates): the roots of its derivative
/// A s^2 + B s + C, in roots; returns how many (0 to 2).
inline int hermite3_stationary(double f0, double v0, double f1, double v1, double roots[2]) {
  const double A = 6 * (f0 - f1) + 3 * (v0 + v1), B = 6 * (f1 - f0) - 4 * v0 - 2 * v1, C = v0;
  double r[2];
  int n = 0;
  if (std::abs(A) < 1e-14 * (std::abs(B) + std::abs(C))) {
    if (B != 0) r[n++] = -C / B;
  } else if (const double d = B * B - 4 * A * C; d >= 0) {
    const double q = -0.5 * (B + std::copysign(std::sqrt(d), B));
    if (q != 0) r[n++] = C / q;
    r[n++] = q / A;
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (r[i] > 0 && r[i] < 1) roots[m++] = r[i];
  return m;
}

/// The largest |f| at the stationary points inside (0, 1) of that cubic (hermite3_stationary); 0 if it has none.
inline double hermite3_interior_max_abs(double f0, double v0, double f1, double v1) {
  double roots[2], m = 0;
  for (int i = 0, n = hermite3_stationary(f0, v0, f1, v1, roots); i < n; ++i)
    m = std::max(m, std::abs(hermite3(roots[i], 0, 1, f0, v0, f1, v1).f));
  return m;
}

/// Quintic Hermite segment on [x0, x1] with value, slope and second derivative at both ends (C2 when chained).
inline Eval3 hermite5(double x, double x0, double x1, const Eval3& e0, const Eval3& e1) {
  // f(t) = sum of the six quintic Hermite basis functions on t in [0,1], with slopes scaled by h and second
  // derivatives by h^2.
  const double h = x1 - x0, t = (x - x0) / h;
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  const double H0 = 1 - 10 * t3 + 15 * t4 - 6 * t5, H1 = t - 6 * t3 + 8 * t4 - 3 * t5;
  const double H2 = 0.5 * (t2 - 3 * t3 + 3 * t4 - t5), H3 = 0.5 * (t3 - 2 * t4 + t5);
  const double H4 = -4 * t3 + 7 * t4 - 3 * t5, H5 = 10 * t3 - 15 * t4 + 6 * t5;
  const double D0 = -30 * t2 + 60 * t3 - 30 * t4, D1 = 1 - 18 * t2 + 32 * t3 - 15 * t4;
  const double D2 = 0.5 * (2 * t - 9 * t2 + 12 * t3 - 5 * t4), D3 = 0.5 * (3 * t2 - 8 * t3 + 5 * t4);
  const double D4 = -12 * t2 + 28 * t3 - 15 * t4, D5 = 30 * t2 - 60 * t3 + 30 * t4;
  const double S0 = -60 * t + 180 * t2 - 120 * t3, S1 = -36 * t + 96 * t2 - 60 * t3;
  const double S2 = 0.5 * (2 - 18 * t + 36 * t2 - 20 * t3), S3 = 0.5 * (6 * t - 24 * t2 + 20 * t3);
  const double S4 = -24 * t + 84 * t2 - 60 * t3, S5 = 60 * t - 180 * t2 + 120 * t3;
  const double a0 = e0.f, a1 = h * e0.d1, a2 = h * h * e0.d2, b0 = e1.f, b1 = h * e1.d1, b2 = h * h * e1.d2;
  return {H0 * a0 + H1 * a1 + H2 * a2 + H3 * b2 + H4 * b1 + H5 * b0,
          (D0 * a0 + D1 * a1 + D2 * a2 + D3 * b2 + D4 * b1 + D5 * b0) / h,
          (S0 * a0 + S1 * a1 + S2 * a2 + S3 * b2 + S4 * b1 + S5 * b0) / (h * h)};
}

/// Solves a tridiagonal system in place: sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i] (Thomas
/// algorithm, no pivoting: callers pass diagonally dominant systems). rhs is overwritten with the solution.
void solve_tridiagonal(std::vector<double>& sub, std::vector<double>& diag, std::vector<double>& sup,
                       std::vector<double>& rhs);

}  // namespace wheelset::core
