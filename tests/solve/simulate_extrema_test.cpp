// What a run's summary reports holds whatever the output interval, a normal force left negative by a contact change
// is a wheel lift at once, and a monitor stops a run (issue 11).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"

namespace wheelset::solve {
namespace {

SimulationResult run(const std::string& file, std::vector<std::string> set, std::vector<Sample>* samples = nullptr,
                     const Monitor& monitor = {}) {
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR + file, set);
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  return simulate(m, c.initial, c.simulation, [&](const Sample& s) { if (samples) samples->push_back(s); }, monitor);
}

// The extrema come from every accepted step (its end and midpoint) and every event, so a coarse output interval
// does not lose them. The runs differ through the output evaluations' effect on the normal-force iteration's
// starting guesses, and so on the steps, i.e. within the integration tolerance (the paper's run: measured 2e-6
// (L/V), 1e-9 (y), 2e-7 (N) relative).
void expect_extrema_independent_of_output(const std::string& file, std::vector<std::string> set,
                                          double LV_tolerance = 1e-4, double y_tolerance = 1e-5) {
  std::vector<std::string> fine = set, coarse = set;
  fine.push_back("simulation.output_interval=0.002");
  coarse.push_back("simulation.output_interval=1.0");
  const SimulationResult a = run(file, fine), b = run(file, coarse);
  ASSERT_EQ(a.termination, b.termination);
  EXPECT_NEAR(b.max_abs_y, a.max_abs_y, y_tolerance * a.max_abs_y);
  for (int w = 0; w < 2; ++w) {
    EXPECT_NEAR(b.max_LV[w], a.max_LV[w], LV_tolerance * a.max_LV[w]) << w;
    EXPECT_NEAR(b.min_N[w], a.min_N[w], 1e-4 * a.min_N[w]) << w;
  }
}

TEST(Extrema, ThePaperRunAt30MetresPerSecondGivesTheSameExtremaAtAnyOutputInterval) {
  // Before: max L/V 0.216 with 2 ms samples, 0.031 with 1 s.
  expect_extrema_independent_of_output("/cases/haque1996/cg_load.toml", {});
}

// On flexible rails the largest L/V and max |y| are a flange strike's, set by the state at the event. With the
// contacts held on their branches (docs/model.md §5.7) the steps that reach a strike no longer shrink onto it, and
// the output interval moves them by less than 1e-7 (measured at 2 ms, 0.3 s, 0.5 s and 1 s: max |y| 8.3316410e-3 m
// at each, 8.331645e-3 m converged at rtol 1e-10; max L/V 0.19794179-80). Before, with 1 s between outputs the
// L/V lay 1.6e-4 above its converged value and max |y| 2.4e-8 m above, the 2 ms run's 6.5e-8 m below.
TEST(Extrema, TheFlexibleRailExampleGivesTheSameExtremaAtAnyOutputInterval) {
  expect_extrema_independent_of_output("/cases/examples/flexible_rails.toml", {"simulation.end_time=2"});
}

TEST(Extrema, TheMaximumLateralDisplacementIsTheFlangeClearanceInTheFlangeToFlangeCycle) {
  const SimulationResult r = run("/cases/haque1996/cg_load.toml", {"simulation.output_interval=1.0"});
  EXPECT_NEAR(r.max_abs_y, 0.008, 1e-8);
  EXPECT_GT(std::min(r.min_N[0], r.min_N[1]), 0.0);  // no wheel unloads to zero in the cycle
}

TEST(WheelLift, ANormalForceNegativeAfterAContactJumpIsAWheelLiftAtTheJump) {
  // One contact per wheel and the flange strike crossed without impulse (the paper's apparent treatment): at
  // 35 m/s the flange contact would need to pull right after the first strike. Before, the run went on with
  // N = -62.5 kN for 6 ms until N's root search found a root next to another jump.
  std::vector<Sample> samples;
  const SimulationResult r = run("/cases/haque1996/cg_load.toml",
                                 {"simulation.speed=35", "contact.two_point=false", "contact.jump_impact=false"}, &samples);
  ASSERT_EQ(r.termination, Termination::wheel_lift) << r.message;
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().kind, dynamics::EventKind::wheel_lift);
  // The lift is at the strike itself: the flange contact began at the same time.
  const auto strike = std::find_if(r.events.begin(), r.events.end(),
                                   [](const EventRecord& e) { return e.kind == dynamics::EventKind::flange_contact_begin; });
  ASSERT_NE(strike, r.events.end());
  EXPECT_EQ(strike->t, r.t_end);
  // No sample before the last (the state after the crossing, with the force the contact would need) has a
  // negative wheel load.
  ASSERT_GE(samples.size(), 2u);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i)
    for (int w = 0; w < 2; ++w) EXPECT_GE(dynamics::wheel_normal_force(samples[i].e, w), 0.0) << "t = " << samples[i].t;
  EXPECT_LT(std::min(dynamics::wheel_normal_force(samples.back().e, 0), dynamics::wheel_normal_force(samples.back().e, 1)), 0.0);
}

TEST(Monitor, AMonitorStopsARunWithItsReasonAndKeepsTheSamples) {
  std::vector<Sample> samples;
  double last_seen = 0;
  const SimulationResult r = run("/cases/haque1996/cg_load.toml", {}, &samples,
                                 [&](double t, const double*, const dynamics::Evaluation&) -> std::optional<std::string> {
                                   EXPECT_GE(t, last_seen);  // in time order
                                   last_seen = t;
                                   if (t > 0.5) return "seen enough";
                                   return std::nullopt;
                                 });
  EXPECT_EQ(r.termination, Termination::monitor);
  EXPECT_EQ(r.message, "seen enough");
  EXPECT_GT(r.t_end, 0.5);
  EXPECT_LT(r.t_end, 0.52);
  ASSERT_FALSE(samples.empty());
  EXPECT_EQ(samples.back().t, r.t_end);
  EXPECT_GT(samples.size(), 250u);  // every 2 ms sample up to 0.5 s
}

}  // namespace
}  // namespace wheelset::solve
