#include "wheelset/contact/hertz.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "test_util.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {
namespace {

using test::near_rel;
constexpr double pi = std::numbers::pi;

TEST(Hertz, EqualCurvaturesGiveACircleWithTheClosedFormRadius) {
  // Sphere of radius R on a flat: A = B = 1/(2R), a^3 = 3 N R / (4 E*), approach = a^2 / R.
  const Elastic el = Elastic::steel();
  const double R = 0.46, N = 80e3;
  const HertzPatch p = hertz(N, 0.5 / R, 0.5 / R, el);
  const double a = std::cbrt(3 * N * R / (4 * el.contact_modulus()));
  EXPECT_DOUBLE_EQ(p.a, p.b);
  EXPECT_TRUE(near_rel(p.a, a, 1e-12));
  EXPECT_TRUE(near_rel(p.approach, a * a / R, 1e-12));
  EXPECT_TRUE(near_rel(p.p0, 3 * N / (2 * pi * a * a), 1e-12));
}

TEST(Hertz, CoefficientsMatchTheEllipticIntegralTable) {
  // data/contact/hertz_m_n_coefficients.txt: theta, m_exact, n_exact (4 decimals), m_tab, n_tab (classical).
  const auto rows = test::read_rows(test::data_path("contact/hertz_m_n_coefficients.txt"));
  ASSERT_EQ(rows.size(), 15u);
  const Elastic el = Elastic::steel();
  for (const auto& r : rows) {
    const double theta = std::stod(r[0]) * pi / 180;
    // cos(theta) = (B - A)/(A + B) with A + B = 1: A < B so a (rolling) is the major semi-axis.
    const double A = 0.5 * (1 - std::cos(theta)), B = 0.5 * (1 + std::cos(theta));
    const double N = 1e5;
    const HertzPatch p = hertz(N, A, B, el);
    const double c = std::cbrt(3 * N / (4 * el.contact_modulus() * (A + B)));
    EXPECT_NEAR(p.a / c, std::stod(r[1]), 6e-5) << "theta " << r[0];
    EXPECT_NEAR(p.b / c, std::stod(r[2]), 6e-5) << "theta " << r[0];
    EXPECT_NEAR(hertz_theta(A, B), theta, 1e-12);
    // The classical printed table agrees to 0.01 except the known misprints at 10 and 20 deg (n, m).
    if (r[0] != "10" && r[0] != "20") {
      EXPECT_NEAR(p.a / c, std::stod(r[3]), 0.01) << "theta " << r[0];
      EXPECT_NEAR(p.b / c, std::stod(r[4]), 0.01) << "theta " << r[0];
    }
  }
}

TEST(Hertz, SemiAxesFollowTheSmallerCurvatureAndSatisfyJohnsonsRelations) {
  // Johnson (1985) eqs. 3.? for the Hertz ellipse (major a_M, minor b_m, e^2 = 1 - (b_m/a_M)^2):
  //   A_major_dir = p0 b_m (K - E) / (E* e^2 a_M^2),  B_minor_dir = p0 b_m ((a_M/b_m)^2 E - K) / (E* e^2 a_M^2),
  //   approach = p0 b_m K / E*. These recover the inputs independently of the inversion used in hertz().
  const Elastic el = Elastic::steel();
  for (double ratio : {1.5, 4.0, 20.0, 300.0}) {
    for (bool rolling_major : {true, false}) {
      const double small = 0.8, large = small * ratio;
      const double A = rolling_major ? small : large, B = rolling_major ? large : small;
      const HertzPatch p = hertz(1e5, A, B, el);
      const double aM = std::max(p.a, p.b), bm = std::min(p.a, p.b);
      EXPECT_EQ(p.a > p.b, rolling_major);
      const double e2 = 1 - (bm / aM) * (bm / aM), e = std::sqrt(e2);
      const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e), Es = el.contact_modulus();
      EXPECT_TRUE(near_rel(p.p0, 3e5 / (2 * pi * p.a * p.b), 1e-12));
      EXPECT_TRUE(near_rel(small, p.p0 * bm * (K - E) / (Es * e2 * aM * aM), 1e-8)) << ratio;
      EXPECT_TRUE(near_rel(large, p.p0 * bm * ((aM / bm) * (aM / bm) * E - K) / (Es * e2 * aM * aM), 1e-8)) << ratio;
      EXPECT_TRUE(near_rel(p.approach, p.p0 * bm * K / Es, 1e-10)) << ratio;
    }
  }
}

TEST(Hertz, TabulatedCoefficientsMatchTheExactInversion) {
  const HertzCoefficientTable table;
  for (double ratio : {1.0, 1.001, 1.7, 3.3, 12.0, 95.0, 1234.0, 9000.0}) {
    const HertzCoefficients exact = hertz_coefficients(ratio), fast = table.at(ratio);
    EXPECT_TRUE(near_rel(fast.m, exact.m, 1e-6)) << ratio;
    EXPECT_TRUE(near_rel(fast.n, exact.n, 1e-6)) << ratio;
  }
}

TEST(Hertz, TableFilledOnDemandGivesTheSameNumbersInAnyOrderAndFromThreads) {
  // The table's chunks are filled when first read: whatever the order of the reads, and from several threads at
  // once, every coefficient is the same number.
  std::vector<double> ratios;
  for (double r = 1; r < 2e4; r *= 1.013) ratios.push_back(r);
  const HertzCoefficientTable ascending, descending, threaded;
  std::vector<HertzCoefficients> a, d(ratios.size()), t1(ratios.size()), t2(ratios.size());
  for (double r : ratios) a.push_back(ascending.at(r));
  for (std::size_t i = ratios.size(); i-- > 0;) d[i] = descending.at(ratios[i]);
  std::thread first([&] {
    for (std::size_t i = 0; i < ratios.size(); ++i) t1[i] = threaded.at(ratios[i]);
  });
  std::thread second([&] {
    for (std::size_t i = ratios.size(); i-- > 0;) t2[i] = threaded.at(ratios[i]);
  });
  first.join();
  second.join();
  for (std::size_t i = 0; i < ratios.size(); ++i)
    for (const auto* other : {&d[i], &t1[i], &t2[i]}) {
      ASSERT_EQ(a[i].m, other->m) << ratios[i];
      ASSERT_EQ(a[i].n, other->n) << ratios[i];
      ASSERT_EQ(a[i].K, other->K) << ratios[i];
    }
}

TEST(Hertz, ZeroLoadGivesAZeroPatchNotNaN) {
  const HertzPatch p = hertz(0.0, 1.0, 3.0, Elastic::steel());
  EXPECT_EQ(p.a, 0.0);
  EXPECT_EQ(p.b, 0.0);
  EXPECT_EQ(p.p0, 0.0);
  EXPECT_EQ(p.approach, 0.0);
}

TEST(Hertz, ConformalOrNegativeInputsAreClearErrors) {
  const Elastic el = Elastic::steel();
  EXPECT_THROW(hertz(1e4, 1.0, -1.0, el), DomainError);
  EXPECT_THROW(hertz(1e4, -2.0, 1.0, el), DomainError);
  EXPECT_THROW(hertz(1e4, 0.0, 1.0, el), DomainError);
  EXPECT_THROW(hertz(-1.0, 1.0, 1.0, el), InputError);
  try {
    hertz(-5.0, 1.0, 1.0, el);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-5"), std::string::npos);
  }
}

TEST(Hertz, RadiiFormTreatsTheWheelThroatAsConcave) {
  // Wheel r = 0.46 m, tread flat (inf), rail crown 0.3 m: A = 1/(2*0.46), B = 1/(2*0.3).
  const Curvatures k = curvatures_from_radii(0.46, INFINITY, 0.3);
  EXPECT_DOUBLE_EQ(k.A, 0.5 / 0.46);
  EXPECT_DOUBLE_EQ(k.B, 0.5 / 0.3);
  // A concave throat of 15 mm against a 14 mm gauge corner: B = (1/-0.015 + 1/0.014)/2 > 0.
  const Curvatures t = curvatures_from_radii(0.46, -0.015, 0.014);
  EXPECT_GT(t.B, 0);
  EXPECT_THROW(curvatures_from_radii(0.46, 0.0, 0.3), InputError);
  // A throat more tightly curved than the rail: conformal, rejected by hertz().
  const Curvatures c = curvatures_from_radii(0.46, -0.010, 0.014);
  EXPECT_THROW(hertz(1e4, c.A, c.B, Elastic::steel()), DomainError);
}

TEST(Elastic, SameMaterialGivesEStarEqualToGOverOneMinusNu) {
  const Elastic s = Elastic::from_two_bodies(2.1e11, 0.28, 2.1e11, 0.28);
  EXPECT_TRUE(near_rel(s.contact_modulus(), s.G / (1 - s.nu), 1e-12));
  EXPECT_TRUE(near_rel(s.G, 2.1e11 / 2.56, 1e-12));
  EXPECT_THROW(Elastic::from_G_nu(8e10, 0.5), InputError);
  EXPECT_THROW(Elastic::from_G_nu(-1, 0.3), InputError);
}

}  // namespace
}  // namespace wheelset::contact
