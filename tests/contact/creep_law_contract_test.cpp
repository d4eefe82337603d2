// One contract suite over every creep law: zero creepage gives zero force, forces are odd
// in the creepages, |F| <= mu N, the small-creepage slope equals Kalker's linear coefficients, and large
// creepage saturates at mu N. Each law states which linear slopes it reproduces and to what tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/typical_contact.hpp"
#include "test_util.hpp"
#include "wheelset/contact/creep_law.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {
namespace {

using test::near_rel;

struct LawSpec {
  std::string name;
  bool saturates;       // false only for Kalker's linear theory
  double slope_tol;     // relative tolerance on the xi -> Fx and eta -> Fy slopes
  double spin_tol;      // relative tolerance on the spin -> Fy slope; < 0: the law does not claim it
  double mz_tol;        // relative tolerance on the Mz slopes (eta, spin); < 0: not claimed
};

void PrintTo(const LawSpec& s, std::ostream* os) { *os << s.name; }

// The laws and what each claims. Tolerances are those of the method, not of the test:
//  linear, mvj: exact by construction (Kalker's coefficients are the law's slopes).
//  polach: eps and eps_M linearise to f11, f22 and (xi = 0) f23 exactly, deviation O(u^2) = 1e-16; no Mz (= 0).
//  fastsim: midpoint rule across the 20 default strips overestimates by 1/(2*20^2) = 1.25e-3 (xi, eta); spin adds
//           the midpoint rule along the strips (measured 1.51e-3); the three-flexibility theory's Mz slopes are
//           not Kalker's f23, f33 (-24 %, -17.5 % here; checked against their own formulas in fastsim_test).
const std::vector<LawSpec>& specs() {
  static const std::vector<LawSpec> s = {
      {"linear", false, 1e-9, 1e-9, 1e-9},
      {"mvj", true, 1e-6, 1e-6, 1e-6},
      {"polach", true, 1e-9, 1e-9, -1},
      {"fastsim", true, 1.3e-3, 1.6e-3, -1},
  };
  return s;
}

using test_fixture::typical_contact;

class CreepLawContract : public ::testing::TestWithParam<LawSpec> {
 protected:
  std::unique_ptr<CreepLaw> law = make_creep_law(GetParam().name);
  ContactInput c = typical_contact();
  CreepStiffness f = creep_stiffness(c.a, c.b, c.elastic.G, kalker_coefficients(c.a / c.b, c.elastic.nu));
};

TEST_P(CreepLawContract, ZeroCreepageGivesZeroForce) {
  const CreepForce F = law->evaluate({0, 0, 0}, c);
  EXPECT_EQ(F.Fx, 0.0);
  EXPECT_EQ(F.Fy, 0.0);
  EXPECT_EQ(F.Mz, 0.0);
}

TEST_P(CreepLawContract, ZeroNormalLoadGivesZeroForce) {
  ContactInput z = c;
  z.N = 0;
  const CreepForce F = law->evaluate({0.01, -0.003, 0.2}, z);
  EXPECT_EQ(F.Fx, 0.0);
  EXPECT_EQ(F.Fy, 0.0);
  EXPECT_EQ(F.Mz, 0.0);
}

TEST_P(CreepLawContract, ForcesAreOddInTheCreepages) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) {
    const Creepage s{0.01 * u(rng), 0.01 * u(rng), 1.0 * u(rng)};
    const CreepForce p = law->evaluate(s, c), m = law->evaluate({-s.xi, -s.eta, -s.phi}, c);
    const double scale = c.mu * c.N;
    EXPECT_NEAR(p.Fx, -m.Fx, 1e-9 * scale);
    EXPECT_NEAR(p.Fy, -m.Fy, 1e-9 * scale);
    EXPECT_NEAR(p.Mz, -m.Mz, 1e-9 * scale * c.a);
  }
}

TEST_P(CreepLawContract, ResultantNeverExceedsMuN) {
  if (!GetParam().saturates) {
    // Kalker's linear theory has no friction limit: it must stay linear far beyond mu N.
    const CreepForce F = law->evaluate({0.5, 0, 0}, c);
    EXPECT_DOUBLE_EQ(F.Fx, -f.f11 * 0.5);
    EXPECT_GT(std::abs(F.Fx), 10 * c.mu * c.N);
    return;
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const double mag = std::pow(10.0, -4 + 4 * (u(rng) + 1) / 2);  // 1e-4 .. 1
    const Creepage s{mag * u(rng), mag * u(rng), 20 * mag * u(rng)};
    const CreepForce F = law->evaluate(s, c);
    EXPECT_LE(std::hypot(F.Fx, F.Fy), c.mu * c.N * (1 + 1e-9)) << s.xi << " " << s.eta << " " << s.phi;
  }
}

TEST_P(CreepLawContract, LargeCreepageSaturatesAtMuN) {
  if (!GetParam().saturates) {
    const CreepForce F = law->evaluate({0, -0.5, 0.0}, c);
    EXPECT_DOUBLE_EQ(F.Fy, f.f22 * 0.5);
    return;
  }
  for (const Creepage s : {Creepage{0.5, 0, 0}, Creepage{0, -0.5, 0}, Creepage{0.3, 0.4, 0}}) {
    const CreepForce F = law->evaluate(s, c);
    EXPECT_TRUE(near_rel(std::hypot(F.Fx, F.Fy), c.mu * c.N, 1e-3)) << s.xi << " " << s.eta;
    // The force opposes the slip.
    EXPECT_LE(F.Fx * s.xi, 0.0);
    EXPECT_LE(F.Fy * s.eta, 0.0);
  }
}

TEST_P(CreepLawContract, SmallCreepageSlopeEqualsKalkersCoefficients) {
  const LawSpec& spec = GetParam();
  // A creepage far below saturation, u = f11 xi / (mu N) = 1e-8 (MVJ's own deviation from linear is u/3).
  const double dxi = 1e-8 * c.mu * c.N / f.f11;
  const double deta = 1e-8 * c.mu * c.N / f.f22;
  const double dphi = 1e-8 * c.mu * c.N / f.f23;
  const CreepForce Fx = law->evaluate({dxi, 0, 0}, c);
  const CreepForce Fy = law->evaluate({0, deta, 0}, c);
  EXPECT_TRUE(near_rel(-Fx.Fx / dxi, f.f11, spec.slope_tol));
  EXPECT_TRUE(near_rel(-Fy.Fy / deta, f.f22, spec.slope_tol));
  if (spec.spin_tol >= 0) {
    const CreepForce Fs = law->evaluate({0, 0, dphi}, c);
    EXPECT_TRUE(near_rel(-Fs.Fy / dphi, f.f23, spec.spin_tol));
    if (spec.mz_tol >= 0) {
      EXPECT_TRUE(near_rel(-Fs.Mz / dphi, f.f33, spec.mz_tol));
    }
  }
  if (spec.mz_tol >= 0) {
    EXPECT_TRUE(near_rel(Fy.Mz / deta, f.f23, spec.mz_tol));
  }
}

INSTANTIATE_TEST_SUITE_P(AllLaws, CreepLawContract, ::testing::ValuesIn(specs()),
                         [](const auto& law_info) { return law_info.param.name; });

TEST(CreepLawFactory, EveryNamedLawIsCoveredByTheContract) {
  for (const auto& n : creep_law_names()) {
    bool found = false;
    for (const auto& s : specs()) found |= s.name == n;
    EXPECT_TRUE(found) << "law " << n << " has no contract spec";
    EXPECT_EQ(make_creep_law(n)->name(), n);
  }
  EXPECT_THROW(make_creep_law("magic"), InputError);
}

TEST(MVJ, FollowsTheVermeulenJohnsonCubicBelowSaturation) {
  // u = F_lin/(mu N) = 1.5 gives |F| = mu N (1.5 - 0.75 + 0.125) = 0.875 mu N.
  ContactInput c = typical_contact();
  const CreepStiffness f = creep_stiffness(c.a, c.b, c.elastic.G, kalker_coefficients(c.a / c.b, c.elastic.nu));
  const double xi = 1.5 * c.mu * c.N / f.f11;
  const CreepForce F = ModifiedVermeulenJohnson().evaluate({xi, 0, 0}, c);
  EXPECT_TRUE(near_rel(-F.Fx, 0.875 * c.mu * c.N, 1e-12));
  EXPECT_EQ(F.Fy, 0.0);
}

}  // namespace
}  // namespace wheelset::contact
