// The normal-force iteration's memory (NormalForceMemory): carried from one evaluation to the next it changes the
// starting guess only, so the derivatives are those of evaluations from scratch (to the iteration's tolerance),
// with fewer iterations; extrapolating the normal forces in time saves more of them.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "dynamics/cone_knife_edge.hpp"
#include "wheelset/dynamics/model.hpp"

namespace wheelset::dynamics {
namespace {

struct Point {
  double t;
  double x[5];
};

// A hunting-like motion at 3 Hz visited as an integration does: the stages of a Fehlberg step (times t + c h,
// c = 0, 1/4, 3/8, 12/13, 1, 1/2) one step after the other.
std::vector<Point> stage_points() {
  const double w = 2 * std::numbers::pi * 3, h = 4e-3;
  std::vector<Point> pts;
  for (int k = 0; k < 50; ++k)
    for (double c : {0.0, 0.25, 0.375, 12.0 / 13.0, 1.0, 0.5}) {
      const double t = (k + c) * h;
      pts.push_back({t, {4e-3 * std::sin(w * t), 4e-3 * w * std::cos(w * t), 2e-3 * std::cos(w * t),
                         -2e-3 * w * std::sin(w * t), 0.01 * std::sin(w * t)}});
    }
  return pts;
}

TEST(NormalForceMemory, ChangesTheIterationsNotTheResult) {
  ModelConfig cfg;  // Haque et al. Table 1, MVJ
  cfg.speed = 30;
  const WheelsetModel m(cfg, std::make_shared<test::ConeOnKnifeEdges>(0.05, 0.42, 0.75));
  NormalForceMemory carried, carried_plain;
  long it_carried = 0, it_plain = 0, it_cold = 0;
  for (const Point& p : stage_points()) {
    double dx_carried[5], dx_plain[5], dx_cold[5];
    Evaluation e;
    ASSERT_TRUE(m.evaluate(p.t, p.x, dx_carried, e, carried));
    it_carried += e.iterations;
    carried_plain.extrapolate = false;  // the previous normal forces as they are
    ASSERT_TRUE(m.evaluate(p.t, p.x, dx_plain, e, carried_plain));
    it_plain += e.iterations;
    double N[3] = {0.5 * m.axle_load(), 0.5 * m.axle_load(), 0};
    ASSERT_TRUE(m.evaluate(p.t, p.x, dx_cold, e, N));
    it_cold += e.iterations;
    for (int i = 0; i < 5; ++i) {
      const double scale = std::abs(dx_cold[i]) + 1e-6;
      EXPECT_NEAR(dx_carried[i], dx_cold[i], 1e-6 * scale) << p.t << " " << i;
      EXPECT_NEAR(dx_plain[i], dx_cold[i], 1e-6 * scale) << p.t << " " << i;
    }
  }
  EXPECT_LT(it_plain, it_cold) << it_cold << " " << it_plain;
  EXPECT_LT(it_carried, it_plain) << it_cold << " " << it_plain << " " << it_carried;
}

}  // namespace
}  // namespace wheelset::dynamics
