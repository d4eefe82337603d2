// The constraint of flexible rails built from the rigid constraint of each side (combine_sides, docs/model.md
// §12.5 option (b)) against the exact constraint of a cone on two independently displaced knife edges, and on the
// paper's contact table where one wheel's sample crosses the other wheel's contact jump.
#include <gtest/gtest.h>

#include <cmath>
#include <array>

#include "dynamics/cone_knife_edge.hpp"
#include "wheelset/dynamics/geometry_source.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::dynamics {
namespace {

constexpr double lambda = 0.05, r0 = 0.42, a0 = 0.75;

TEST(CombineSides, EqualDisplacementsGiveTheRigidConstraint) {
  const test::ConeOnKnifeEdges cone(lambda, r0, a0);
  ConstraintGeometry g;
  cone.at(0.004, 0.003, g);
  const RelativeConstraint r = combine_sides(g, g);  // exact at u_L = u_R
  EXPECT_NEAR(r.z, g.z, 1e-15);
  EXPECT_NEAR(r.phi, g.phi, 1e-15);
  EXPECT_NEAR(r.z_q[0] + r.z_q[1], g.z_y, 1e-14);
  EXPECT_NEAR(r.phi_q[0] + r.phi_q[1], g.phi_y, 1e-14);
  EXPECT_NEAR(r.z_qq[0][0] + 2 * r.z_qq[0][1] + r.z_qq[1][1], g.z_yy, 1e-12);
  EXPECT_NEAR(r.phi_qq[0][2] + r.phi_qq[1][2], g.phi_ypsi, 1e-12);
  EXPECT_NEAR(r.z_qq[2][2], g.z_psipsi, 1e-12);
}

TEST(CombineSides, UnequalDisplacementsMatchTheExactConstraint) {
  const test::ConeOnKnifeEdges cone(lambda, r0, a0);
  for (const auto& [uL, uR, psi] : {std::array{0.003, 0.002, 0.0}, std::array{0.006, 0.0045, 0.003},
                                    std::array{-0.002, -0.004, -0.002}}) {
    RelativeConstraint exact, approx;
    cone.at_relative(uL, uR, psi, exact);
    cone.GeometrySource::at_relative(uL, uR, psi, approx);
    // The per-side construction is first order in the roll coupling; with each sample's own contact distance a_i
    // it agrees closely (measured: z 2e-5, phi 4e-5, z_q 3e-5, phi_q 2.3e-4, the rigid sum of the Hessian 5e-5; with a
    // fixed a these were 0.13 %, 0.27 % and 0.8 %, and the split of the Hessian between u_L and u_R was lost). The
    // split is now reproduced to 1.3 % (the exact cone has z_LL ~ z_LR ~ z_RR).
    EXPECT_NEAR(approx.z, exact.z, 1e-4 * std::abs(exact.z));
    EXPECT_NEAR(approx.phi, exact.phi, 1e-4 * std::abs(exact.phi));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(approx.z_q[i], exact.z_q[i], 1e-4 * std::abs(exact.z_q[i])) << i;
      EXPECT_NEAR(approx.phi_q[i], exact.phi_q[i], 5e-4 * std::abs(exact.phi_q[i])) << i;
    }
    auto rigid_sum = [](const double h[3][3]) { return h[0][0] + 2 * h[0][1] + h[1][1]; };
    EXPECT_NEAR(rigid_sum(approx.z_qq), rigid_sum(exact.z_qq), 2e-4 * rigid_sum(exact.z_qq));
    for (int i = 0; i < 2; ++i)
      for (int j = i; j < 2; ++j) EXPECT_NEAR(approx.z_qq[i][j], exact.z_qq[i][j], 2e-2 * exact.z_qq[i][j]) << i << j;
    // The rolling shift moves each side's sample off u_i.
    EXPECT_GT(std::abs(approx.sample_y[0] - uL), 1e-7);
  }
}

TEST(AtRelative, IsSmoothWhereASampleCrossesTheOtherWheelsJump) {
  // The paper's AAR 1:20 / 136RE table, the right wheel's flange jump at y = -8 mm. The left rail has moved less
  // than the right one, so the left wheel's sample reaches -8 mm while the right wheel is still on its tread (a
  // state of the flexible-rail run of cg_load at 30 m/s, at yaw -1.6 mrad). On the rigid table the right wheel is
  // on its flange beyond -8 mm, and with yaw the table's yaw terms step there: the left wheel must see neither.
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  const GeometrySource& geo = *c.geometry;
  const double jump = geo.limits().flange_onset_right, uR = jump + 5.1e-5, psi = -1.6e-3, du = 2e-7;
  ASSERT_NEAR(jump, -0.008, 1e-4);
  RelativeConstraint prev;
  geo.at_relative(jump + 2e-5, uR, psi, prev);
  bool crossed = false;
  for (double uL = jump + 2e-5 - du; uL > jump - 2e-5; uL -= du) {
    RelativeConstraint g;
    geo.at_relative(uL, uR, psi, g);
    ASSERT_TRUE(g.converged) << uL;
    crossed |= g.sample_y[0] < jump;
    EXPECT_FALSE(g.wheel[1].flange);
    // The left wheel's own tread geometry: a curvature of order 1/m, no spike.
    EXPECT_LT(std::abs(g.z_qq[0][0]), 50.0) << uL;
    EXPECT_LT(std::abs(g.phi_qq[0][0]), 50.0) << uL;
    // Continuous, with the gradient of the function it evaluates (trapezoidal rule over the step).
    EXPECT_NEAR(g.z - prev.z, -0.5 * (g.z_q[0] + prev.z_q[0]) * du, 1e-6 * std::abs(g.z_q[0]) * du + 1e-14) << uL;
    EXPECT_NEAR(g.phi - prev.phi, -0.5 * (g.phi_q[0] + prev.phi_q[0]) * du, 1e-5 * std::abs(g.phi_q[0]) * du + 1e-14)
        << uL;
    prev = g;
  }
  EXPECT_TRUE(crossed);
}

}  // namespace
}  // namespace wheelset::dynamics
