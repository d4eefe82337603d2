// The cycle classifier on synthetic signals with known answers, and on the paper's free wheelset where an earlier
// detector said "decay" for sustained motion (issue 11).
#include "wheelset/analysis/limit_cycle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>

#include "wheelset/io/case_file.hpp"

namespace wheelset::analysis {
namespace {

constexpr double pi = std::numbers::pi;

// Feeds y(t), y'(t) at a fixed step (like accepted integration steps) until decided or t_end; returns the verdict.
CycleVerdict classify(const std::function<double(double)>& y, const std::function<double(double)>& yd, double t_end,
                      double step = 3e-3, CycleDetector* keep = nullptr) {
  CycleDetector d({});
  for (double t = 0; t <= t_end && !d.decided(); t += step) {
    d.add(t, y(t), yd(t));
    EXPECT_NE(d.verdict().outcome, CycleOutcome::decay) << "decay verdict at t = " << t << " for a signal that "
                                                        << "has not decayed";
    if (d.verdict().outcome == CycleOutcome::decay) break;
  }
  if (keep) *keep = d;
  return d.verdict();
}

TEST(CycleDetector, ASteadySineIsALimitCycleWithItsAmplitudeAndFrequency) {
  const double A = 0.004, f = 1.7, w = 2 * pi * f;
  const CycleVerdict v = classify([&](double t) { return A * std::sin(w * t + 0.3); },
                                  [&](double t) { return A * w * std::cos(w * t + 0.3); }, 20);
  ASSERT_EQ(v.outcome, CycleOutcome::limit_cycle) << v.message;
  EXPECT_EQ(v.period_cycles, 1);
  EXPECT_NEAR(v.amplitude, A, 1e-6 * A);  // peaks on the Hermite interpolant: exact to its error, (w h)^4 / 384
  EXPECT_NEAR(v.frequency, f, 1e-6 * f);
}

TEST(CycleDetector, ASineThatCrossesZeroBelowTheThresholdIsNotDecay) {
  // The earlier detector took one sample with |y| < 10 um (at a zero crossing) for decay. With a step that puts
  // samples right at the crossings, a steady 7 mm sine at 0.32 Hz is still a limit cycle.
  const double A = 0.007, f = 0.32, w = 2 * pi * f;
  const double step = 1.0 / (2 * f) / 400;  // a sample exactly at every zero crossing
  const CycleVerdict v = classify([&](double t) { return A * std::sin(w * t); },
                                  [&](double t) { return A * w * std::cos(w * t); }, 60, step);
  EXPECT_EQ(v.outcome, CycleOutcome::limit_cycle) << v.message;
}

TEST(CycleDetector, AnOffsetCycleKeepsItsOffset) {  // as on a curve: the midline is not y = 0
  const double A = 0.003, c = 0.002, w = 2 * pi * 1.2;
  CycleDetector d({});
  const CycleVerdict v = classify([&](double t) { return c + A * std::sin(w * t); },
                                  [&](double t) { return A * w * std::cos(w * t); }, 20, 3e-3, &d);
  ASSERT_EQ(v.outcome, CycleOutcome::limit_cycle) << v.message;
  EXPECT_NEAR(d.cycles().back().offset, c, 1e-6 * A);
  EXPECT_NEAR(v.amplitude, A, 1e-6 * A);
}

TEST(CycleDetector, ADampedOscillationDecays) {
  const double w = 2 * pi * 2, s = -1.5;
  CycleDetector d({});
  for (double t = 0; t < 20 && !d.decided(); t += 1e-3)
    d.add(t, 5e-3 * std::exp(s * t) * std::sin(w * t), 5e-3 * std::exp(s * t) * (s * std::sin(w * t) + w * std::cos(w * t)));
  ASSERT_EQ(d.verdict().outcome, CycleOutcome::decay) << d.verdict().message;
  // Decided once the amplitude is below 10 um: 5 mm exp(-1.5 t) < 10 um from t = 4.1 s on.
  EXPECT_GT(d.cycles().back().t, 4.0);
  EXPECT_LT(d.cycles().back().t, 5.5);
}

TEST(CycleDetector, AGrowingOscillationIsGrowthAtTheEnd) {
  const double w = 2 * pi * 2, s = 0.1;
  const CycleVerdict v = classify([&](double t) { return 1e-4 * std::exp(s * t) * std::sin(w * t); },
                                  [&](double t) { return 1e-4 * std::exp(s * t) * (s * std::sin(w * t) + w * std::cos(w * t)); },
                                  10);
  EXPECT_EQ(v.outcome, CycleOutcome::growth) << v.message;
}

TEST(CycleDetector, ASlowlyGrowingOscillationIsNotALimitCycle) {
  // The free wheelset at 10 m/s from 7 mm: the amplitude grows about 1.3 % per cycle (7.09, 7.18, 7.28 mm ...).
  const double f = 0.64, w = 2 * pi * f, s = std::log(1.013) * f;  // 1.3 % per cycle
  const CycleVerdict v = classify([&](double t) { return 7e-3 * std::exp(s * t) * std::sin(w * t); },
                                  [&](double t) { return 7e-3 * std::exp(s * t) * (s * std::sin(w * t) + w * std::cos(w * t)); },
                                  30);
  EXPECT_EQ(v.outcome, CycleOutcome::growth) << v.message;
}

TEST(CycleDetector, APeriodDoubledCycleIsALimitCycleOfTwoOscillations) {
  // Alternating amplitudes 3 and 5 mm: a cycle that closes after two oscillations.
  const double w = 2 * pi * 1.0;
  auto y = [&](double t) { return (4e-3 + 1e-3 * std::sin(0.5 * w * t)) * std::sin(w * t); };
  auto yd = [&](double t) {
    return 0.5 * w * 1e-3 * std::cos(0.5 * w * t) * std::sin(w * t) + (4e-3 + 1e-3 * std::sin(0.5 * w * t)) * w * std::cos(w * t);
  };
  const CycleVerdict v = classify(y, yd, 40);
  ASSERT_EQ(v.outcome, CycleOutcome::limit_cycle) << v.message;
  EXPECT_EQ(v.period_cycles, 2);
  EXPECT_LT(v.amplitude_min, 0.9 * v.amplitude_max);
}

TEST(CycleDetector, ABeatIsIrregular) {
  // Two close frequencies (1.0 and 1.13 Hz): bounded, its amplitude rises and falls, it does not repeat.
  const double w1 = 2 * pi * 1.0, w2 = 2 * pi * 1.13;
  const CycleVerdict v = classify([&](double t) { return 3e-3 * (std::sin(w1 * t) + std::sin(w2 * t)); },
                                  [&](double t) { return 3e-3 * (w1 * std::cos(w1 * t) + w2 * std::cos(w2 * t)); }, 30);
  EXPECT_EQ(v.outcome, CycleOutcome::irregular) << v.message;
  EXPECT_LT(v.amplitude_min, 0.5 * v.amplitude_max);
}

TEST(CycleDetector, AnIrregularSequenceOfPeaksIsIrregularWithItsRange) {
  // Half-cycles of 0.5 s with amplitudes from a fixed pseudo-random sequence between 3 and 8 mm.
  std::vector<double> amp;
  unsigned s = 12345;
  for (int i = 0; i < 100; ++i) {
    s = 1103515245u * s + 12345u;
    amp.push_back(3e-3 + 5e-3 * ((s >> 16) % 1000) / 999.0);
  }
  const double w = pi / 0.5;
  auto half = [&](double t) { return amp[static_cast<std::size_t>(t / 0.5)]; };
  const CycleVerdict v = classify([&](double t) { return half(t) * std::sin(w * t); },
                                  [&](double t) { return half(t) * w * std::cos(w * t); }, 40);
  EXPECT_EQ(v.outcome, CycleOutcome::irregular) << v.message;
  EXPECT_GE(v.amplitude_min, 3e-3 - 1e-9);
  EXPECT_LE(v.amplitude_max, 8e-3 + 1e-9);
  EXPECT_GT(v.amplitude_max - v.amplitude_min, 2e-3);
}

TEST(CycleDetector, NoMotionAtAllIsDecayAndTooFewCyclesIsNotSettled) {
  CycleDetector rest({});
  for (double t = 0; t < 5; t += 3e-3) rest.add(t, 0.0, 0.0);
  EXPECT_EQ(rest.verdict().outcome, CycleOutcome::decay) << rest.verdict().message;
  const double w = 2 * pi * 0.1;  // two cycles in 20 s
  CycleVerdict slow = classify([&](double t) { return 5e-3 * std::sin(w * t); },
                               [&](double t) { return 5e-3 * w * std::cos(w * t); }, 20);
  EXPECT_EQ(slow.outcome, CycleOutcome::not_settled) << slow.message;
}

// The free wheelset of the paper (cg load, two-point contact), where the earlier detector said "decay".
LimitCycleResult paper_run(double speed, double y0, double end_time) {
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml",
                                   {fmt::format("simulation.speed={}", speed)});
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  solve::InitialState s0 = c.initial;
  s0.y = y0;
  solve::SimulationOptions sim = c.simulation;
  sim.end_time = end_time;
  return limit_cycle(m, s0, sim);
}

TEST(LimitCycle, ThePaperWheelsetAt10MetresPerSecondSettlesOnTheFlangeToFlangeCycle) {
  // The linear analysis: unstable above 1.6 m/s. From 7 mm the motion grows, reaches the flanges at 8.6 s and
  // settles on a cycle whose amplitude is the flange clearance, 8 mm, at 0.64 Hz.
  const LimitCycleResult r = paper_run(10, 0.007, 30);
  ASSERT_EQ(r.verdict.outcome, CycleOutcome::limit_cycle) << r.verdict.message;
  EXPECT_NEAR(r.verdict.amplitude, 0.008, 1e-6);
  EXPECT_NEAR(r.verdict.frequency, 0.643, 0.005);
  EXPECT_GT(r.flange_strikes, 4);
  ASSERT_TRUE(r.has_section);
  EXPECT_GT(r.time, 8.6);  // not decided before the motion reached the flanges
}

TEST(LimitCycle, ThePaperWheelsetAt5MetresPerSecondDoesNotDecay) {
  // It swings at about 7 mm for 20 s, growing slowly: never "decay".
  const LimitCycleResult r = paper_run(5, 0.007, 20);
  EXPECT_TRUE(sustained(r.verdict.outcome)) << outcome_name(r.verdict.outcome) << ": " << r.verdict.message;
  EXPECT_NE(r.verdict.outcome, CycleOutcome::limit_cycle);  // still growing at 20 s (0.8 % per cycle)
  EXPECT_GT(r.verdict.amplitude, 0.007);
}

TEST(LimitCycle, ThePaperWheelsetAt15MetresPerSecondFromNearTheFlangeIsSustained) {
  const LimitCycleResult r = paper_run(15, 0.0079, 8);
  EXPECT_TRUE(sustained(r.verdict.outcome)) << outcome_name(r.verdict.outcome) << ": " << r.verdict.message;
  EXPECT_GT(r.verdict.amplitude, 0.0075);
}

TEST(LimitCycle, FollowingTheAttractorDownInSpeedStartsEachRunFromThePreviousSection) {
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  auto model_at = [&](double v) {
    dynamics::ModelConfig cfg = c.model;
    cfg.speed = v;
    return dynamics::WheelsetModel(cfg, c.geometry, c.track);
  };
  auto sim_at = [&](double v) {
    solve::SimulationOptions s = c.simulation;
    s.end_time = 200.0 / v;
    return s;
  };
  solve::InitialState s0 = c.initial;
  s0.y = 0.007;
  const std::vector<LimitCycleResult> branch = follow_attractor(model_at, {30, 20}, s0, sim_at);
  ASSERT_EQ(branch.size(), 2u);
  for (const LimitCycleResult& r : branch) EXPECT_EQ(r.verdict.outcome, CycleOutcome::limit_cycle) << r.speed;
  // The second run starts on the first one's cycle (near the centre, moving at the cycle's speed), not at 7 mm.
  EXPECT_LT(std::abs(branch[1].initial_y), 1e-3);
}

}  // namespace
}  // namespace wheelset::analysis
