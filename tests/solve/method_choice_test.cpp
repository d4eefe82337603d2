// simulation.method = "auto" (docs/model.md §5.7, "Stiff runs"): the implicit method where the creep damping makes
// the run stiff for an explicit one, Cash-Karp elsewhere; at low speed both methods give the same motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wheelset/analysis/stability.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"

namespace wheelset::solve {
namespace {

struct Outcome {
  SimulationResult result;
  std::vector<double> t, y;
};

Outcome run(std::vector<std::string> set) {
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", set);
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  Outcome r;
  r.result = simulate(m, c.initial, c.simulation, [&](const Sample& s) {
    r.t.push_back(s.t);
    r.y.push_back(s.x[dynamics::kY]);
  });
  return r;
}

// b (auto) took the implicit method, follows a (Cash-Karp) within y_bound at every sample and in max |y|, in at
// least `fewer` times fewer steps.
void expect_same_motion(const Outcome& a, const Outcome& b, double y_bound, long fewer) {
  ASSERT_EQ(b.result.method, Method::esdirk);
  ASSERT_EQ(a.t.size(), b.t.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) worst = std::max(worst, std::abs(a.y[i] - b.y[i]));
  EXPECT_LT(worst, y_bound);
  EXPECT_NEAR(b.result.max_abs_y, a.result.max_abs_y, 2e-9);
  EXPECT_LT(b.result.counts.steps * fewer, a.result.counts.steps);
}

// The ratio that chooses is the linear analysis's: the spectral radius (creep damping, ~13,400/V 1/s) over the
// hunting mode's angular frequency (~0.40 V rad/s), here at the run's initial state (y = 6 mm) instead of the
// equilibrium: measured 18 % below the equilibrium's at both speeds (6861 against 8347 at 2 m/s, 30.4 against 37.1).
TEST(MethodChoice, AutoTakesTheImplicitMethodWhereTheCreepDampingMakesTheRunStiff) {
  for (double v : {2.0, 30.0}) {
    const std::string speed = "simulation.speed=" + std::to_string(v);
    const Outcome r = run({speed, "simulation.method=\"auto\"", "simulation.end_time=0.01"});
    const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", {speed});
    const dynamics::WheelsetModel m(analysis::linear_config(c.model, analysis::LinearMethod::full), c.geometry,
                                    c.track);
    const analysis::StabilityPoint p = analysis::stability_at(m, v);
    ASSERT_TRUE(p.ok && p.has_hunting) << p.message;
    double radius = 0;
    for (const analysis::Mode& mode : p.modes) radius = std::max(radius, std::abs(mode.eigenvalue));
    const double linear = radius / std::abs(p.hunting.eigenvalue.imag());
    EXPECT_NEAR(r.result.stiffness_ratio, linear, 0.25 * linear) << v;
    EXPECT_EQ(r.result.method, v < 10 ? Method::esdirk : Method::cash_karp) << v;
  }
  EXPECT_TRUE(std::isnan(run({"simulation.method=\"cash-karp\"", "simulation.end_time=0.01"}).result.stiffness_ratio));
}

// At 2 m/s Cash-Karp is held by stability to ~0.6 ms steps, far below what its tolerance asks (its error is a few
// pm); the implicit method's steps are ~50 ms. Over 12 s (a hunting period and a half from y = 4 mm) both give the
// same lateral motion at every sample (measured 1.2 nm apart; 3 nm over 150 s, docs/model.md §5.7), and the same
// largest |y| (0.08 nm apart), which lies inside an implicit step (on the cubic Hermite of y and its rate), in 80
// times fewer steps.
TEST(MethodChoice, AtLowSpeedTheImplicitRunFollowsTheExplicitOne) {
  const std::vector<std::string> set = {"simulation.speed=2", "simulation.end_time=12", "initial.y=0.004",
                                        "simulation.output_interval=0.05"};
  std::vector<std::string> explicit_set = set, auto_set = set;
  explicit_set.push_back("simulation.method=\"cash-karp\"");
  auto_set.push_back("simulation.method=\"auto\"");
  expect_same_motion(run(explicit_set), run(auto_set), 1e-8, 20);
}

// The same on the elastic contact (the ratio there ~1200 at 5 m/s; measured 5.9 nm apart in y over 20 s, 0.46 N
// of 45 kN in N, max |y| 0.1 nm).
TEST(MethodChoice, OnTheElasticContactTheImplicitRunFollowsTheExplicitOne) {
  auto elastic = [](const std::string& method) {
    const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml",
                                     {"simulation.speed=5", "simulation.end_time=20", "initial.y=0.004",
                                      "simulation.output_interval=0.05", "contact.normal=\"elastic\"",
                                      "simulation.method=\"" + method + "\""});
    const dynamics::ElasticModel m(c.model, c.profiles, c.track);
    Outcome r;
    const ElasticResult res =
        simulate_elastic(m, elastic_initial_vector(m, c.initial), c.simulation, [&](const ElasticSample& s) {
          r.t.push_back(s.t);
          r.y.push_back(s.x[dynamics::eY]);
        });
    r.result.method = res.method;
    r.result.max_abs_y = res.max_abs_y;
    r.result.counts = res.counts;
    return r;
  };
  expect_same_motion(elastic("cash-karp"), elastic("auto"), 2e-8, 5);
}

}  // namespace
}  // namespace wheelset::solve
