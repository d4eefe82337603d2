// What output times cost the integrator (nothing: its dense output needs no evaluation), that a reset starts the
// system afresh, and that a restart continues with the last step.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wheelset/solve/integrator.hpp"

namespace wheelset::solve {
namespace {

// x'' = -w^2 x, counting the evaluations of f and remembering the last point.
struct CountingOscillator : OdeSystem {
  double w = 2.0;
  long calls = 0;
  double last_t = 0;
  std::vector<double> last_x;
  int size() const override { return 2; }
  bool rhs(double t, const double* x, double* d) override {
    ++calls;
    last_t = t;
    last_x.assign(x, x + 2);
    d[0] = x[1];
    d[1] = -w * w * x[0];
    return true;
  }
};

TEST(IntegratorReuse, OutputTimesCostNoEvaluation) {
  // Steps of about 0.1 s, outputs every 0.001 s: the cubic Hermite dense output uses the states and derivatives at
  // the step's ends only, so the system sees the method's stages and nothing else (RKF45: 6 per step; measured 254
  // evaluations in 42 steps). ARKODE's default degree 4 for this method evaluates once more per step with output.
  CountingOscillator sys;
  IntegratorOptions opt;
  opt.rtol = 1e-6;
  opt.atol = {1e-9, 1e-9};
  Integrator in(sys, opt, 0.0, {1.0, 0.0});
  std::vector<double> x;
  for (int k = 1; k <= 2000; ++k) {
    const double tout = 1e-3 * k;
    ASSERT_EQ(in.advance(tout, x).status, AdvanceStatus::reached);
    ASSERT_NEAR(x[0], std::cos(2 * tout), 1e-5) << tout;
  }
  const IntegratorCounts c = in.counts();
  EXPECT_LT(c.steps, 100);
  EXPECT_EQ(sys.calls, c.rhs_evaluations);
  EXPECT_LE(sys.calls, 6 * (c.steps + c.failed_steps) + 6);
}

TEST(IntegratorReuse, AResetForgetsTheLastRightHandSide) {
  // After a reset the system may be another (a contact switch): the integration goes on with it from the reset state.
  CountingOscillator sys;
  Integrator in(sys, {}, 0.0, {1.0, 0.0});
  std::vector<double> x;
  ASSERT_EQ(in.advance(0.5, x).status, AdvanceStatus::reached);
  const double t = sys.last_t;
  const std::vector<double> x_last = sys.last_x;
  in.reset(t, x_last);
  sys.w = 20.0;  // the changed system
  ASSERT_EQ(in.advance(t + 0.1, x).status, AdvanceStatus::reached);
  // The continuation is that of the new system from (t, x_last) (with the old f at its start it is far off).
  const double w = 20.0, c = x_last[0], s = x_last[1] / w;
  EXPECT_NEAR(x[0], c * std::cos(w * 0.1) + s * std::sin(w * 0.1), 1e-5);
}

TEST(IntegratorReuse, ARestartContinuesWithTheLastStepInsteadOfStartingSmall) {
  // The same problem from the same state: restarted by reset() after 2 s of integration it needs clearly fewer
  // evaluations to reach t + 0.2 s than a fresh integrator, whose estimated first step (at a tight tolerance) is
  // far below the steps the method takes and grows over several steps (measured: 86 and 118 evaluations).
  CountingOscillator restarted_sys, fresh_sys;
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = {1e-12, 1e-12};
  Integrator restarted(restarted_sys, opt, 0.0, {1.0, 0.0});
  std::vector<double> x;
  ASSERT_EQ(restarted.advance(2.0, x).status, AdvanceStatus::reached);
  restarted.reset(2.0, x);
  const long before = restarted_sys.calls;
  std::vector<double> x_restarted, x_fresh;
  ASSERT_EQ(restarted.advance(2.2, x_restarted).status, AdvanceStatus::reached);
  Integrator fresh(fresh_sys, opt, 2.0, x);
  ASSERT_EQ(fresh.advance(2.2, x_fresh).status, AdvanceStatus::reached);
  EXPECT_LT(static_cast<double>(restarted_sys.calls - before), 0.85 * static_cast<double>(fresh_sys.calls));
  EXPECT_NEAR(x_restarted[0], std::cos(4.4), 1e-8);
  EXPECT_NEAR(x_fresh[0], std::cos(4.4), 1e-8);
}

}  // namespace
}  // namespace wheelset::solve
