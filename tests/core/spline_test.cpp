// Splines, Hermite segments and root finding (core numerics used by profiles and contact tables).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wheelset/core/roots.hpp"
#include "wheelset/core/spline.hpp"

namespace wheelset::test {
namespace {

TEST(CubicSpline, NotAKnotReproducesACubicExactly) {
  std::vector<double> x, y;
  auto f = [](double t) { return 1 - 2 * t + 0.5 * t * t + 0.25 * t * t * t; };
  for (double t : {-1.0, -0.6, 0.1, 0.2, 0.9, 1.7, 2.0}) {
    x.push_back(t);
    y.push_back(f(t));
  }
  const core::CubicSpline s(x, y);
  for (double t = -1; t <= 2; t += 0.137) {
    const auto e = s.eval(t);
    EXPECT_NEAR(e.f, f(t), 1e-12);
    EXPECT_NEAR(e.d1, -2 + t + 0.75 * t * t, 1e-11);
    EXPECT_NEAR(e.d2, 1 + 1.5 * t, 1e-10);
  }
}

TEST(CubicSpline, ClampedAndNaturalEndsHoldTheirConditions) {
  const std::vector<double> x{0, 1, 2, 3, 4}, y{0, 1, 0, 1, 0};
  const core::CubicSpline c(x, y, core::SplineEnd::clamped, core::SplineEnd::clamped, 0.5, -0.25);
  EXPECT_NEAR(c.eval(0).d1, 0.5, 1e-12);
  EXPECT_NEAR(c.eval(4).d1, -0.25, 1e-12);
  const core::CubicSpline n(x, y, core::SplineEnd::natural, core::SplineEnd::natural);
  EXPECT_NEAR(n.eval(0).d2, 0, 1e-12);
  EXPECT_NEAR(n.eval(4).d2, 0, 1e-12);
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(n(x[k]), y[k], 1e-12);
}

TEST(CubicSpline, SmoothingWithoutWeightInterpolatesAndWithWeightSmooths) {
  std::vector<double> x, y;
  for (int k = 0; k <= 40; ++k) {
    x.push_back(0.1 * k);
    y.push_back(std::sin(0.1 * k) + ((k % 2) ? 1e-3 : -1e-3));  // alternating noise
  }
  const double sig[1] = {1e-3};
  const auto interp = core::CubicSpline::smoothing(x, y, sig, 0.0);
  const core::CubicSpline natural(x, y, core::SplineEnd::natural, core::SplineEnd::natural);
  for (double t = 0.05; t < 4; t += 0.3) EXPECT_NEAR(interp(t), natural(t), 1e-12);
  // Attenuation of the alternating noise (k = pi/h): 1/(1 + lambda k^4 sigma^2 h/2) = 1/6 for lambda = 1000.
  const auto smooth = core::CubicSpline::smoothing(x, y, sig, 1000.0);
  double err_raw = 0, err_smooth = 0;
  for (std::size_t k = 5; k < 35; ++k) {
    err_raw += std::abs(natural(x[k]) - std::sin(x[k]));
    err_smooth += std::abs(smooth(x[k]) - std::sin(x[k]));
  }
  EXPECT_LT(err_smooth, 0.25 * err_raw);
}

TEST(Hermite, QuinticSegmentReproducesAQuintic) {
  auto f = [](double t) { return 0.3 + t - 2 * t * t + 0.7 * std::pow(t, 3) - 0.2 * std::pow(t, 4) + 0.05 * std::pow(t, 5); };
  auto d1 = [](double t) { return 1 - 4 * t + 2.1 * t * t - 0.8 * std::pow(t, 3) + 0.25 * std::pow(t, 4); };
  auto d2 = [](double t) { return -4 + 4.2 * t - 2.4 * t * t + std::pow(t, 3); };
  const double a = -0.7, b = 1.3;
  const core::Eval3 e0{f(a), d1(a), d2(a)}, e1{f(b), d1(b), d2(b)};
  for (double t = a; t <= b; t += 0.1) {
    const auto e = core::hermite5(t, a, b, e0, e1);
    EXPECT_NEAR(e.f, f(t), 1e-12);
    EXPECT_NEAR(e.d1, d1(t), 1e-11);
    EXPECT_NEAR(e.d2, d2(t), 1e-10);
  }
  const auto c = core::hermite3(0.4, 0, 1, 1, 0, 2, 0);
  EXPECT_NEAR(c.f, 1 + (3 * 0.16 - 2 * 0.064), 1e-14);
}

TEST(Brent, FindsABracketedRootAndReportsAMissingBracket) {
  const auto r = core::brent([](double x) { return std::cos(x) - x; }, 0, 1, 1e-14);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.7390851332151607, 1e-13);
  const auto n = core::brent([](double x) { return x * x + 1; }, -1, 1, 1e-12);
  EXPECT_FALSE(n.bracketed);
  EXPECT_FALSE(n.converged);
}

TEST(SafeguardedNewton, ConvergesWherePlainNewtonCycles) {
  // sign(x) sqrt(|x - 1|): Newton jumps from 1 + d to 1 - d for ever; the bracket ends that.
  auto f = [](double x, double& d) {
    const double t = x - 1;
    d = 0.5 / std::sqrt(std::abs(t));
    return std::copysign(std::sqrt(std::abs(t)), t);
  };
  const auto r = core::safeguarded_newton(f, 1.3, 1e-3, 1e-13);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 1.0, 1e-12);
  // A kink (slope 1, then 6, the shape of y + r0 Phi(y) at a flange jump) from either side.
  auto kink = [](double x, double& d) {
    d = x < 0.008 ? 1.0 : 6.0;
    return x < 0.008 ? x - 0.009 : 0.008 - 0.009 + 6 * (x - 0.008);
  };
  for (double x0 : {0.0, 0.0085, 0.02}) {
    const auto k = core::safeguarded_newton(kink, x0, 1e-4, 1e-15);
    EXPECT_TRUE(k.converged) << x0;
    EXPECT_NEAR(k.x, 0.008 + 0.001 / 6, 1e-14) << x0;
  }
  // Without a root: not converged, no exception.
  const auto n = core::safeguarded_newton(
      [](double x, double& d) {
        d = 2 * x;
        return x * x + 1;
      },
      0.5, 1e-3, 1e-12, 40);
  EXPECT_FALSE(n.converged);
}

}  // namespace
}  // namespace wheelset::test
