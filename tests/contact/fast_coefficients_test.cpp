// The fast forms of the contact coefficients agree with their references: Hertz's m, n (Newton on the
// arithmetic-geometric mean) with the relations of Johnson eq. 4.39 evaluated by std::comp_ellint_1/2, and the
// Kalker table at a fixed Poisson's ratio with kalker_coefficients().
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {
namespace {

using test::near_rel;

TEST(HertzCoefficients, SatisfyJohnsonsRelationsWithTheLibraryEllipticIntegrals) {
  // Over the table's range and beyond (ratio 1 + 1e-6 .. 1e5, 60 points per decade): the axis ratio k' = n/m
  // reproduces B/A = (E/k'^2 - K)/(K - E), and m^3 = 2E/(pi k'^2), with K, E of modulus e, e^2 = 1 - k'^2.
  // (The bounds are those of evaluating the relations; the table interpolates to 1e-6.)
  for (double lr = std::log(1 + 1e-6); lr < std::log(1e5); lr += std::log(10.0) / 60) {
    const double ratio = std::exp(lr);
    const HertzCoefficients c = hertz_coefficients(ratio);
    const double kp = c.n / c.m, e = c.e;
    EXPECT_TRUE(near_rel(e * e, 1 - kp * kp, 1e-8)) << ratio;  // 1 - k'^2 cancels as e -> 0
    const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e);
    // K - E cancels for a near-circular ellipse: there B/A = 1 + 3/4 e^2 (1 + e^2 ...), compare B/A - 1.
    const double ratio_of_k = e < 1e-2 ? 1 + 0.75 * e * e * (1 + 0.625 * e * e) : (E / (kp * kp) - K) / (K - E);
    EXPECT_TRUE(near_rel(ratio_of_k - 1, ratio - 1, e < 1e-2 ? 1e-5 : 1e-10)) << ratio;
    EXPECT_TRUE(near_rel(c.m * c.m * c.m, 2 * E / (std::numbers::pi * kp * kp), 1e-11)) << ratio;
  }
}

TEST(HertzCoefficients, TooThinAnEllipseIsADomainError) {
  EXPECT_THROW(hertz_coefficients(1e30), DomainError);
}

TEST(KalkerCoefficientTable, GivesTheValuesOfKalkerCoefficients) {
  for (double nu : {0.0, 0.25, 0.28, 0.5}) {
    const KalkerCoefficientTable table(nu);
    // Both sides of the table, its rows, and the asymptotes beyond g = 0.1.
    for (double ab : {0.01, 0.05, 0.1, 0.13, 0.2, 0.45, 0.7, 1.0, 1.3, 2.0, 3.7, 10.0, 12.0, 80.0}) {
      const KalkerCoefficients t = table.at(ab), k = kalker_coefficients(ab, nu);
      EXPECT_EQ(t.C11, k.C11) << ab;
      EXPECT_EQ(t.C22, k.C22) << ab;
      EXPECT_EQ(t.C23, k.C23) << ab;
      EXPECT_EQ(t.C33, k.C33) << ab;
    }
  }
  EXPECT_THROW(KalkerCoefficientTable(0.6), InputError);
  EXPECT_THROW(KalkerCoefficientTable(0.3).at(0.0), InputError);
}

}  // namespace
}  // namespace wheelset::contact
