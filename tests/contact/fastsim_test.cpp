// FASTSIM (fastsim.hpp): linear limits, grid convergence, full slip, the three-flexibility Mz, options, and that
// an evaluation does not allocate.
#include "wheelset/contact/fastsim.hpp"

#include <gmock/gmock.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "allocation_counter.hpp"
#include "contact/typical_contact.hpp"
#include "test_util.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {
namespace {

using test::near_rel;
using ::testing::HasSubstr;
constexpr double pi = std::numbers::pi;

using test_fixture::typical_contact;

class FastsimTest : public ::testing::Test {
 protected:
  ContactInput c = typical_contact();
  KalkerCoefficients k = kalker_coefficients(c.a / c.b, c.elastic.nu);
  CreepStiffness f = creep_stiffness(c.a, c.b, c.elastic.G, k);
  Flexibilities L = fastsim_flexibilities(c.a, c.b, c.elastic.G, k);
  double small = 1e-8;  // creepage giving 1e-8 of mu N in the linear theory: full adhesion
};

TEST_F(FastsimTest, FlexibilitiesAreKalkers) {
  EXPECT_DOUBLE_EQ(L.L1, 8 * c.a / (3 * k.C11 * c.elastic.G));
  EXPECT_DOUBLE_EQ(L.L2, 8 * c.a / (3 * k.C22 * c.elastic.G));
  EXPECT_DOUBLE_EQ(L.L3, pi * c.a * c.a / (4 * std::sqrt(c.a * c.b) * k.C23 * c.elastic.G));
}

TEST_F(FastsimTest, LinearSlopesAreKalkersUpToTheMidpointRuleAcrossStrips) {
  // In full adhesion the traction is linear along each strip, which the midpoint rule along x integrates
  // exactly; across strips the midpoint rule overestimates the integral of a(y)^2 by exactly 1/(2 ny^2).
  for (int ny : {3, 8, 20, 50}) {
    for (int nx : {1, 7, 20}) {
      const Fastsim law({ny, nx, FastsimBound::parabolic});
      const double dxi = small * c.mu * c.N / f.f11, deta = small * c.mu * c.N / f.f22;
      const double factor = 1 + 1.0 / (2.0 * ny * ny);
      EXPECT_TRUE(near_rel(-law.evaluate({dxi, 0, 0}, c).Fx / dxi, factor * f.f11, 1e-9)) << ny << " " << nx;
      EXPECT_TRUE(near_rel(-law.evaluate({0, deta, 0}, c).Fy / deta, factor * f.f22, 1e-9)) << ny << " " << nx;
    }
  }
}

TEST_F(FastsimTest, SpinSlopeConvergesToKalkersC23AtSecondOrder) {
  const double dphi = small * c.mu * c.N / f.f23;
  double previous = 1;
  for (int n : {10, 20, 40, 80}) {
    const CreepForce F = Fastsim({n, n, FastsimBound::parabolic}).evaluate({0, 0, dphi}, c);
    const double err = std::abs(-F.Fy / dphi / f.f23 - 1);
    EXPECT_LT(err, 0.7 / (n * n)) << n;  // measured 0.65/n^2 .. 0.55/n^2
    EXPECT_LT(err, previous / 3.5) << n;
    previous = err;
  }
}

TEST_F(FastsimTest, SpinMomentSlopesAreThoseOfTheThreeFlexibilityTheory) {
  // Mz = pi a^3 b/(4 L2) eta - 8 a^2 b^3/(15 L3) phi in full adhesion (fastsim.hpp); not Kalker's f23, f33.
  const Fastsim law({200, 200, FastsimBound::parabolic});
  const double deta = small * c.mu * c.N / f.f22, dphi = small * c.mu * c.N / f.f23;
  const double m_eta = pi * std::pow(c.a, 3) * c.b / (4 * L.L2);
  const double m_phi = 8 * c.a * c.a * std::pow(c.b, 3) / (15 * L.L3);
  EXPECT_TRUE(near_rel(law.evaluate({0, deta, 0}, c).Mz / deta, m_eta, 2e-4));
  EXPECT_TRUE(near_rel(-law.evaluate({0, 0, dphi}, c).Mz / dphi, m_phi, 2e-4));
  // ... which are 24 % and 17.5 % below Kalker's for this ellipse (a/b = 1.44, nu = 0.28):
  EXPECT_NEAR(m_eta / f.f23, 0.758, 0.002);
  EXPECT_NEAR(m_phi / f.f33, 0.825, 0.002);
  RecordProperty("Mz_eta_over_f23", std::to_string(m_eta / f.f23));
  RecordProperty("Mz_phi_over_f33", std::to_string(m_phi / f.f33));
}

TEST_F(FastsimTest, GridConvergence) {
  // Error of the forces against a 640 x 640 solution, for both traction bounds (docs/creep_laws.md, table). The
  // default grid (20 x 20) stays within 0.5 % (parabolic) and 1.6 % (elliptic: the square-root edge of the bound is
  // resolved more slowly; measured 1.47 % at the start of the creep curve) for translational creepage and 1.1 % for
  // spin-dominated cases, and refining the grid reduces the error. Parabolic: at first order or better at every
  // step. Elliptic: from 40 x 40 on, and more slowly with large spin (measured (0, 1e-3, -0.5): 8.5e-4, 1.67e-3,
  // 1.25e-3, 7.5e-4 at 20, 40, 80, 160; the 20 x 20 value is by chance small).
  for (const FastsimBound bound : {FastsimBound::parabolic, FastsimBound::elliptic}) {
  const bool elliptic = bound == FastsimBound::elliptic;
  const Fastsim reference({640, 640, bound});
  struct Case {
    Creepage s;
    double tol_default;
  };
  const Case cases[] = {{{5e-4, 0, 0}, 5e-3},     {{2e-3, 0, 0}, 5e-3},        {{0, -2e-3, 0}, 5e-3},
                        {{1e-3, 1e-3, 0}, 5e-3},  {{1e-3, -1e-3, 0.3}, 1.1e-2}, {{0, 0, 1.0}, 1.1e-2},
                        {{0, 1e-3, -0.5}, 1.1e-2}};
  for (const Case& cs : cases) {
    const CreepForce R = reference.evaluate(cs.s, c);
    const double scale = std::hypot(R.Fx, R.Fy);
    auto error = [&](int n) {
      const CreepForce F = Fastsim({n, n, bound}).evaluate(cs.s, c);
      return std::hypot(F.Fx - R.Fx, F.Fy - R.Fy) / scale;
    };
    const double e20 = error(20), e40 = error(40), e80 = error(80), e160 = error(160);
    const std::string what = fmt::format("bound {}, creepage {} {} {}: errors {:.2e} {:.2e} {:.2e} {:.2e}",
                                         bound == FastsimBound::parabolic ? "parabolic" : "elliptic", cs.s.xi,
                                         cs.s.eta, cs.s.phi, e20, e40, e80, e160);
    EXPECT_LT(e20, elliptic && cs.tol_default < 1e-2 ? 1.6e-2 : cs.tol_default) << what;
    if (!elliptic) {  // first-order convergence or better at every step
      EXPECT_LT(e40, e20) << what;
      EXPECT_LT(e160, 0.6 * e80) << what;
    }
    EXPECT_LT(e80, e40) << what;
    EXPECT_LT(e160, 1.5e-3) << what;
    if (std::getenv("WHEELSET_PRINT_FASTSIM")) std::printf("%s\n", what.c_str());
  }
  }
  EXPECT_EQ(Fastsim().options().strips, 20);
  EXPECT_EQ(Fastsim().options().elements, 20);
}

TEST_F(FastsimTest, FullSlipGivesMuNInTheDirectionOfTheScaledCreepage) {
  for (auto bound : {FastsimBound::parabolic, FastsimBound::elliptic}) {
    const Fastsim law({20, 20, bound});
    const Creepage s{0.3, 0.4, 0};
    const CreepForce F = law.evaluate(s, c);
    EXPECT_TRUE(near_rel(std::hypot(F.Fx, F.Fy), c.mu * c.N, 1e-12));
    // every element saturates in the direction of -(xi/L1, eta/L2)
    const double dx = s.xi / L.L1, dy = s.eta / L.L2;
    EXPECT_TRUE(near_rel(F.Fx / F.Fy, dx / dy, 1e-12));
    EXPECT_LT(F.Fx, 0.0);
    EXPECT_LT(F.Fy, 0.0);
  }
}

TEST_F(FastsimTest, EllipticBoundChangesTheCurveButNotItsLimits) {
  const Fastsim parabolic({20, 20, FastsimBound::parabolic}), elliptic({20, 20, FastsimBound::elliptic});
  const double dxi = small * c.mu * c.N / f.f11;
  EXPECT_DOUBLE_EQ(parabolic.evaluate({dxi, 0, 0}, c).Fx, elliptic.evaluate({dxi, 0, 0}, c).Fx);
  const double xi = 1.0 * c.mu * c.N / f.f11;  // u = 1
  const double Fp = -parabolic.evaluate({xi, 0, 0}, c).Fx, Fe = -elliptic.evaluate({xi, 0, 0}, c).Fx;
  EXPECT_GT(std::abs(Fp - Fe), 0.01 * c.mu * c.N);
}

TEST_F(FastsimTest, AnEvaluationDoesNotAllocate) {
  const Fastsim law({40, 40, FastsimBound::parabolic});
  CreepForce sum;
  test::start_counting_allocations();
  for (int i = 0; i < 100; ++i) {
    const CreepForce F = law.evaluate({1e-3 * i / 100.0, -5e-4, 0.2}, c);
    sum.Fx += F.Fx;
    sum.Fy += F.Fy;
  }
  EXPECT_EQ(test::stop_counting_allocations(), 0);
  EXPECT_LT(sum.Fx, 0.0);  // the loop did run
}

TEST(FastsimOptions, InvalidOptionsAreRejectedWithTheirName) {
  auto message = [](const FastsimOptions& o) {
    try {
      Fastsim law(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({0, 20, FastsimBound::parabolic}), HasSubstr("number of strips must be in [1, 10000], got 0"));
  EXPECT_THAT(message({20, -3, FastsimBound::parabolic}),
              HasSubstr("number of elements per strip must be in [1, 10000], got -3"));
  EXPECT_THAT(message({20, 20000, FastsimBound::parabolic}), HasSubstr("got 20000"));
  EXPECT_THAT(message({20, 20, static_cast<FastsimBound>(7)}), HasSubstr("traction bound must be"));
  EXPECT_EQ(message({1, 1, FastsimBound::elliptic}), "no error");
}

TEST(FastsimOptions, NonPositiveFlexibilitiesAreRejected) {
  const ContactInput c = typical_contact();
  EXPECT_THAT([&] { Fastsim().evaluate_with_flexibilities({1e-3, 0, 0}, c, {1e-14, 0.0, 1e-14}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("flexibilities must be > 0")));
}

}  // namespace
}  // namespace wheelset::contact
