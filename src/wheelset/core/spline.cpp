#include "wheelset/core/spline.hpp"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::core {

void solve_tridiagonal(std::vector<double>& sub, std::vector<double>& diag, std::vector<double>& sup,
                       std::vector<double>& rhs) {
  const std::size_t n = diag.size();
  WHEELSET_ASSERT(sub.size() == n && sup.size() == n && rhs.size() == n);
  if (n == 0) return;
  for (std::size_t i = 1; i < n; ++i) {
    const double w = sub[i] / diag[i - 1];
    diag[i] -= w * sup[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  rhs[n - 1] /= diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) rhs[i] = (rhs[i] - sup[i] * rhs[i + 1]) / diag[i];
}

namespace {

void check_knots(std::span<const double> x, std::span<const double> y, std::size_t min_points) {
  if (x.size() != y.size())
    throw InputError(fmt::format("spline: {} abscissae but {} values", x.size(), y.size()));
  if (x.size() < min_points)
    throw InputError(fmt::format("spline: needs at least {} points, got {}", min_points, x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw InputError(fmt::format("spline: point {} is not finite ({}, {})", i, x[i], y[i]));
    if (i > 0 && !(x[i] > x[i - 1]))
      throw InputError(fmt::format("spline: abscissae must increase strictly; x[{}] = {} after x[{}] = {}", i,
                                   format_value(x[i]), i - 1, format_value(x[i - 1])));
  }
}

}  // namespace

CubicSpline::CubicSpline(std::span<const double> x, std::span<const double> y, SplineEnd front, SplineEnd back,
                         double slope_front, double slope_back) {
  check_knots(x, y, 2);
  const std::size_t n = x.size();
  x_.assign(x.begin(), x.end());
  std::vector<double> yy(y.begin(), y.end());
  std::vector<double> m(n, 0.0);  // second derivatives at the knots
  if (n == 2) {
    if (front == SplineEnd::clamped && back == SplineEnd::clamped) {
      // Cubic with given end slopes: solve the 2x2 system for the end second derivatives.
      const double h = x[1] - x[0], s = (y[1] - y[0]) / h;
      // 2h m0 + h m1 = 6 (s - s0);  h m0 + 2h m1 = 6 (s1 - s)
      const double r0 = 6 * (s - slope_front), r1 = 6 * (slope_back - s);
      m[0] = (2 * r0 - r1) / (3 * h);
      m[1] = (2 * r1 - r0) / (3 * h);
    }
    set_from_second_derivatives(yy, m);
    return;
  }
  if (n == 3 && (front == SplineEnd::not_a_knot || back == SplineEnd::not_a_knot)) {
    // The not-a-knot spline through three points is the interpolating parabola.
    const double h0 = x[1] - x[0], h1 = x[2] - x[1];
    const double c = ((y[2] - y[1]) / h1 - (y[1] - y[0]) / h0) / (h0 + h1);
    std::fill(m.begin(), m.end(), 2 * c);
    set_from_second_derivatives(yy, m);
    return;
  }
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    delta[i] = (y[i + 1] - y[i]) / h[i];
  }
  // Unknowns m_0..m_{n-1}; equations: row 0 (front), rows 1..n-2 (continuity of slope), row n-1 (back).
  std::vector<double> sub(n, 0.0), diag(n, 0.0), sup(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    sub[i] = h[i - 1];
    diag[i] = 2 * (h[i - 1] + h[i]);
    sup[i] = h[i];
    rhs[i] = 6 * (delta[i] - delta[i - 1]);
  }
  std::size_t first = 0, last = n - 1;  // rows actually solved
  switch (front) {
    case SplineEnd::natural: diag[0] = 1; sup[0] = 0; rhs[0] = 0; break;
    case SplineEnd::clamped: diag[0] = 2 * h[0]; sup[0] = h[0]; rhs[0] = 6 * (delta[0] - slope_front); break;
    case SplineEnd::not_a_knot: {
      // m0 = m1 (1 + h0/h1) - m2 h0/h1, substituted into row 1.
      const double r = h[0] / h[1];
      diag[1] = 3 * h[0] + 2 * h[1] + h[0] * r;
      sup[1] = h[1] - h[0] * r;
      sub[1] = 0;
      first = 1;
      break;
    }
  }
  switch (back) {
    case SplineEnd::natural: diag[n - 1] = 1; sub[n - 1] = 0; rhs[n - 1] = 0; break;
    case SplineEnd::clamped:
      sub[n - 1] = h[n - 2]; diag[n - 1] = 2 * h[n - 2]; rhs[n - 1] = 6 * (slope_back - delta[n - 2]);
      break;
    case SplineEnd::not_a_knot: {
      const double r = h[n - 2] / h[n - 3];
      diag[n - 2] = 3 * h[n - 2] + 2 * h[n - 3] + h[n - 2] * r;
      sub[n - 2] = h[n - 3] - h[n - 2] * r;
      sup[n - 2] = 0;
      last = n - 2;
      break;
    }
  }
  if (first == 1 && last == n - 2 && n == 4) {
    // Both ends not-a-knot with 4 points: the spline is the interpolating cubic; rows 1 and 2 are coupled only.
  }
  std::vector<double> s(sub.begin() + static_cast<std::ptrdiff_t>(first), sub.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  std::vector<double> dg(diag.begin() + static_cast<std::ptrdiff_t>(first), diag.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  std::vector<double> sp(sup.begin() + static_cast<std::ptrdiff_t>(first), sup.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  std::vector<double> r(rhs.begin() + static_cast<std::ptrdiff_t>(first), rhs.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  solve_tridiagonal(s, dg, sp, r);
  for (std::size_t i = first; i <= last; ++i) m[i] = r[i - first];
  if (first == 1) m[0] = m[1] * (1 + h[0] / h[1]) - m[2] * h[0] / h[1];
  if (last == n - 2) m[n - 1] = m[n - 2] * (1 + h[n - 2] / h[n - 3]) - m[n - 3] * h[n - 2] / h[n - 3];
  set_from_second_derivatives(yy, m);
}

CubicSpline CubicSpline::smoothing(std::span<const double> x, std::span<const double> y,
                                   std::span<const double> sigma, double lambda) {
  check_knots(x, y, 3);
  require_non_negative(lambda, "smoothing weight lambda", "");
  const std::size_t n = x.size();
  if (sigma.size() != 1 && sigma.size() != n)
    throw InputError(fmt::format("smoothing spline: {} sigma values for {} points", sigma.size(), n));
  auto sig = [&](std::size_t i) { return sigma.size() == 1 ? sigma[0] : sigma[i]; };
  for (std::size_t i = 0; i < sigma.size(); ++i) require_positive(sigma[i], "smoothing spline sigma", "");
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  const auto m = static_cast<Eigen::Index>(n - 2);
  // Q (n x n-2): column j (interior knot j+1) has 1/h_j, -1/h_j - 1/h_{j+1}, 1/h_{j+1} in rows j, j+1, j+2.
  auto q = [&](std::size_t row, std::size_t col) -> double {
    if (row == col) return 1 / h[col];
    if (row == col + 1) return -1 / h[col] - 1 / h[col + 1];
    if (row == col + 2) return 1 / h[col + 1];
    return 0;
  };
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd qty(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    qty(j) = y[uj] * q(uj, uj) + y[uj + 1] * q(uj + 1, uj) + y[uj + 2] * q(uj + 2, uj);
    for (Eigen::Index k = std::max<Eigen::Index>(0, j - 2); k <= std::min<Eigen::Index>(m - 1, j + 2); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      double v = 0;
      if (k == j) v += (h[uj] + h[uj + 1]) / 3;
      if (k == j + 1 || k + 1 == j) v += h[std::max(uj, uk)] / 6;
      // (Q^T W^-1 Q)_{jk} = sum_rows q(r,j) sigma_r^2 q(r,k)
      double s = 0;
      for (std::size_t row = std::max(uj, uk); row <= std::min(uj, uk) + 2; ++row) s += q(row, uj) * sig(row) * sig(row) * q(row, uk);
      v += lambda * s;
      if (v != 0) trip.emplace_back(j, k, v);
    }
  }
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) throw InputError("smoothing spline: the system is singular");
  const Eigen::VectorXd gamma = solver.solve(qty);
  std::vector<double> g(y.begin(), y.end()), mm(n, 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    double qg = 0;
    for (std::size_t j = (r >= 2 ? r - 2 : 0); j <= std::min(r, n - 3); ++j) qg += q(r, j) * gamma(static_cast<Eigen::Index>(j));
    g[r] = y[r] - lambda * sig(r) * sig(r) * qg;
  }
  for (std::size_t j = 0; j + 2 < n; ++j) mm[j + 1] = gamma(static_cast<Eigen::Index>(j));
  CubicSpline s;
  s.x_.assign(x.begin(), x.end());
  s.set_from_second_derivatives(g, mm);
  return s;
}

void CubicSpline::set_from_second_derivatives(const std::vector<double>& y, const std::vector<double>& m) {
  const std::size_t n = x_.size();
  a_.resize(n - 1);
  b_.resize(n - 1);
  c_.resize(n - 1);
  d_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = x_[i + 1] - x_[i];
    a_[i] = y[i];
    b_[i] = (y[i + 1] - y[i]) / h - h * (2 * m[i] + m[i + 1]) / 6;
    c_[i] = m[i] / 2;
    d_[i] = (m[i + 1] - m[i]) / (6 * h);
  }
}

std::size_t CubicSpline::locate(double x, std::size_t hint) const {
  const std::size_t last = x_.size() - 2;
  if (hint > last) return interval(x);
  // Walk a few intervals from the hint (sorted or nearby queries), else bisect.
  std::size_t i = hint;
  for (int k = 0; k < 8; ++k) {
    if (x < x_[i]) {
      if (i == 0) return 0;
      --i;
    } else if (x >= x_[i + 1]) {
      if (i == last) return last;
      ++i;
    } else {
      return i;
    }
  }
  return interval(x);
}

std::size_t CubicSpline::interval(double x) const {
  WHEELSET_ASSERT(x_.size() >= 2);
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  if (it == x_.begin()) return 0;
  const auto i = static_cast<std::size_t>(it - x_.begin()) - 1;
  return std::min(i, x_.size() - 2);
}

Eval3 CubicSpline::eval_in(std::size_t i, double x) const {
  const double t = x - x_[i];
  return {a_[i] + t * (b_[i] + t * (c_[i] + t * d_[i])), b_[i] + t * (2 * c_[i] + 3 * t * d_[i]),
          2 * c_[i] + 6 * t * d_[i]};
}

double CubicSpline::operator()(double x) const { return eval(x).f; }
Eval3 CubicSpline::eval(double x) const { return eval_in(interval(x), x); }
Eval3 CubicSpline::eval(double x, std::size_t& hint) const {
  hint = locate(x, hint);
  return eval_in(hint, x);
}
double CubicSpline::third(double x) const { return 6 * d_[interval(x)]; }

}  // namespace wheelset::core
