// FASTSIM against the FASTSIM results published with the program CONTACT (data/contact/fastsim_contact_reference.txt,
// which gives the exact source and the reason for each tolerance).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "contact_spin_example.hpp"
#include "test_util.hpp"
#include "wheelset/contact/fastsim.hpp"
#include "wheelset/contact/kalker.hpp"

namespace wheelset::contact {

// Test names and messages show the bound by name.
inline void PrintTo(FastsimBound b, std::ostream* os) {
  *os << (b == FastsimBound::parabolic ? "parabolic" : "elliptic");
}

namespace {

using test::near_rel;

struct Reference {
  std::map<std::string, double> fy, mz;  // key "bound/grid"
  double flx[3] = {0, 0, 0};             // [mm^3/N]
};

Reference read_reference() {
  Reference r;
  for (const auto& row : test::read_rows(test::data_path("contact/fastsim_contact_reference.txt"))) {
    if (row[0] == "flex") {
      EXPECT_EQ(row.size(), 4u);
      for (int i = 0; i < 3; ++i) r.flx[i] = std::stod(row[static_cast<std::size_t>(i + 1)]);
    } else {
      EXPECT_EQ(row.size(), 5u);
      const std::string key = row[0] + "/" + row[1] + "/" + row[2];
      r.fy[key] = std::stod(row[3]);
      r.mz[key] = std::stod(row[4]);
    }
  }
  return r;
}

// CONTACT's value extrapolated to zero element size from its 40- and 200-element results (first order).
double extrapolated(const std::map<std::string, double>& m, const std::string& bound) {
  const double v40 = m.at("fastsim/" + bound + "/40"), v200 = m.at("fastsim/" + bound + "/200");
  return v200 + (v200 - v40) / 4.0;
}

TEST(FastsimVsContact, KalkerFlexibilitiesEqualContactsBeforeItsBlending) {
  const Reference ref = read_reference();
  const ContactInput c = test_fixture::contact_spin_example();
  const KalkerCoefficients k = kalker_coefficients(c.a / c.b, c.elastic.nu);
  const Flexibilities L = fastsim_flexibilities(c.a, c.b, c.elastic.G, k);
  // CONTACT's blending towards one flexibility (simpflex), in its units: mm, N, spin in 1/mm.
  const double a = 8.0, b = 4.0, G = 82000.0, N = 82000.0, mu = 0.3;
  const double xi = 0.0, eta = -6.25e-4, phi = 6.25e-4;
  const double l[3] = {L.L1 * 1e9, L.L2 * 1e9, L.L3 * 1e9};  // m/Pa -> mm^3/N
  const double cc = std::sqrt(a * b);
  const double cx = mu * N / (cc * cc * G * k.C11), ce = mu * N / (cc * cc * G * k.C22),
               cp = mu * N / (cc * cc * cc * G * k.C23);
  const double f3 = 8.0 * a / 3.0, f4 = std::numbers::pi * a * a / 4.0, sp = phi * f4 / f3;
  const double Lc = (xi * xi + eta * eta + sp * sp) / (xi * xi / l[0] + eta * eta / l[1] + sp * sp / l[2]);
  const double f = std::sqrt((xi * xi + eta * eta + phi * phi) / (cx * cx + ce * ce + cp * cp));
  const double w = std::min(1.0, f / 3.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(near_rel((1 - w) * l[i] + w * Lc, ref.flx[i], 1.25e-4)) << "L" << i + 1;
  }
}

class FastsimVsContactBound : public ::testing::TestWithParam<FastsimBound> {};

TEST_P(FastsimVsContactBound, ForcesEqualContactsExtrapolatedToZeroElementSize) {
  const Reference ref = read_reference();
  const std::string bound = GetParam() == FastsimBound::parabolic ? "parabolic" : "elliptic";
  const ContactInput c = test_fixture::contact_spin_example();
  const Flexibilities L{ref.flx[0] * 1e-9, ref.flx[1] * 1e-9, ref.flx[2] * 1e-9};  // CONTACT's own
  const Fastsim fastsim({1000, 1000, GetParam()});
  const CreepForce F = fastsim.evaluate_with_flexibilities(test_fixture::contact_spin_creepage, c, L);
  const double fy = F.Fy / (c.mu * c.N), mz = F.Mz * 1e3;  // N m -> N mm
  const double fy_ref = extrapolated(ref.fy, bound), mz_ref = extrapolated(ref.mz, bound);
  EXPECT_TRUE(near_rel(fy, fy_ref, 1.5e-3)) << bound;
  EXPECT_TRUE(near_rel(mz, mz_ref, 1.5e-3)) << bound;
  EXPECT_NEAR(F.Fx, 0.0, 1e-9 * c.mu * c.N);  // no longitudinal creepage, symmetric ellipse
  RecordProperty("Fy_over_muN", std::to_string(fy));
  RecordProperty("Fy_over_muN_contact_extrapolated", std::to_string(fy_ref));
  RecordProperty("Mz_Nmm", std::to_string(mz));
  RecordProperty("Mz_Nmm_contact_extrapolated", std::to_string(mz_ref));
}

INSTANTIATE_TEST_SUITE_P(Bounds, FastsimVsContactBound,
                         ::testing::Values(FastsimBound::parabolic, FastsimBound::elliptic),
                         [](const auto& bound_info) {
                           return bound_info.param == FastsimBound::parabolic ? "parabolic" : "elliptic";
                         });

}  // namespace
}  // namespace wheelset::contact
