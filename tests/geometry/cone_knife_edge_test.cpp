// Reference problem: a coned wheelset (any taper, with flange) on knife-edge rails, whose rigid contact constraint
// has closed forms (docs/model.md §12.4 and §12.12, with the corrections E1, E4, E5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry_fixtures.hpp"

namespace wheelset::test {
namespace {

using geometry::Side;

struct ConeCase {
  double taper, a, r0;
};

// The knife edge is a half circle of radius 1e-5 m: a cone on it is exactly a cone offset by that radius on a true
// knife edge at the circle centre, i.e. the closed forms hold with r0 -> r0 + R_k / cos(delta0).
double r0_eff(double r0, double taper) { return r0 + 1e-5 * std::sqrt(1 + taper * taper); }

class ConeOnKnifeEdges : public ::testing::TestWithParam<ConeCase> {
 protected:
  static geometry::SearchOptions opts() {
    geometry::SearchOptions o;
    o.y_min = -0.012;
    o.y_max = 0.012;
    o.step = 2e-4;
    return o;
  }
};

TEST_P(ConeOnKnifeEdges, RollSlopeIsLambdaOverAMinusLambdaR0) {
  const auto [lam, a, r0n] = GetParam();
  const double r0 = r0_eff(r0n, lam);
  const geometry::WheelsetTrack t(cone_on_knife_edges(lam, a, r0n));
  const auto table = geometry::build_contact_table(t, opts());
  const double phi1 = lam / (a - lam * r0);  // docs/model.md §12.4: exact to first order
  EXPECT_TRUE(near_rel(table.at(0.0).phi_y, phi1, 1e-6));
  // phi(y) = phi' y to first order: at 1 mm the relative second-order error is O(y/a).
  EXPECT_TRUE(near_rel(table.at(1e-3).phi, phi1 * 1e-3, 2e-3));
  EXPECT_NEAR(table.at(0.0).phi, 0.0, 1e-12);
}

TEST_P(ConeOnKnifeEdges, HeightCurvatureMatchesExactSecondOrder) {
  const auto [lam, a, r0n] = GetParam();
  const double r0 = r0_eff(r0n, lam);
  const geometry::WheelsetTrack t(cone_on_knife_edges(lam, a, r0n));
  const auto table = geometry::build_contact_table(t, opts());
  const double phi1 = lam / (a - lam * r0);
  // docs/model.md §12.4, E4: z''(0) = 2 phi' + phi'^2 (r0 + lambda a) for a cone on knife edges (the
  // 2 lambda / (a - lambda r0) estimate is O(lambda^2) low).
  EXPECT_TRUE(near_rel(table.at(0.0).z_yy, 2 * phi1 + phi1 * phi1 * (r0 + lam * a), 1e-6));
  EXPECT_NEAR(table.at(0.0).z_y, 0.0, 1e-10);
}

TEST_P(ConeOnKnifeEdges, RollingRadiusDifferenceIsTwiceTheContactConicityTimesY) {
  const auto [lam, a, r0n] = GetParam();
  const double r0 = r0_eff(r0n, lam);
  const geometry::WheelsetTrack t(cone_on_knife_edges(lam, a, r0n));
  const auto table = geometry::build_contact_table(t, opts());
  // On knife edges the contact point moves on the wheel by y + r0 phi, so dr/dy = lambda a/(a - lambda r0)
  // (docs/model.md §12.4, E5): Delta r = 2 lambda_c y, lambda_c = lambda (1 + r0 phi'); 2 lambda y to first order.
  const double lam_c = lam * a / (a - lam * r0);
  for (double y : {-5e-3, -1e-3, 2e-3, 8e-3}) {
    EXPECT_TRUE(near_rel(table.delta_r(y), 2 * lam_c * y, 1e-6)) << "y = " << y;
    EXPECT_TRUE(near_rel(table.delta_r(y), 2 * lam * y, 1.01 * lam * r0 / (a - lam * r0))) << "y = " << y;
  }
}

TEST_P(ConeOnKnifeEdges, ContactAngleIsTheConeAngleOnBothWheels) {
  const auto [lam, a, r0] = GetParam();
  const geometry::WheelsetTrack t(cone_on_knife_edges(lam, a, r0));
  const auto table = geometry::build_contact_table(t, opts());
  for (double y : {-4e-3, 0.0, 3e-3}) {
    const auto s = table.at(y);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s.wheel[i].contact[0].delta, std::atan(lam), 1e-9);
      EXPECT_EQ(s.wheel[i].contact[0].zone, geometry::Zone::tread);
      EXPECT_TRUE(s.wheel[i].contact[0].hertzian());  // a knife edge is a very convex rail: B > 0
    }
    // The contact stays on the knife edges: a_i = a -/+ (y + r0 phi) to first order, exactly y_rail = +-a.
    EXPECT_NEAR(s.wheel[0].contact[0].y_rail, a, 2e-5);
    EXPECT_NEAR(s.wheel[1].contact[0].y_rail, -a, 2e-5);
  }
}

TEST_P(ConeOnKnifeEdges, YawCurvatureOfHeightMatchesClosedForm) {
  const auto [lam, a, r0n] = GetParam();
  const double r0 = r0_eff(r0n, lam);
  const geometry::WheelsetTrack t(cone_on_knife_edges(lam, a, r0n));
  const auto table = geometry::build_contact_table(t, opts());
  // docs/model.md §12.4, E1: z_psipsi(0) = -tan(delta0) (a - r0 tan(delta0)).
  const double expected = -lam * (a - r0 * lam);
  EXPECT_TRUE(near_rel(table.at(0.0).z_psipsi, expected, 1e-4));
  // At finite yaw the table's quadratic form reproduces the exact 3-D constraint to O(psi^4).
  const double psi = 0.02;
  const auto exact = geometry::solve_yawed(t, 0.0, psi);
  ASSERT_TRUE(exact.converged);
  const auto s = table.at(0.0, psi);
  EXPECT_NEAR(s.z - table.at(0.0).z, exact.z - table.at(0.0).z, 1e-3 * std::abs(0.5 * expected * psi * psi));
  EXPECT_NEAR(s.z_psi, expected * psi, 1e-4 * std::abs(expected * psi));
  EXPECT_NEAR(table.at(0.0).phi_psipsi, 0.0, 1e-9);  // symmetric set-up
}

INSTANTIATE_TEST_SUITE_P(Tapers, ConeOnKnifeEdges,
                         ::testing::Values(ConeCase{0.05, 0.75, 0.46}, ConeCase{0.025, 0.75, 0.46},
                                           ConeCase{0.1, 0.7175, 0.4572}));

TEST(ConeOnKnifeEdges, ContactLeadMatchesTheExactYawedContact) {
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  const double psi = 0.01;
  const auto st = geometry::solve_yawed(t, 0.0, psi);
  ASSERT_TRUE(st.converged);
  // docs/model.md §12.3: sin(theta) ~ s tan(delta) tan(psi); the exact relation used by contact_lead().
  const double d = std::atan(0.05);
  EXPECT_NEAR(std::sin(st.theta[0]), geometry::ContactTable::contact_lead_sin(d, Side::left, psi, st.phi), 1e-9);
  EXPECT_NEAR(std::sin(st.theta[1]), geometry::ContactTable::contact_lead_sin(d, Side::right, psi, st.phi), 1e-9);
  EXPECT_NEAR(std::sin(st.theta[0]), 0.05 * std::tan(psi), 1e-6);
  EXPECT_NEAR(std::sin(st.theta[1]), -0.05 * std::tan(psi), 1e-6);
}

TEST(ConeOnKnifeEdges, FlangeContactLeadsFarAheadAtTheFlangeAngle) {
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  geometry::SearchOptions o;
  o.y_min = -0.001;
  o.y_max = 0.045;
  o.step = 1e-4;
  const auto table = geometry::build_contact_table(t, o);
  const auto& ev = table.events().side[0];
  // The knife edge runs along the straight 70-degree flank: the maximum contact angle is the flank angle.
  EXPECT_NEAR(ev.max_contact_angle, 70 * std::numbers::pi / 180, 1e-6);
  ASSERT_TRUE(std::isfinite(ev.max_contact_angle_y));
  const double y = ev.max_contact_angle_y + 1e-4;
  const auto c = geometry::solve_contact(t, y, o);
  ASSERT_NEAR(c.wheel[0].contact[0].delta, 70 * std::numbers::pi / 180, 1e-6);
  // The table's yaw model is second order: its error on the yaw-induced changes of roll and rolling radius falls
  // like psi^2 (relative), here from < 3% at 10 mrad to < 0.3% at 2.5 mrad on the flange.
  for (const auto& [psi, rel] : {std::pair{0.01, 0.03}, std::pair{0.0025, 0.003}}) {
    const auto st = geometry::solve_yawed(t, y, psi);
    ASSERT_TRUE(st.converged);
    const auto s = table.at(y, psi);
    EXPECT_NEAR(s.phi, st.phi, rel * std::abs(st.phi - c.phi)) << psi;
    EXPECT_NEAR(s.wheel[0].contact[0].r, st.r[0], rel * std::abs(st.r[0] - c.wheel[0].contact[0].r)) << psi;
  }
  const double psi = 0.01;
  const auto st = geometry::solve_yawed(t, y, psi);
  const auto s = table.at(y, psi);
  const double q_exact = st.r[0] * std::sin(st.theta[0]);
  // The lead relation itself is exact given (delta, psi, phi); with the table's yawed roll and radius:
  EXPECT_NEAR(geometry::ContactTable::contact_lead_sin(s.wheel[0].contact[0].delta, Side::left, psi, st.phi),
              std::sin(st.theta[0]), 1e-9);
  const double q_table = geometry::ContactTable::contact_lead(s.wheel[0].contact[0], Side::left, psi, s.phi);
  EXPECT_NEAR(q_exact, q_table, 1e-3 * std::abs(q_exact));
  EXPECT_GT(q_exact, 0.012);  // docs/model.md §12.3: ~12.6 mm at r = 0.46 m, 70 deg, 10 mrad
}

TEST(ConeOnKnifeEdges, SymmetricSetUpGivesEvenHeightAndOddRoll) {
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  geometry::SearchOptions o;
  o.step = 1e-4;
  const auto table = geometry::build_contact_table(t, o);
  for (double y : {1.234e-3, 5e-3, 2.0e-2}) {
    const auto p = table.at(y), m = table.at(-y);
    EXPECT_NEAR(p.z, m.z, 1e-12);
    EXPECT_NEAR(p.phi, -m.phi, 1e-12);
    EXPECT_NEAR(p.wheel[0].contact[0].r, m.wheel[1].contact[0].r, 1e-12);
  }
  EXPECT_NEAR(table.events().side[0].flange_onset_y, -table.events().side[1].flange_onset_y, 1e-9);
}

TEST(ConeOnKnifeEdges, FlangeOnsetIsWhereTheThroatReachesTheKnifeEdge) {
  // The onset (contact angle 30 deg) lies on the throat: the knife edge touches the wheel where its slope is 30 deg.
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  const auto on = geometry::flange_onset(t, {});
  const auto c = geometry::solve_contact(t, on[0], {});
  EXPECT_NEAR(c.wheel[0].contact[0].delta, 30 * std::numbers::pi / 180, 1e-7);
  // The wheel coordinate of the contact is where the profile slope is tan(30 deg).
  const auto& w = t.input().wheel[0];
  EXPECT_NEAR(std::atan(w.curve().eval(c.wheel[0].contact[0].wheel_local).d1), 30 * std::numbers::pi / 180, 1e-7);
}

}  // namespace
}  // namespace wheelset::test
