// Reference problem: a circular (laterally concave) wheel profile on a circular rail head. Internal tangency keeps
// the two circle centres R_w - R_r apart, so the rigid constraint is a pair of distance equations, solved here
// independently of the contact search. Also: the one-wheel-one-rail tables for flexible rails against the rigid
// table.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "geometry_fixtures.hpp"
#include "wheelset/geometry/side_table.hpp"

namespace wheelset::test {
namespace {

using geometry::Side;

struct CircularCase {
  double Rw, Rr, delta0;
};

class CircularWheelOnCircularRail : public ::testing::TestWithParam<CircularCase> {};

TEST_P(CircularWheelOnCircularRail, MatchesTheCentreDistanceClosedForm) {
  const double Rw = GetParam().Rw, Rr = GetParam().Rr, d0 = GetParam().delta0;  // (clang 14 cannot capture bindings)
  const double a = 0.75, r0 = 0.46;
  geometry::SetupInput in;
  for (int i = 0; i < 2; ++i) {
    in.wheel[i] = profile::circular_wheel(Rw, d0, -0.030, 0.030);
    in.rail[i] = profile::circular_rail(Rr, 0.030);
  }
  in.r0 = {r0, r0};
  in.flange_back_spacing = 2 * (a - 0.030);  // taping line at +-a
  in.inclination = 0;
  in.placement.mode = geometry::RailPlacement::Mode::origin;
  in.placement.origin_y = a + Rr * std::sin(d0);  // the rail point of slope tan(d0) under the taping line
  const geometry::WheelsetTrack t(in);
  geometry::SearchOptions o;
  o.y_min = -0.008;
  o.y_max = 0.008;
  o.step = 2e-4;
  o.yaw_terms = false;
  const auto table = geometry::build_contact_table(t, o);

  // Closed form. Wheel circle centre in wheelset axes (Y axial, Z up from the axle): (+-Yc, Zc); rail circle centre
  // in track axes: (+-u0, -Rr). Constraint |P_wheel_centre(y, h, phi) - C_rail| = Rw - Rr on both sides.
  const double Yc = a + Rw * std::sin(d0), Zc = -(r0 + Rw * std::cos(d0));
  const double u0 = in.placement.origin_y;
  auto centres = [&](double y, double h, double phi, int i) {
    const double s = i == 0 ? 1.0 : -1.0;
    const double Y = s * Yc;
    return Eigen::Vector2d(y + Y * std::cos(phi) - Zc * std::sin(phi), h + Y * std::sin(phi) + Zc * std::cos(phi));
  };
  auto residual = [&](double y, const Eigen::Vector2d& q) {
    Eigen::Vector2d f;
    for (int i = 0; i < 2; ++i) {
      const double s = i == 0 ? 1.0 : -1.0;
      f[i] = (centres(y, q[0], q[1], i) - Eigen::Vector2d(s * u0, -Rr)).norm() - (Rw - Rr);
    }
    return f;
  };
  for (double y : {-6.1e-3, -2.5e-3, 0.0, 1.3e-3, 4.7e-3}) {
    Eigen::Vector2d q(r0, 0.0);
    for (int it = 0; it < 30; ++it) {
      const Eigen::Vector2d f = residual(y, q);
      Eigen::Matrix2d J;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d dq = q;
        dq[j] += 1e-7;
        J.col(j) = (residual(y, dq) - f) / 1e-7;
      }
      q -= J.lu().solve(f);
    }
    const auto s = table.at(y);
    EXPECT_NEAR(s.z, q[0] - r0, 2e-9) << "y = " << y;
    EXPECT_NEAR(s.phi, q[1], 5e-9) << "y = " << y;
    // Contact point on the line of centres: rolling radius and contact angle relative to the axle.
    for (int i = 0; i < 2; ++i) {
      const double sg = i == 0 ? 1.0 : -1.0;
      const Eigen::Vector2d cw = centres(y, q[0], q[1], i), cr(sg * u0, -Rr);
      const Eigen::Vector2d u = (cr - cw).normalized();
      const Eigen::Vector2d Q = cw + Rw * u;
      const Eigen::Vector2d e2(std::cos(q[1]), std::sin(q[1])), e3(-std::sin(q[1]), std::cos(q[1]));
      const double r = -(Q - Eigen::Vector2d(y, q[0])).dot(e3);
      const double delta = std::atan2(-sg * u.dot(e2), u.dot(e3));
      EXPECT_NEAR(s.wheel[i].contact[0].r, r, 2e-9) << "y = " << y << " wheel " << i;
      EXPECT_NEAR(s.wheel[i].contact[0].delta, delta, 2e-6) << "y = " << y << " wheel " << i;
      EXPECT_NEAR(s.wheel[i].contact[0].k_wheel, -1 / Rw, 1e-6);
      EXPECT_NEAR(s.wheel[i].contact[0].k_rail, 1 / Rr, 1e-6);
      EXPECT_NEAR(s.wheel[i].contact[0].B, 0.5 * (1 / Rr - 1 / Rw), 1e-6);
    }
  }
  // Linear theory (Wickens): the effective conicity of circular profiles, dr/dy ~ Rw sin(d0)/(Rw - Rr) for small
  // angles and a >> the radii, neglecting roll: a loose check of the first-order trend only.
  const double lam_e = Rw * std::sin(d0) / (Rw - Rr);
  EXPECT_NEAR(table.delta_r(1e-4) / 2e-4, lam_e, 0.1 * lam_e);
}

INSTANTIATE_TEST_SUITE_P(Radii, CircularWheelOnCircularRail,
                         ::testing::Values(CircularCase{0.5, 0.3, 0.05}, CircularCase{0.35, 0.254, 0.04},
                                           CircularCase{1.0, 0.3, 0.025}));

TEST(SideTables, FlexibleCombinationReproducesTheRigidTable) {
  const geometry::WheelsetTrack t(s1002_on_uic60());
  geometry::SearchOptions o;
  o.y_min = -0.012;
  o.y_max = 0.012;
  o.yaw_terms = false;
  const auto rigid = geometry::build_contact_table(t, o);
  o.y_min = -0.02;  // room for the roll shift r phi of the contact regions
  o.y_max = 0.02;
  const auto L = geometry::build_side_table(t, Side::left, o), R = geometry::build_side_table(t, Side::right, o);
  for (double y : {-0.0041, -0.0012, 0.0, 0.0023, 0.0044, 0.0090}) {
    const auto f = geometry::solve_flexible(L, R, y, y, t.r0_mean());
    ASSERT_TRUE(f.converged) << y;
    const auto s = rigid.at(y);
    // Option (b) with the roll shift is a first-order model: a few per cent of the roll-induced changes.
    const double z0 = rigid.at(0.0).z;
    EXPECT_NEAR(f.z, s.z, 1e-8 + 0.05 * std::abs(s.z - z0)) << y;
    EXPECT_NEAR(f.phi, s.phi, 1e-7 + 0.05 * std::abs(s.phi)) << y;
    EXPECT_NEAR(f.contact[0].r - f.contact[1].r, s.wheel[0].contact[0].r - s.wheel[1].contact[0].r,
                2e-6 + 0.02 * std::abs(s.wheel[0].contact[0].r - s.wheel[1].contact[0].r))
        << y;
  }
  // Partial derivatives: the sum over both rails is the total y-derivative of the rigid table.
  const double y = 0.0023;
  const auto f = geometry::solve_flexible(L, R, y, y, t.r0_mean());
  const auto s = rigid.at(y);
  EXPECT_NEAR(f.phi_u[0] + f.phi_u[1], s.phi_y, 0.03 * std::abs(s.phi_y));
  EXPECT_NEAR(f.z_u[0] + f.z_u[1], s.z_y, 1e-5 + 0.03 * std::abs(s.z_y));
  // And against finite differences of the flexible solution itself.
  const double h = 1e-6;
  const auto fp = geometry::solve_flexible(L, R, y + h, y, t.r0_mean()), fm = geometry::solve_flexible(L, R, y - h, y, t.r0_mean());
  // (the partials hold r_i, a_i at their solution values: a relative error of order phi dr/du)
  EXPECT_NEAR(f.phi_u[0], (fp.phi - fm.phi) / (2 * h), 1e-2 * std::abs(f.phi_u[0]) + 1e-7);
  EXPECT_NEAR(f.z_u[0], (fp.z - fm.z) / (2 * h), 1e-2 * std::abs(f.z_u[0]) + 1e-7);
}

TEST(SideTables, ConeOnKnifeEdgeRollIsExactToFirstOrder) {
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  geometry::SearchOptions o;
  o.y_min = -0.01;
  o.y_max = 0.01;
  o.yaw_terms = false;
  const auto L = geometry::build_side_table(t, Side::left, o), R = geometry::build_side_table(t, Side::right, o);
  const auto f = geometry::solve_flexible(L, R, 0.0, 0.0, 0.46);
  ASSERT_TRUE(f.converged);
  EXPECT_TRUE(near_rel(f.phi_u[0] + f.phi_u[1], 0.05 / (0.75 - 0.05 * 0.46), 1e-6));
}

}  // namespace
}  // namespace wheelset::test
