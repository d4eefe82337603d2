// The unilateral impact (dynamics/impact.hpp, docs/model.md §5.6) against hand-checkable cases and a direct
// solution, and its energy balance.
#include "wheelset/dynamics/impact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace wheelset::dynamics {
namespace {

TEST(UnilateralImpact, APointMassOnAPlaneStopsOrRebounds) {
  // Q = (x, z), m = 2 kg, falling at 2 m/s while sliding at 1 m/s onto the plane z = 0 (normal +z).
  const Eigen::MatrixXd M = 2 * Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd W = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  const Eigen::VectorXd v = (Eigen::VectorXd(2) << 1, -2).finished();
  const ImpactSolution plastic = unilateral_impact(M, W, v);
  ASSERT_TRUE(plastic.solved);
  EXPECT_NEAR(plastic.impulse(0), 4.0, 1e-12);  // m * 2 m/s
  EXPECT_NEAR(plastic.velocity(0), 1.0, 1e-12);
  EXPECT_NEAR(plastic.velocity(1), 0.0, 1e-12);
  EXPECT_NEAR(plastic.energy_lost, 0.5 * 2 * 4, 1e-12);
  const ImpactSolution bounce = unilateral_impact(M, W, v, 0.5);
  EXPECT_NEAR(bounce.impulse(0), 6.0, 1e-12);  // m * (2 + 0.5 * 2)
  EXPECT_NEAR(bounce.velocity(1), 1.0, 1e-12);
  // Moving away from the plane: no impulse.
  const ImpactSolution away = unilateral_impact(M, W, (Eigen::VectorXd(2) << 1, 0.5).finished());
  EXPECT_EQ(away.active, 0u);
  EXPECT_EQ(away.impulse(0), 0.0);
}

// A planar wheelset, Q = (y, z, phi) about its centre of gravity (mass 1751 kg, roll inertia I), three contacts:
// 0 the tread of the right wheel (y = -0.75 m, 0.42 m below the centre, normal up), 1 its flange (0.02 m inboard,
// 0.03 m lower, normal inclined by delta towards +y), 2 the tread of the left wheel (y = +0.75 m). The wheelset moves
// towards the right rail at 0.1 m/s and downwards at vz.
struct Bar {
  Eigen::MatrixXd M, W;
  Eigen::VectorXd v;
};
Bar bar(double I, double delta, double vz) {
  auto dir = [](double ry, double rz, double ny, double nz) {
    return Eigen::Vector3d(ny, nz, ry * nz - rz * ny);  // force and moment about the x axis of a unit normal
  };
  Bar b;
  b.M = Eigen::Vector3d(1751, 1751, I).asDiagonal();
  b.W.resize(3, 3);
  b.W.col(0) = dir(-0.75, -0.42, 0, 1);
  b.W.col(1) = dir(-0.73, -0.45, std::sin(delta), std::cos(delta));
  b.W.col(2) = dir(0.75, -0.42, 0, 1);
  b.v = Eigen::Vector3d(-0.1, vz, 0);
  return b;
}

// The impulses of the contacts in `set` from their own equations (v+ = 0 there), the others zero.
Eigen::VectorXd direct(const Bar& b, std::vector<int> set) {
  const Eigen::MatrixXd A = b.W.transpose() * b.M.inverse() * b.W;
  const Eigen::VectorXd v0 = b.W.transpose() * b.v;
  const auto n = static_cast<int>(set.size());
  Eigen::MatrixXd As(n, n);
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) {
    r(i) = -v0(set[i]);
    for (int j = 0; j < n; ++j) As(i, j) = A(set[i], set[j]);
  }
  const Eigen::VectorXd Ps = As.lu().solve(r);
  Eigen::VectorXd P = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < n; ++i) P(set[i]) = Ps(i);
  return P;
}

void expect_outcome(const Bar& b, unsigned active, std::vector<int> set) {
  const ImpactSolution s = unilateral_impact(b.M, b.W, b.v);
  ASSERT_TRUE(s.solved);
  EXPECT_EQ(s.active, active);
  const Eigen::VectorXd P = direct(b, set);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(s.impulse(c), P(c), 1e-9 * P.cwiseAbs().maxCoeff()) << "contact " << c;
    EXPECT_GE(s.impulse(c), 0.0);
    EXPECT_GE(s.normal_after(c), -1e-12);
  }
  EXPECT_GE(s.energy_lost, 0.0);
}

TEST(UnilateralImpact, AFlangeStrikeWithEveryImpulseCompressiveLocksAllThreeContacts) {
  const Bar b = bar(761, 1.2, -0.2);  // falling onto both rails while striking the flange
  expect_outcome(b, 0b111, {0, 1, 2});
}

TEST(UnilateralImpact, AFlangeStrikeWhereTheTreadMustSeparate) {
  const Bar b = bar(761, 0.5, -0.05);  // a shallow flange: it lifts the wheel off its tread
  expect_outcome(b, 0b110, {1, 2});
  // The all-contacts solution would need the tread to pull.
  EXPECT_LT(direct(b, {0, 1, 2})(0), 0.0);
}

TEST(UnilateralImpact, AFlangeStrikeWhereTheOtherWheelLifts) {
  const Bar b = bar(761, 1.4, 0.0);  // a steep flange: the strike rolls the wheelset off the other rail
  expect_outcome(b, 0b011, {0, 1});
  EXPECT_LT(direct(b, {0, 1, 2})(2), 0.0);
}

TEST(UnilateralImpact, APlasticImpactNeverCreatesEnergy) {
  // Random masses, contact directions and velocities (fixed seed): every plastic impact is solved and dissipates.
  // (With e > 0, Newton's law at several contacts can create energy in some configurations: not asserted.)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const int nq = 3 + trial % 3, n = 1 + trial % 3;
    Eigen::MatrixXd L = Eigen::MatrixXd::NullaryExpr(nq, nq, [&] { return u(rng); });
    const Eigen::MatrixXd M = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(nq, nq);
    const Eigen::MatrixXd W = Eigen::MatrixXd::NullaryExpr(nq, n, [&] { return u(rng); });
    const Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(nq, [&] { return u(rng); });
    const ImpactSolution s = unilateral_impact(M, W, v);
    ASSERT_TRUE(s.solved) << "trial " << trial;
    EXPECT_GE(s.energy_lost, -1e-12 * v.dot(M * v)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace wheelset::dynamics
