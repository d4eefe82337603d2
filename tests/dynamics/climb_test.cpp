// Flange climb in both models (docs/model.md §5.9): the paper's wheelset held at a fixed angle of attack and pushed
// onto its left flange by a slowly rising lateral force climbs where the steady-state two-point solver says the
// tread unloads (tread_lifts), and goes on to the flange crown.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "wheelset/analysis/steady_state.hpp"
#include "wheelset/dynamics/body.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/run_case.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"

namespace wheelset {
namespace {

constexpr double kPsi = 0.01, kQ0 = 60e3, kRate = 20e3;  // angle of attack [rad], force [N] and its rate [N/s]

// The run arrives at the flange at about 0.3 m/s: the rigid model's unilateral strike throws the other wheel up by
// 0.24 mm (the elastic model flies it by 0.34 mm for 10 ms), so the rigid run takes that hop as landing
// (contact.hop_tolerance 1 mm): the test is about the quasi-static unloading that follows.
io::CaseDescription climb_description(const char* normal) {
  return io::read_case_description(
      WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml",
      {fmt::format("contact.normal=\"{}\"", normal), "loads.hold_yaw=true", "contact.hop_tolerance=1e-3",
       fmt::format("initial.psi={}", kPsi), "initial.y=0.007", fmt::format("loads.lateral_force={}", kQ0),
       fmt::format("loads.lateral_force_rate={}", kRate), "simulation.end_time=2.0", "simulation.output_interval=0.001"});
}
io::Case climb_case(const char* normal) { return io::build_case(climb_description(normal)); }

// The elastic climb run: the result, and the time of the last sample with two patches on the left wheel (its tread
// and its flange; climbing, the flange patch's angle falls below the flange threshold, so the angle does not tell).
struct ElasticClimb {
  solve::ElasticResult r;
  double t_tread = NAN;
};
ElasticClimb elastic_climb(const io::Case& c) {
  const dynamics::ElasticModel m(c.model, c.profiles, c.track);
  ElasticClimb out;
  out.r = solve::simulate_elastic(m, solve::elastic_initial_vector(m, c.initial), c.simulation,
                                  [&](const solve::ElasticSample& s) {
                                    int left = 0;
                                    for (int k = 0; k < s.e.patches; ++k)
                                      left += s.e.patch[static_cast<std::size_t>(k)].wheel == 0;
                                    if (left > 1) out.t_tread = s.t;
                                  });
  return out;
}

// Q_in at which the left tread's normal force vanishes in two-point contact, at the same speed and yaw.
double steady_unloading_force() {
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  analysis::SteadyInput in;
  in.psi = kPsi;
  in.contact = dynamics::ContactMode::two_point_left;
  in.lateral_force = kQ0;
  const analysis::SteadyState s = analysis::steady_state(m, in);
  EXPECT_TRUE(std::isfinite(s.two_point_range[1])) << s.message;
  return s.two_point_range[1];
}

// The tolerance on the unloading force: 1 % (the ramp adds a small dynamic share; measured 0.03 % rigid, 0.1 %
// elastic, where the patches' output at 1 ms resolves the force to 20 N).
constexpr double kTolerance = 0.01;

TEST(FlangeClimb, RigidModelClimbsWhereTheSteadyStateTreadUnloads) {
  const double Q_ss = steady_unloading_force();
  const io::Case c = climb_case("rigid");
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  const solve::SimulationResult r = solve::simulate(m, c.initial, c.simulation, [](const solve::Sample&) {});
  double t_lift = NAN;
  for (const auto& ev : r.events)
    if (ev.kind == dynamics::EventKind::tread_lift && ev.wheel == core::Side::left) t_lift = ev.t;
  ASSERT_TRUE(std::isfinite(t_lift)) << r.message;
  EXPECT_NEAR(kQ0 + kRate * t_lift, Q_ss, kTolerance * Q_ss);
  // Then the contact leaves the maximum flange angle towards the tip (measured 1.059 s; elastic 1.052 s) and reaches
  // the flange crown, where the rigid contact geometry ends (wheel_climb: the rigid model's derailment).
  double t_climb = NAN;
  for (const auto& ev : r.events)
    if (ev.kind == dynamics::EventKind::flange_climb && ev.wheel == core::Side::left) t_climb = ev.t;
  EXPECT_GT(t_climb, t_lift);
  EXPECT_LT(t_climb, r.t_end);
  EXPECT_EQ(r.termination, solve::Termination::wheel_climb) << r.message;
}

TEST(FlangeClimb, ElasticModelClimbsWhereTheSteadyStateTreadUnloadsAndDerails) {
  const double Q_ss = steady_unloading_force();
  const ElasticClimb run = elastic_climb(climb_case("elastic"));
  const solve::ElasticResult& r = run.r;
  const double t_tread = run.t_tread;
  ASSERT_TRUE(std::isfinite(t_tread));
  EXPECT_NEAR(kQ0 + kRate * t_tread, Q_ss, kTolerance * Q_ss);
  // Then the flange patch passes the maximum flange angle towards the tip and the crown rises above the rail top.
  double t_climb = NAN;
  for (const auto& ev : r.events)
    if (ev.kind == dynamics::EventKind::flange_climb && ev.wheel == core::Side::left && ev.t > t_tread) t_climb = ev.t;
  EXPECT_TRUE(std::isfinite(t_climb));
  EXPECT_EQ(r.termination, solve::Termination::derailed) << r.message;
  EXPECT_GT(r.t_end, t_climb);
  EXPECT_EQ(r.events.back().kind, dynamics::EventKind::derailed);
  EXPECT_EQ(r.events.back().wheel, core::Side::left);
}

// How the outcome depends on the length of the reconstructed AAR 1:20 flank (its straight 70 deg part, t from -39.83
// to -38.57 mm with the 0.5 in tip radius, 3.7 mm along the face): shorter tip radii lengthen it. The tread unloads at
// the same force (the flank angle decides), the climb past the flank's end and the derailment come later.
// Measured (tip radius 0.5, 0.25, 0.125 in): flank 1.26, 2.78, 3.54 mm in t; flange_climb at Q = 81.0, 82.9, 83.8 kN;
// derailed at 1.164, 1.240, 1.278 s.
TEST(FlangeClimb, ALongerFlankDelaysTheClimbButNotTheUnloading) {
  std::vector<double> unload, climb, derail;
  for (double tip_in : {0.5, 0.25, 0.125}) {
    profile::FlangedWheelDims d = profile::aar_1in20_dims();
    d.tip_radius = tip_in * 0.0254;
    const profile::Profile wheel = profile::aar_1in20_wheel(d);
    io::CaseDescription cd = climb_description("elastic");
    cd.geometry.setup.wheel = {wheel, wheel};
    const ElasticClimb run = elastic_climb(io::build_case(std::move(cd)));
    const solve::ElasticResult& r = run.r;
    const double t_tread = run.t_tread;
    ASSERT_EQ(r.termination, solve::Termination::derailed) << r.message;
    double t_climb = NAN;
    for (const auto& ev : r.events)
      if (ev.kind == dynamics::EventKind::flange_climb && ev.t > t_tread && std::isnan(t_climb)) t_climb = ev.t;
    ASSERT_TRUE(std::isfinite(t_climb));
    unload.push_back(kQ0 + kRate * t_tread);
    climb.push_back(kQ0 + kRate * t_climb);
    derail.push_back(r.t_end);
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(unload[i + 1], unload[0], 1e-3 * unload[0]);
    EXPECT_GT(climb[i + 1], climb[i] + 500);  // N
    EXPECT_GT(derail[i + 1], derail[i] + 0.02);  // s
  }
}

// The flange-climb test of the main job (cases/examples/flange_climb.toml, elastic contact, yaw held, a constant
// force built up over 50 ms from rest at the flange): above the steady-state two-point limit (82.6 kN at 0, 79.0 kN
// at 10 and 75.8 kN at 20 mrad: the force at which the tread unloads, as steady_unloading_force above) the wheelset
// derails, the sooner the larger the angle of attack; below it, it stays in two-point contact.
TEST(FlangeClimb, TheClimbTestDerailsAboveTheSteadyLimitSoonerAtLargerAngles) {
  auto run = [](double psi, double force) {
    const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/examples/flange_climb.toml",
                                     {fmt::format("initial.psi={}", psi), fmt::format("loads.lateral_force={}", force),
                                      "simulation.end_time=1.0"});
    return io::run_case(c, false).summary;
  };
  double last = INFINITY;
  for (double psi : {0.0, 0.01, 0.02}) {
    const nlohmann::json s = run(psi, 84e3);
    ASSERT_EQ(s["termination"], "derailed") << psi << ": " << s["message"];
    // The run starts on the flange: the distance to the derailment is the distance run (20 m/s).
    EXPECT_EQ(s["first_flange_contact"]["time"], 0.0);
    const double d = s["from_flange_contact"]["derailment"];
    EXPECT_NEAR(d, 20 * s["termination_time"].get<double>(), 1e-9);
    EXPECT_LT(s["from_flange_contact"]["flange_climb"].get<double>(), d);
    EXPECT_LT(d, last) << psi;  // measured 8.04, 4.41, 3.23 m
    last = d;
  }
  EXPECT_EQ(run(0.01, 78e3)["termination"], "end_time");  // below 79.0 kN
  EXPECT_TRUE(run(0.01, 78e3)["from_flange_contact"]["derailment"].is_null());
  EXPECT_EQ(run(0.02, 78e3)["termination"], "derailed");  // above 75.8 kN
}

// The lateral force's rise time builds lateral_force up linearly, then holds it; the rate adds on top.
TEST(FlangeClimb, LateralForceRiseTime) {
  dynamics::Inputs in;
  in.speed = 20;
  in.loads.mode = dynamics::LoadMode::cg;
  in.loads.cg_vertical = 0;
  in.loads.lateral_force = 80e3;
  in.loads.lateral_force_rise_time = 0.05;
  in.loads.lateral_force_rate = 1e3;
  const dynamics::Frame f = dynamics::frame_of(0, 0);
  const dynamics::TrackMotion tm;
  auto F = [&](double t) { return dynamics::applied_loads(in, {}, 1751, 0.42, f, tm, t, 0, 0, 0, 0, 0, 0).F.y(); };
  EXPECT_NEAR(F(0), 0, 1e-9);
  EXPECT_NEAR(F(0.025), 40e3 + 25, 1e-6);
  EXPECT_NEAR(F(0.5), 80e3 + 500, 1e-6);
}

}  // namespace
}  // namespace wheelset
