// Which FASTSIM traction bound is nearer Kalker's exact theory (as computed by CONTACT): the basis of the default
// (docs/creep_laws.md §2). Both laws here use wheelset's own (Kalker's unblended) flexibilities and the default
// 20 x 20 grid, as a run with law = "fastsim" does. Tolerances: the measured errors, rounded up.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "contact_spin_example.hpp"
#include "test_util.hpp"
#include "wheelset/contact/fastsim.hpp"

namespace wheelset::contact {
namespace {

struct Errors {
  double fy = 0, mz = 0;
};

// CONTACT's exact Fy/(mu N) and Mz [N mm] of its spin example (data/contact/fastsim_contact_reference.txt).
Errors spin_case_exact() {
  for (const auto& row : test::read_rows(test::data_path("contact/fastsim_contact_reference.txt")))
    if (row[0] == "exact") return {std::stod(row[3]), std::stod(row[4])};
  ADD_FAILURE() << "no 'exact' row";
  return {};
}

Errors spin_case_errors(FastsimBound bound) {
  const Errors exact = spin_case_exact();
  const ContactInput c = test_fixture::contact_spin_example();
  const CreepForce F = Fastsim({20, 20, bound}).evaluate(test_fixture::contact_spin_creepage, c);
  return {F.Fy / (c.mu * c.N) / exact.fy - 1, F.Mz * 1e3 / exact.mz - 1};
}

TEST(FastsimVsExact, TheDefaultEllipticBoundIsNearerTheExactSpinCase) {
  // Measured: elliptic Fy -1.5 %, Mz -7.8 %; parabolic Fy +7.6 %, Mz -22.9 %.
  EXPECT_EQ(FastsimOptions{}.bound, FastsimBound::elliptic);
  const Errors e = spin_case_errors(FastsimBound::elliptic), p = spin_case_errors(FastsimBound::parabolic);
  EXPECT_LT(std::abs(e.fy), 0.02);
  EXPECT_LT(std::abs(e.mz), 0.085);
  EXPECT_LT(std::abs(e.fy), std::abs(p.fy));
  EXPECT_LT(std::abs(e.mz), std::abs(p.mz));
}

TEST(FastsimVsExact, TheDefaultEllipticBoundIsNearerTheExactTractionCurve) {
  // data/contact/contact_exact_traction_curve.txt; measured mean |error| elliptic 2.9 % (largest 4.4 %), parabolic
  // 4.0 % (largest 5.5 %).
  ContactInput c;
  c.N = 106.7e3;
  c.a = 6.304e-3;
  c.b = 12.61e-3;
  c.elastic = Elastic::from_G_nu(8.2e10, 0.28);
  c.mu = 0.33;
  double mean[2] = {0, 0}, largest[2] = {0, 0};
  int n = 0;
  for (const auto& row : test::read_rows(test::data_path("contact/contact_exact_traction_curve.txt"))) {
    const double xi = std::stod(row[0]), exact = std::stod(row[1]);
    for (int b = 0; b < 2; ++b) {
      const Fastsim f({20, 20, b == 0 ? FastsimBound::elliptic : FastsimBound::parabolic});
      const double err = std::abs(std::abs(f.evaluate({xi, 0, 0}, c).Fx) / (c.mu * c.N) / exact - 1);
      mean[b] += err;
      largest[b] = std::max(largest[b], err);
    }
    ++n;
  }
  ASSERT_EQ(n, 6);
  mean[0] /= n;
  mean[1] /= n;
  EXPECT_LT(mean[0], 0.031);
  EXPECT_LT(largest[0], 0.046);
  EXPECT_LT(mean[0], mean[1]);
  RecordProperty("mean_error_elliptic", std::to_string(mean[0]));
  RecordProperty("mean_error_parabolic", std::to_string(mean[1]));
}

TEST(FastsimVsExact, BlendingTheFlexibilitiesMovesTheSpinCaseAwayFromTheExactValue) {
  // CONTACT's blending towards one flexibility (blended_flexibilities) with the elliptic bound: Fy -2.3 % instead
  // of -1.8 % at 1000 x 1000 (measured), which is why it is an option and not the default. Pure longitudinal
  // creepage is unchanged by it (one creepage: the combined flexibility is L1).
  const ContactInput c = test_fixture::contact_spin_example();
  const Creepage& s = test_fixture::contact_spin_creepage;
  const double exact = spin_case_exact().fy;
  const double plain = Fastsim({1000, 1000, FastsimBound::elliptic, false}).evaluate(s, c).Fy / (c.mu * c.N);
  const double blended = Fastsim({1000, 1000, FastsimBound::elliptic, true}).evaluate(s, c).Fy / (c.mu * c.N);
  EXPECT_LT(std::abs(plain / exact - 1), std::abs(blended / exact - 1));
  EXPECT_NEAR(blended / exact - 1, -0.023, 0.002);
  const Creepage xi_only{1e-3, 0, 0};
  EXPECT_DOUBLE_EQ(Fastsim({20, 20, FastsimBound::elliptic, true}).evaluate(xi_only, c).Fx,
                   Fastsim({20, 20, FastsimBound::elliptic, false}).evaluate(xi_only, c).Fx);
}

}  // namespace
}  // namespace wheelset::contact
