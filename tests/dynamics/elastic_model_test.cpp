// The elastic normal contact (docs/model.md §5.8): the gap search against the rigid contact search, the gap's
// partial derivatives, Hunt-Crossley's restitution, and the reference problems of the elastic model.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/elastic_model.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"
#include "test_util.hpp"

namespace wheelset {
namespace {

using dynamics::ElasticEvaluation;
using dynamics::ElasticModel;
using geometry::Pose;
constexpr double kPi = std::numbers::pi;

io::Case paper_case(std::vector<std::string> set = {}) {
  set.push_back("contact.normal=\"elastic\"");
  return io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", set);
}

const io::Case& paper() {
  static const io::Case c = paper_case();
  return c;
}

// At the rigid contact's pose the lowest gap of each wheel is zero, at the rigid contact's point.
TEST(GapSearch, ClosesAtTheRigidContactPose) {
  const geometry::WheelsetTrack& track = *paper().profiles;
  const geometry::GapSearch gaps(paper().profiles);
  for (double y : {0.0, 0.003, -0.005, 0.0075, 0.0085, -0.0085}) {
    const geometry::ContactState cs = geometry::solve_contact(track, y);
    const Pose q{y, cs.z + track.r0_mean(), cs.phi, 0};
    for (core::Side s : {core::Side::left, core::Side::right}) {
      const geometry::WheelGap g = gaps.find(s, q);
      ASSERT_GE(g.count, 1);
      EXPECT_NEAR(g.point[0].gap, 0, 1e-9) << "y = " << y << " " << core::to_string(s);
      const geometry::ContactPoint& c = cs.wheel[index(s)].contact[0];
      EXPECT_NEAR(g.point[0].u, c.y_rail, 2e-6) << "y = " << y << " " << core::to_string(s);
      EXPECT_NEAR(g.point[0].theta, 0, 1e-12);
    }
  }
}

// With yaw: the exact 3-D yawed rigid contact (contact_search's solve_yawed) closes the gaps with its lead angles.
TEST(GapSearch, ClosesAtTheYawedRigidContactPose) {
  const geometry::WheelsetTrack& track = *paper().profiles;
  const geometry::GapSearch gaps(paper().profiles);
  for (double y : {0.002, 0.0075}) {
    for (double psi : {0.004, -0.008}) {
      const geometry::YawedState ys = geometry::solve_yawed(track, y, psi);
      ASSERT_TRUE(ys.converged);
      const Pose q{y, ys.z + track.r0_mean(), ys.phi, psi};
      for (core::Side s : {core::Side::left, core::Side::right}) {
        const geometry::WheelGap g = gaps.find(s, q);
        EXPECT_NEAR(g.point[0].gap, 0, 1e-9) << y << " " << psi;
        EXPECT_NEAR(g.point[0].theta, ys.theta[index(s)], 1e-6) << y << " " << psi;
      }
    }
  }
}

// The candidate table only says where the refinement starts: at poses all over the table (off its nodes, with yaw,
// in flight and overlapping, across the flange contact) it finds every minimum the scan finds, with the same gap,
// on the new AAR pair and on the measured worn pair whose conformal throat has several minima. Under yaw it can
// find more: the scan looks for minima at theta = 0, where a flange's minimum with a large lead may not show.
TEST(GapSearch, TableStartsFindWhatTheScanFinds) {
  const io::Case worn = io::read_case(WHEELSET_SOURCE_DIR "/cases/examples/worn_heavy_haul.toml");
  for (const io::Case* c : {&paper(), &worn}) {
    geometry::GapSearchOptions scan_only;
    scan_only.table = false;
    const geometry::GapSearch table(c->profiles), scan(c->profiles, scan_only);
    int compared = 0, two = 0, more = 0;
    for (int i = 0; i < 4000; ++i) {
      // A low-discrepancy walk over y in +-12 mm, roll +-20 mrad, yaw +-10 mrad, the lowest gap -0.5 .. 2 mm.
      const double a = std::fmod(i * 0.6180339887, 1.0), b = std::fmod(i * 0.7548776662, 1.0);
      const double d = std::fmod(i * 0.5698402910, 1.0), e = std::fmod(i * 0.3247179572, 1.0);
      for (core::Side s : {core::Side::left, core::Side::right}) {
        Pose q{0.024 * (a - 0.5), 0, 0.04 * (b - 0.5), 0.02 * (d - 0.5)};
        q.h = 2.5e-3 * e - 0.5e-3 - scan.find(s, q).point[0].gap;
        const geometry::WheelGap t = table.find(s, q), r = scan.find(s, q);
        ASSERT_GE(t.count, r.count) << fmt::format("y {} h {} phi {} psi {}", q.y, q.h, q.phi, q.psi);
        for (int k = 0; k < r.count; ++k) {
          const geometry::GapPoint& p = r.point[static_cast<std::size_t>(k)];
          // Beyond the window a minimum is reported only as the lowest: the table may have found a lower one.
          if (!p.converged || (p.gap >= scan.options().window && t.point[0].gap < p.gap - 1e-12)) continue;
          bool same = false;
          for (int m = 0; m < t.count && !same; ++m) {
            const geometry::GapPoint& o = t.point[static_cast<std::size_t>(m)];
            same = std::abs(o.Y - p.Y) < 1e-7 && std::abs(o.gap - p.gap) < 1e-12 && std::abs(o.theta - p.theta) < 1e-7;
          }
          EXPECT_TRUE(same) << fmt::format("i {} minimum at Y {} gap {}", i, p.Y, p.gap);
        }
        for (int m = 0; m < t.count; ++m) EXPECT_TRUE(t.point[static_cast<std::size_t>(m)].converged) << i;
        ++compared;
        two += r.count > 1;
        more += t.count > r.count;
      }
    }
    EXPECT_EQ(compared, 8000);
    EXPECT_GT(two, 50);         // the comparison covers wheels with more than one minimum in the window
    EXPECT_LT(more, 8000 / 50);  // and the scan's misses under yaw are rare
  }
}

// The candidate table fills as threads reach its nodes: two threads searching one GapSearch at once find bit for
// bit what one search alone does (a node another thread is building is computed again locally).
TEST(GapSearch, SharedBetweenThreadsGivesTheSameMinima) {
  const geometry::GapSearch shared(paper().profiles), alone(paper().profiles);
  const double r0 = paper().profiles->r0_mean();
  auto pose = [&](int i) {
    const double a = std::fmod(i * 0.6180339887, 1.0), b = std::fmod(i * 0.7548776662, 1.0);
    return Pose{0.02 * (a - 0.5), r0 - 1e-4, 0.02 * (b - 0.5), 0.004};
  };
  constexpr int kPoses = 3000;
  std::vector<geometry::WheelGap> found[2];
  auto work = [&](int k) {
    for (int i = 0; i < kPoses; ++i) found[k].push_back(shared.find(core::Side::left, pose(i)));
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  for (int i = 0; i < kPoses; ++i) {
    const geometry::WheelGap ref = alone.find(core::Side::left, pose(i));
    for (const auto& f : found) {
      ASSERT_EQ(f[static_cast<std::size_t>(i)].count, ref.count) << i;
      for (int k = 0; k < ref.count; ++k) {
        EXPECT_EQ(f[static_cast<std::size_t>(i)].point[static_cast<std::size_t>(k)].gap, ref.point[static_cast<std::size_t>(k)].gap);
        EXPECT_EQ(f[static_cast<std::size_t>(i)].point[static_cast<std::size_t>(k)].Y, ref.point[static_cast<std::size_t>(k)].Y);
      }
    }
  }
}

// The partial derivatives of the lowest gap with the pose (envelope theorem) against central differences.
TEST(GapSearch, PartialDerivativesMatchDifferences) {
  const geometry::GapSearch gaps(paper().profiles);
  const Pose q{0.004, paper().profiles->r0_mean() - 1e-4, 0.002, 0.006};
  for (core::Side s : {core::Side::left, core::Side::right}) {
    const geometry::GapPoint g = gaps.find(s, q).point[0];
    auto at = [&](Pose p) { return gaps.find(s, p).point[0].gap; };
    const double h = 1e-6;
    Pose a = q, b = q;
    a.y += h, b.y -= h;
    EXPECT_NEAR(g.G_y, (at(a) - at(b)) / (2 * h), 1e-6);
    a = b = q;
    a.h += h, b.h -= h;
    EXPECT_NEAR(g.G_h, (at(a) - at(b)) / (2 * h), 1e-6);
    a = b = q;
    a.phi += h, b.phi -= h;
    EXPECT_NEAR(g.G_phi, (at(a) - at(b)) / (2 * h), 1e-6);
    a = b = q;
    a.psi += h, b.psi -= h;
    EXPECT_NEAR(g.G_psi, (at(a) - at(b)) / (2 * h), 1e-6);
  }
}

TEST(HuntCrossley, RestitutionRoot) {
  for (double e : {0.2, 0.5, 0.9, 0.99}) {
    const double v = 0.3, a = dynamics::hunt_crossley_alpha(e, v);
    // The phase-plane integral: alpha v - ln(1 + alpha v) is the same at v_in and at v_out = -e v_in.
    const double x = a * v;
    EXPECT_NEAR(x - std::log1p(x), -e * x - std::log1p(-e * x), 1e-12) << e;
  }
  EXPECT_EQ(dynamics::hunt_crossley_alpha(1.0, 0.1), 0.0);
  EXPECT_THROW(dynamics::hunt_crossley_alpha(0.0, 0.1), InputError);
  EXPECT_THROW(dynamics::hunt_crossley_alpha(-0.1, 0.1), InputError);
  EXPECT_THROW(dynamics::hunt_crossley_alpha(0.5, 0.0), InputError);
}

// Runs the elastic model from x0 for `duration`, returning the samples.
std::vector<solve::ElasticSample> run(const ElasticModel& model, const std::vector<double>& x0, double duration,
                                      double output = 1e-3, double rtol = 1e-8,
                                      solve::ElasticResult* result = nullptr) {
  solve::SimulationOptions o;
  o.end_time = duration;
  o.output_interval = output;
  o.integrator.rtol = rtol;
  o.integrator.atol.assign(static_cast<std::size_t>(model.state_size()), 1e-12);
  std::vector<solve::ElasticSample> out;
  const solve::ElasticResult r = solve::simulate_elastic(model, x0, o, [&](const solve::ElasticSample& s) {
    out.push_back(s);
  });
  EXPECT_EQ(r.termination, solve::Termination::end_time) << r.message;
  if (result) *result = r;
  return out;
}

ElasticModel model_of(const io::Case& c) { return ElasticModel(c.model, c.profiles, c.track); }

// A wheelset at rest on the rails (z, phi and the rolling spin solved) stays there.
TEST(ElasticModel, AtRestStaysPut) {
  const ElasticModel model = model_of(paper());
  const std::vector<double> x0 = solve::elastic_rest_state(model, 0.0, 0.0, 0.0, true);
  const auto s = run(model, x0, 0.5);
  for (const auto& p : s) {
    EXPECT_NEAR(p.x[dynamics::eY], 0, 1e-12);
    EXPECT_NEAR(p.x[dynamics::ePsi], 0, 1e-12);
    EXPECT_NEAR(p.x[dynamics::eZ], x0[dynamics::eZ], 1e-12);
    EXPECT_NEAR(p.x[dynamics::ePhi], 0, 1e-12);
  }
  // Each wheel carries half the axle load, on one tread patch.
  EXPECT_EQ(s.back().e.patches, 2);
  EXPECT_TRUE(test::near_rel(s.back().e.N[0], model.axle_load() / 2, 1e-3));
}

// Mirrored initial conditions give mirrored responses (the left and right profiles are mirror images).
TEST(ElasticModel, MirroredStartsGiveMirroredRuns) {
  const ElasticModel model = model_of(paper());
  std::vector<double> a = solve::elastic_rest_state(model, 0.004, 0.001), b = solve::elastic_rest_state(model, -0.004, -0.001);
  a[dynamics::eYd] = 0.05, b[dynamics::eYd] = -0.05;
  const auto sa = run(model, a, 0.4, 0.01), sb = run(model, b, 0.4, 0.01);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    EXPECT_NEAR(sa[k].x[dynamics::eY], -sb[k].x[dynamics::eY], 1e-8) << sa[k].t;
    EXPECT_NEAR(sa[k].x[dynamics::ePsi], -sb[k].x[dynamics::ePsi], 1e-8) << sa[k].t;
    EXPECT_NEAR(sa[k].x[dynamics::ePhi], -sb[k].x[dynamics::ePhi], 1e-8) << sa[k].t;
    EXPECT_NEAR(sa[k].x[dynamics::eZ], sb[k].x[dynamics::eZ], 1e-10) << sa[k].t;
    EXPECT_NEAR(sa[k].e.N[0], sb[k].e.N[1], 1e-3 * model.axle_load()) << sa[k].t;
  }
}

// Over a run: the spread of the mechanical energy (the drift), the swing of the wheelset's lateral and vertical
// kinetic energy, and the swing of the left rail's kinetic energy (flexible rails, rail mass m_rail; else 0).
struct EnergyBalance {
  double drift = 0, swing = 0, rail_swing = 0;
};
EnergyBalance energy_balance(const std::vector<solve::ElasticSample>& s, double m_rail = 0) {
  double lo = s[0].e.energy, hi = lo, kin_lo = 1e300, kin_hi = 0, rail_lo = 1e300, rail_hi = 0;
  for (const auto& p : s) {
    lo = std::min(lo, p.e.energy);
    hi = std::max(hi, p.e.energy);
    const double kw = 0.5 * 1751 * (p.x[dynamics::eYd] * p.x[dynamics::eYd] + p.x[dynamics::eZd] * p.x[dynamics::eZd]);
    kin_lo = std::min(kin_lo, kw);
    kin_hi = std::max(kin_hi, kw);
    if (m_rail > 0) {
      const double kr = 0.5 * m_rail * p.x[dynamics::eRailLd] * p.x[dynamics::eRailLd];
      rail_lo = std::min(rail_lo, kr);
      rail_hi = std::max(rail_hi, kr);
    }
  }
  return {hi - lo, kin_hi - kin_lo, m_rail > 0 ? rail_hi - rail_lo : 0.0};
}

// Frictionless and undamped (restitution 1), the mechanical energy with the contacts' elastic energy (2/5 N delta)
// is conserved, with yaw, roll and spin. Not exactly: the Hertz constant follows the curvatures at the patch, which
// change where it crosses from one arc of a profile to the next, and the potential does not carry that change.
// Measured: on the treads 8.5e-6 of the kinetic swing (the same at rtol 1e-8 and 1e-10: not the integrator's);
// through a flange strike, where the patch runs over the flank's and the gauge corner's arcs, 4.6e-4 (docs/model.md
// §5.8). The bounds are about twice these.
TEST(ElasticModel, FrictionlessUndampedConservesEnergy) {
  const io::Case c = paper_case({"contact.mu_tread=0.0", "contact.mu_flange=0.0", "contact.restitution=1.0"});
  const ElasticModel model = model_of(c);
  for (double yd : {-0.02, -0.15}) {  // treads only; a strike on the right flange
    std::vector<double> x = solve::elastic_rest_state(model, 0.006, 0.002);
    x[dynamics::eYd] = yd;
    x[dynamics::ePsid] = 0.02;
    x[dynamics::eZd] = 0.01;
    x[dynamics::eBeta] = 0.5;
    const auto s = run(model, x, 0.3, 1e-3, 1e-10);
    bool flange = false;
    for (const auto& p : s)
      for (int k = 0; k < p.e.patches; ++k) flange = flange || p.e.patch[static_cast<std::size_t>(k)].flange;
    const EnergyBalance b = energy_balance(s);
    EXPECT_EQ(flange, yd < -0.1);
    EXPECT_LT(b.drift, (flange ? 1e-3 : 2e-5) * b.swing)
        << "y' = " << yd << ": energy drift " << b.drift << " J, kinetic swing " << b.swing;
  }
}

// The same on undamped flexible rails: the rails' kinetic and spring energy join the balance. Measured drift
// 1.8e-5 J, 1.6e-4 of the wheelset's kinetic swing, the same at rtol 1e-10 and 1e-12 and 4.6 times smaller at ten
// times the contact stiffness (as the penetration): the potential's missing share of the Hertz constant's change
// (above), larger here because the patch moves further over the rail's arcs as the rail moves. A coupling error
// between wheel and rail would not fall with the stiffness.
TEST(ElasticModel, FrictionlessUndampedOnFlexibleRailsConservesEnergy) {
  std::vector<double> drift, swing;
  for (double k : {1.0, 10.0}) {
    const io::Case c = paper_case({"contact.mu_tread=0.0", "contact.mu_flange=0.0", "contact.restitution=1.0",
                                   "rails.flexible=true", "rails.mass=200.0", "rails.stiffness=2e7",
                                   "rails.damping=0.0", fmt::format("contact.stiffness_scale={}", k)});
    const ElasticModel model = model_of(c);
    ASSERT_EQ(model.state_size(), 13);
    std::vector<double> x = solve::elastic_rest_state(model, 0.006, 0.002);
    x[dynamics::eYd] = -0.02;
    x[dynamics::ePsid] = 0.02;
    x[dynamics::eRailLd] = 0.01;
    const EnergyBalance b = energy_balance(run(model, x, 0.3, 1e-3, 1e-10), 200);
    EXPECT_GT(b.rail_swing, 1e-3);  // the rails take part
    drift.push_back(b.drift);
    swing.push_back(b.swing);
  }
  EXPECT_LT(drift[0], 3e-4 * swing[0]) << "energy drift " << drift[0] << " J of " << swing[0];
  EXPECT_LT(drift[1], drift[0] / 3);
}

// A wheelset dropped onto the rails at the impact velocity (frictionless, no yaw, no cg load) leaves them with the
// restitution coefficient it was given. Gravity acts during the impact (about 1.3 ms: 0.013 m/s of the 1 m/s), so
// the measured ratio is compared with e to 0.02.
TEST(ElasticModel, DroppedWheelsetReboundsWithItsRestitution) {
  for (double e : {0.3, 0.7}) {
    const io::Case c = paper_case({"contact.mu_tread=0.0", "contact.mu_flange=0.0",
                                   fmt::format("contact.restitution={}", e), "contact.impact_velocity=1.0",
                                   "loads.cg_vertical=0.0"});
    const ElasticModel model = model_of(c);
    std::vector<double> x = solve::elastic_rest_state(model, 0.0, 0.0);
    // From just above the rails at 1 m/s downwards.
    ElasticEvaluation ev;
    std::vector<double> dx(x.size());
    x[dynamics::eZd] = -1.0;
    ASSERT_TRUE(model.evaluate(0, x.data(), dx.data(), ev));
    x[dynamics::eZ] -= std::min(ev.height[0], ev.height[1]) - 1e-7;
    ASSERT_TRUE(model.evaluate(0, x.data(), dx.data(), ev));
    ASSERT_EQ(ev.patches, 0);
    const auto s = run(model, x, 0.004, 1e-5, 1e-10);
    double v_out = 0;
    bool left = false;
    for (const auto& p : s)
      if (p.e.patches == 0 && p.t > 1e-4) {
        v_out = p.x[dynamics::eZd];
        left = true;
        break;
      }
    ASSERT_TRUE(left) << "the wheelset did not rebound within 4 ms";
    EXPECT_NEAR(v_out / 1.0, e, 0.02) << "restitution " << e;
  }
}

// As the contact stiffness is raised, the tread phase of the paper's run (cg_load, 30 m/s, from y = 6 mm, the
// first 0.7 s before the flange) converges to the rigid model's: y by the penetration's rate, stiffness^(-2/3)
// (measured: 2.1e-6, 4.6e-7, 1.2e-7 m at x1, x10, x100), the normal force (44, 15, 6 N of 45 kN) more slowly. The
// same on FRA class 4 cross level alone, whose rolling track frame (docs/model.md §5.10) moves the wheelset 2.5 mm
// and the normal forces by 7.7 kN (measured: y 8.8e-6, 1.9e-6, 4.1e-7 m); its normal forces are compared after the
// first 20 ms (the elastic start is at rest relative to a frame that rolls: 157 N from the rigid model at t = 0) and
// converge as stiffness^(-1/3) (54, 29, 15 N): the cubic spline of the irregularity has a jump of its third
// derivative at every sample (0.125 m, 4.2 ms at 30 m/s), and each rings the contact's vertical mode (600 Hz at
// x100, seen in the samples), whose frequency rises as stiffness^(1/3): the force of the ringing falls as its inverse.
TEST(ElasticModel, ConvergesToTheRigidModelAsTheStiffnessRises) {
  const std::vector<std::string> cross_level = {"irregularity.fra_class=4", "irregularity.alignment=false",
                                                "irregularity.profile=false", "irregularity.gauge=false"};
  for (const auto& [irregular, N_from] : {std::pair{std::vector<std::string>{}, 0.0}, std::pair{cross_level, 0.02}}) {
    const io::Case rc = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", irregular);
    const dynamics::WheelsetModel rigid(rc.model, rc.geometry, rc.track);
    solve::SimulationOptions o = rc.simulation;
    o.end_time = 0.7;
    o.output_interval = 1e-3;
    o.integrator.rtol = 1e-9;
    o.integrator.atol.assign(5, 1e-12);
    std::vector<double> yr, Nr;
    solve::simulate(rigid, rc.initial, o, [&](const solve::Sample& s) {
      yr.push_back(s.x[dynamics::kY]);
      Nr.push_back(s.e.contact[0].N);
    });
    std::vector<double> dy, dN;
    for (double k : {1.0, 10.0, 100.0}) {
      std::vector<std::string> set = irregular;
      set.push_back(fmt::format("contact.stiffness_scale={}", k));
      const io::Case c = paper_case(set);
      const ElasticModel model = model_of(c);
      const auto s = run(model, solve::elastic_initial_vector(model, c.initial), 0.7, 1e-3, 1e-9);
      ASSERT_EQ(s.size(), yr.size());
      double my = 0, mN = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        my = std::max(my, std::abs(s[i].x[dynamics::eY] - yr[i]));
        if (s[i].t >= N_from) mN = std::max(mN, std::abs(s[i].e.N[0] - Nr[i]));
        EXPECT_EQ(s[i].e.patches, 2);  // one tread patch per wheel throughout
      }
      dy.push_back(my);
      dN.push_back(mN);
    }
    const std::string what = irregular.empty() ? "smooth" : "cross level";
    EXPECT_LT(dy[0], irregular.empty() ? 5e-6 : 2e-5) << what;
    EXPECT_LT(dN[0], 1e-3 * rigid.axle_load()) << what;
    for (int i = 0; i < 2; ++i) {
      const double rate = std::log10(dy[i] / dy[i + 1]);  // per decade of stiffness
      EXPECT_NEAR(rate, 2.0 / 3.0, 0.1) << what << ", y, decade " << i;
      if (irregular.empty())
        EXPECT_GT(dN[i] / dN[i + 1], 2.0) << what << ", N, decade " << i;
      else  // each knot of the splined irregularity rings the contact (see above): stiffness^(-1/3)
        EXPECT_NEAR(std::log10(dN[i] / dN[i + 1]), 1.0 / 3.0, 0.1) << what << ", N, decade " << i;
    }
  }
}

// The flange-limited limit cycle at 30 m/s (300 m from y = 7 mm): its amplitude converges to the rigid model's 8 mm
// (the flange clearance) as the stiffness rises (measured: 8.059, 8.027, 8.011 mm at x1, x10, x100). Its frequency
// stays 0.8 % above the rigid model's 1.956 Hz (1.974, 1.972, 1.972 Hz): the elastic strike rebounds (e = 0.5) where
// the rigid one is plastic. The peak L/V of the strikes does not converge (0.76, 1.7, 2.3): an impact's force peak
// is set by the contact's stiffness, which the rigid model cannot give.
TEST(ElasticModel, FlangeLimitedLimitCycleConvergesToTheRigidAmplitude) {
  std::vector<double> excess;
  for (double k : {1.0, 10.0, 100.0}) {
    const io::Case c = paper_case({fmt::format("contact.stiffness_scale={}", k), "initial.y=0.007"});
    solve::SimulationOptions o = c.simulation;
    o.end_time = 300.0 / c.model.speed;
    const analysis::LimitCycleResult r = analysis::limit_cycle(model_of(c), c.initial, o);
    ASSERT_EQ(r.verdict.outcome, analysis::CycleOutcome::limit_cycle) << r.verdict.message;
    EXPECT_NEAR(r.verdict.frequency, 1.97, 0.01);
    excess.push_back(r.verdict.amplitude - 0.008);
  }
  EXPECT_GT(excess[0], 0);
  EXPECT_LT(excess[0], 1e-4);
  EXPECT_LT(excess[1], 0.7 * excess[0]);
  EXPECT_LT(excess[2], 0.7 * excess[1]);
}

// Track irregularities (docs/model.md §5.10) on the elastic contact: the paper's 30 m/s case runs on FRA class 4 and
// class 6 track (class 4 the rougher: larger lateral forces; its run needs the integrator's restart after a stage
// that left the model's domain, in flight after a flange strike), zero amplitude gives the smooth run to the last
// bit, and the rigid model refuses gauge (and takes the other three).
TEST(ElasticModel, RunsOnFraTrackAndZeroAmplitudeIsTheSmoothRun) {
  auto run = [](std::vector<std::string> set) {
    set.push_back("simulation.end_time=1.0");
    const io::Case c = paper_case(set);
    const ElasticModel m(c.model, c.profiles, c.track);
    std::vector<double> ys;
    const solve::ElasticResult r = solve::simulate_elastic(m, solve::elastic_initial_vector(m, c.initial), c.simulation,
                                                           [&](const solve::ElasticSample& s) { ys.push_back(s.x[0]); });
    return std::pair{r, ys};
  };
  const auto [smooth, y_smooth] = run({});
  const auto [zero, y_zero] = run({"irregularity.fra_class=4", "irregularity.scale=0"});
  EXPECT_EQ(y_zero, y_smooth);  // bit for bit
  const auto [c6, y6] = run({"irregularity.fra_class=6"});
  const auto [c4, y4] = run({"irregularity.fra_class=4"});
  ASSERT_EQ(c6.termination, solve::Termination::end_time) << c6.message;
  ASSERT_EQ(c4.termination, solve::Termination::end_time) << c4.message;
  EXPECT_NE(y6, y_smooth);
  EXPECT_GT(std::max(c4.max_LV[0], c4.max_LV[1]), std::max(smooth.max_LV[0], smooth.max_LV[1]));
  const std::string file = WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml";
  const io::Case rigid = io::read_case(file, {"irregularity.fra_class=4"});
  try {
    const dynamics::WheelsetModel m(rigid.model, rigid.geometry, rigid.track);
    FAIL() << "the rigid model took gauge";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not gauge"), std::string::npos) << e.what();
  }
  const io::Case no_gauge = io::read_case(file, {"irregularity.fra_class=4", "irregularity.gauge=false"});
  EXPECT_NO_THROW(dynamics::WheelsetModel(no_gauge.model, no_gauge.geometry, no_gauge.track));
}

// The cross level rolls the track frame (docs/model.md §5.10): in flight, with no force but gravity, the wheelset's
// absolute motion is a free fall whatever the frame does. Elastic contact, cross level 5 mm sin(2 pi s / 3 m) at
// 30 m/s (10 Hz, 3.3 mrad, the frame's roll acceleration 13 rad/s^2: without the frame's inertial forces the cg
// would leave the parabola by millimetres in these 60 ms), the wheelset 8 mm above its rest height and rising.
// The absolute position of the cg (the frame's origin does not move but along the track) is a straight line
// laterally and a parabola of acceleration -g vertically; the absolute roll phi + theta changes at a constant rate
// (here, from the start chosen, the cg neither moves laterally nor rolls in absolute terms).
TEST(Irregularity, InFlightUnderARollingTrackTheWheelsetFallsFreely) {
  io::Case c = paper_case({"loads.cg_vertical=0", "simulation.speed=30"});
  std::vector<double> s, zero;
  std::array<std::vector<double>, 2> lat, vert;
  for (int i = 0; i <= 400; ++i) {
    s.push_back(0.01 * i);
    const double cl = 5e-3 * std::sin(2 * kPi * s.back() / 3.0);
    vert[0].push_back(0.5 * cl);
    vert[1].push_back(-0.5 * cl);
  }
  lat = {std::vector<double>(s.size(), 0.0), std::vector<double>(s.size(), 0.0)};
  c.track.set_irregularity(track::Irregularity::from_samples(s, lat, vert, "test"));
  const ElasticModel model = model_of(c);
  std::vector<double> x0 = solve::elastic_rest_state(model, 0.0, 0.0);
  const double T = 0.06, r0 = model.nominal_radius(), b = c.track.rail_centre_spacing();
  // At rest in absolute terms but for a vertical velocity: the frame rolls at theta' = V c'(0) / b_c.
  const double theta_rate = 30 * c.track.cross_level_roll(0).d;
  x0[dynamics::eZ] += 0.008;
  x0[dynamics::eZd] = 0.3;
  x0[dynamics::eYd] = (r0 + x0[dynamics::eZ]) * theta_rate;
  x0[dynamics::ePhid] = -theta_rate;
  const auto samples = run(model, x0, T, 1e-3, 1e-10);
  ASSERT_GT(samples.size(), 50u);
  std::vector<double> t, Y, Z, roll;
  for (const auto& p : samples) {
    ASSERT_GT(std::min(p.e.height[0], p.e.height[1]), 0) << "contact at t = " << p.t;
    const double theta = c.track.cross_level_roll(30 * p.t).angle;
    EXPECT_NEAR(theta, 5e-3 * std::sin(2 * kPi * 30 * p.t / 3.0) / b, 1e-7);
    const double y = p.x[dynamics::eY], h = r0 + p.x[dynamics::eZ];
    t.push_back(p.t);
    Y.push_back(y * std::cos(theta) - h * std::sin(theta));
    Z.push_back(y * std::sin(theta) + h * std::cos(theta));
    roll.push_back(p.x[dynamics::ePhi] + theta);
  }
  // Second differences over equal steps: a straight line gives 0, the parabola -g dt^2.
  const double dt = t[1] - t[0];
  double dY = 0, dZ = 0, dR = 0, excursion = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    dY = std::max(dY, std::abs(Y[i + 1] - 2 * Y[i] + Y[i - 1]) / (dt * dt));
    dZ = std::max(dZ, std::abs((Z[i + 1] - 2 * Z[i] + Z[i - 1]) / (dt * dt) + dynamics::gravity));
    dR = std::max(dR, std::abs(roll[i + 1] - 2 * roll[i] + roll[i - 1]) / (dt * dt));
    excursion = std::max(excursion, std::abs(samples[i].x[dynamics::eY]));
  }
  EXPECT_LT(dY, 1e-3) << "m/s^2";
  EXPECT_LT(dZ, 1e-3) << "m/s^2";
  EXPECT_LT(dR, 1e-3) << "rad/s^2";
  EXPECT_GT(excursion, 1e-3);  // the frame's roll moved the wheelset in its coordinates
}

// One run of a case on the rigid or the elastic contact: per sample t, y, psi, phi (relative to the rails) and the
// left wheel's normal force.
struct RunRow {
  double t, y, psi, phi, N_left;
};
std::vector<RunRow> run_rows(const io::Case& c) {
  std::vector<RunRow> out;
  if (c.model.contact.normal == "rigid") {
    const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
    solve::simulate(m, c.initial, c.simulation, [&](const solve::Sample& p) {
      out.push_back({p.t, p.x[dynamics::kY], p.x[dynamics::kPsi], p.e.g.phi, p.e.contact[0].N});
    });
  } else {
    const ElasticModel m(c.model, c.profiles, c.track);
    const auto record = [&](const solve::ElasticSample& p) {
      out.push_back({p.t, p.x[dynamics::eY], p.x[dynamics::ePsi], p.x[dynamics::ePhi], p.e.N[0]});
    };
    solve::simulate_elastic(m, solve::elastic_initial_vector(m, c.initial), c.simulation, record);
  }
  return out;
}

// A constant cross level c tilts the rails by theta = c / b_c: the weight and the (vertical) cg load then push the
// wheelset across the rail plane with (P + m g) sin(theta), as a lateral load of that size on level rails does.
// Rigid and elastic contact, c = 6 mm (theta = 4 mrad, 390 N), the paper's run from y = 6 mm for 0.5 s; what
// remains is the cos(theta) of the vertical loads (8e-6 of them, 0.36 N of N). Integrated at rtol 1e-9, so that
// the runs compare the physics and not their integration errors (at the default 1e-6 the elastic N differed by
// 1.0 N with RKF45, 1.4 N with Cash-Karp). Measured: 6.7e-9 m in y, 2.9e-9 rad in yaw, 4.6e-10 rad in roll, 0.36 N
// in N (rigid and elastic alike), against the tilt's 75 um.
TEST(Irregularity, AConstantCrossLevelIsALateralLoad) {
  const double c = 6e-3, T = 0.5;
  for (const char* normal : {"rigid", "elastic"}) {
    std::vector<std::string> set = {fmt::format("contact.normal=\"{}\"", normal), "simulation.speed=30",
                                    fmt::format("simulation.end_time={}", T), "simulation.output_interval=0.01",
                                    "simulation.rtol=1e-9", "simulation.atol=1e-11"};
    const io::Case plain = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", set);
    const double theta = c / plain.track.rail_centre_spacing();
    const double W = plain.model.loads.cg_vertical + plain.model.inertia.mass * dynamics::gravity;
    set.push_back(fmt::format("loads.lateral_force={:.17g}", -W * std::sin(theta)));
    const io::Case level = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", set);
    io::Case tilted = plain;
    std::vector<double> s = {-1, 0, 100, 200};
    std::array<std::vector<double>, 2> lat, vert;
    for (auto& l : lat) l.assign(s.size(), 0.0);
    vert[0].assign(s.size(), 0.5 * c);
    vert[1].assign(s.size(), -0.5 * c);
    tilted.track.set_irregularity(track::Irregularity::from_samples(s, lat, vert, "test"));
    const auto a = run_rows(level), b = run_rows(tilted), p = run_rows(plain);
    ASSERT_EQ(a.size(), b.size()) << normal;
    ASSERT_EQ(p.size(), b.size()) << normal;
    double dy = 0, dpsi = 0, dphi = 0, dN = 0, effect = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      dy = std::max(dy, std::abs(b[i].y - a[i].y));
      dpsi = std::max(dpsi, std::abs(b[i].psi - a[i].psi));
      dphi = std::max(dphi, std::abs(b[i].phi - a[i].phi));
      dN = std::max(dN, std::abs(b[i].N_left - a[i].N_left));
      effect = std::max(effect, std::abs(b[i].y - p[i].y));
    }
    EXPECT_LT(dy, 1e-8) << normal;
    EXPECT_LT(dpsi, 1e-8) << normal;
    EXPECT_LT(dphi, 1e-8) << normal;
    EXPECT_LT(dN, 0.5) << normal;
    EXPECT_GT(effect, 1e-5) << normal;  // the tilt moves the wheelset
  }
}

// The creepages are the wheel's velocity relative to the rail's material, which an irregularity does not move: on a
// straight track laid at a small angle theta to the design direction (alignment a = theta s) a wheelset that
// starts along it runs as on the design track, turned by theta. Rigid and elastic contact. Measured over 0.5 s of the
// 6 mm motion: 9.3e-6 / 9.5e-6 m in y and 5.5e-6 / 5.6e-6 rad in yaw (rigid / elastic), first order in theta: the
// contact geometry is evaluated at the absolute yaw, not at the yaw relative to the rail (psi - a'), docs/model.md
// §5.10. Subtracting the irregularity's rate V a' from the creepage velocity (as before this test) gives a lateral
// creepage -theta, about 8 kN of creep force here: far outside these bounds.
TEST(Irregularity, AStraightTrackAtAnAngleIsTheSmoothTrackTurned) {
  const double theta = 1e-3, T = 0.5;
  for (const char* normal : {"rigid", "elastic"}) {
    std::vector<std::string> set = {fmt::format("contact.normal=\"{}\"", normal), "simulation.speed=30",
                                    fmt::format("simulation.end_time={}", T), "simulation.output_interval=0.01"};
    io::Case smooth = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml", set);
    io::Case turned = smooth;
    std::vector<double> s = {-1, 0, 100, 200};
    std::array<std::vector<double>, 2> lat, vert;
    for (auto& l : lat) for (double si : s) l.push_back(theta * si);
    for (auto& v : vert) v.assign(s.size(), 0.0);
    turned.track.set_irregularity(track::Irregularity::from_samples(s, lat, vert, "test"));
    const auto a = run_rows(smooth), b = run_rows(turned);
    ASSERT_EQ(a.size(), b.size()) << normal;
    double dy = 0, dpsi = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      dy = std::max(dy, std::abs(b[i].y - theta * 30 * b[i].t - a[i].y));
      dpsi = std::max(dpsi, std::abs(b[i].psi - theta - a[i].psi));
    }
    EXPECT_LT(dy, 2e-5) << normal;
    EXPECT_LT(dpsi, 1e-5) << normal;
  }
}

// A short dip of both rails (a raised cosine 0.15 m long at s = 10 m) at 30 m/s: the rigid model's normal forces
// follow the rails' vertical acceleration at once, and no state carries it, so the error test does not see the
// dip. Without a limit from the track the 6 ms steps stepped over it: 60 um deep, the run ended at its end time
// with its smallest normal force 936 N, where steps of at most 0.1 ms find the left wheel lifting at t = 0.333489
// s; 50 um deep, its smallest normal force was 6519 N against 6110 N. With the steps limited by
// WheelsetModel::track_step (measured): the lift at the same time to 1e-6 s, and 6110 N to 1 N (79 and 160 steps
// against the reference's 3346 and 5029).
TEST(Irregularity, AShortDipOfTheRailsIsNotSteppedOver) {
  auto with_dip = [](double depth, double max_step) {
    io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml",
                               {"simulation.speed=30", "simulation.end_time=0.5", "initial.y=0.001",
                                fmt::format("simulation.max_step={}", max_step)});
    const double s0 = 10, L = 0.15;
    std::vector<double> s = {-1};
    for (double x = 0; x < 9.8; x += 0.5) s.push_back(x);
    for (int i = 0; i <= 120; ++i) s.push_back(9.8 + 0.005 * i);
    for (double x = 10.8; x < 20.1; x += 0.5) s.push_back(x);
    std::array<std::vector<double>, 2> lat, vert;
    for (double x : s) {
      const double u = (x - s0) / L;
      const double v = u >= 0 && u <= 1 ? -0.5 * depth * (1 - std::cos(2 * std::numbers::pi * u)) : 0.0;
      for (int r = 0; r < 2; ++r) {
        lat[r].push_back(0.0);
        vert[r].push_back(v);
      }
    }
    c.track.set_irregularity(track::Irregularity::from_samples(s, lat, vert, "a dip"));
    const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
    return solve::simulate(m, c.initial, c.simulation, [](const solve::Sample&) {});
  };
  const solve::SimulationResult lift = with_dip(60e-6, 0), lift_ref = with_dip(60e-6, 1e-4);
  ASSERT_EQ(lift_ref.termination, solve::Termination::wheel_lift);
  EXPECT_EQ(lift.termination, solve::Termination::wheel_lift);
  EXPECT_NEAR(lift.t_end, lift_ref.t_end, 1e-5);
  const solve::SimulationResult dip = with_dip(50e-6, 0), dip_ref = with_dip(50e-6, 1e-4);
  ASSERT_EQ(dip_ref.termination, solve::Termination::end_time);
  EXPECT_EQ(dip.termination, solve::Termination::end_time);
  EXPECT_NEAR(dip.min_N[0], dip_ref.min_N[0], 100.0);  // 2 % of the static wheel load
}

}  // namespace
}  // namespace wheelset
