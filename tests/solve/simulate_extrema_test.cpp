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
// (L/V), 1e-9 (y), 2e-7 (N) relative), and, at the events, through the cubic Hermite dense output the state at an
// event comes from: its error grows with the step, which a coarse output lets grow (the flexible rails: see below).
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

// On flexible rails the largest L/V is a flange strike's, set by the state at the event: with 1 s between outputs
// it lies 1.6e-4 above the converged value (0.197984, from rtol 1e-10), 2.8e-5 with 0.5 s and within 6e-6 from
// 0.3 s down to 1 ms. (ARKODE's default quartic dense output kept it within 1e-5, but gave samples of long steps
// 15 um off in y and 0.047 in L/V on the paper's run: solve/integrator.cpp.) Its max |y|, also a strike's, is
// 8.3316448e-3 m converged (rtol 1e-10, atol 1e-13, at 2 ms, 0.3 s and 1 s between outputs, within 5e-10 m); at the
// case's tolerances the 2 ms run gives 6.5e-8 m below that and the 1 s run 2.4e-8 above (a change of the
// flange-back spacing by 1e-10 m moves it as much): 8e-6 of it either way, so two runs may differ by 2e-5.
TEST(Extrema, TheFlexibleRailExampleGivesTheSameExtremaAtAnyOutputInterval) {
  expect_extrema_independent_of_output("/cases/examples/flexible_rails.toml", {"simulation.end_time=2"}, 3e-4, 2e-5);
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
