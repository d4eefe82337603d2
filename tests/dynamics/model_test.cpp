// Reference problems for the non-linear wheelset model, on the exact cone-on-knife-edge
// geometry of cone_knife_edge.hpp.
#include "wheelset/dynamics/model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "dynamics/cone_knife_edge.hpp"
#include "test_util.hpp"
#include "wheelset/solve/simulate.hpp"

namespace wheelset::dynamics {
namespace {

using test::near_rel;
constexpr double lambda = 0.05, r0 = 0.42, a0 = 0.75;

std::shared_ptr<const GeometrySource> cone() { return std::make_shared<test::ConeOnKnifeEdges>(lambda, r0, a0); }

ModelConfig table1(double speed) {
  ModelConfig c;  // defaults: Haque et al. Table 1, cg load 72,280 N, MVJ, mu 0.375
  c.speed = speed;
  return c;
}

std::vector<solve::Sample> run(const WheelsetModel& m, const solve::InitialState& s0, double end, double dt = 1e-3,
                               double rtol = 1e-8, solve::SimulationResult* res = nullptr) {
  solve::SimulationOptions o;
  o.end_time = end;
  o.output_interval = dt;
  o.integrator.rtol = rtol;
  o.integrator.atol = std::vector<double>(static_cast<std::size_t>(m.state_size()), 1e-12);
  std::vector<solve::Sample> out;
  const auto r = solve::simulate(m, s0, o, [&](const solve::Sample& s) { out.push_back(s); });
  if (res) *res = r;
  EXPECT_EQ(r.termination, solve::Termination::end_time) << r.message;
  return out;
}

TEST(ConeReference, ExactConstraintMatchesTheClosedForms) {
  // docs/model.md §12.4 (E1, E4): phi' = lambda/(a - lambda r0); z'' = 2 phi' + phi'^2 (r0 + lambda a);
  // z_psipsi = -tan(d0)(a - r0 tan(d0)).
  test::ConeOnKnifeEdges g(lambda, r0, a0);
  ConstraintGeometry c;
  g.at(0, 0, c);
  const double phi1 = lambda / (a0 - lambda * r0);
  EXPECT_TRUE(near_rel(c.phi_y, phi1, 1e-6));
  EXPECT_TRUE(near_rel(c.z_yy, 2 * phi1 + phi1 * phi1 * (r0 + lambda * a0), 1e-4));
  EXPECT_TRUE(near_rel(c.z_psipsi, -lambda * (a0 - r0 * lambda), 1e-4));
  EXPECT_NEAR(c.z, 0, 1e-15);
  EXPECT_NEAR(c.z_y, 0, 1e-9);
}

TEST(WheelsetModel, CentredWheelsetStaysPut) {
  const WheelsetModel m(table1(30), cone());
  const auto out = run(m, {}, 0.5, 0.01);
  for (const auto& s : out) {
    EXPECT_NEAR(s.x[kY], 0, 1e-12);
    EXPECT_NEAR(s.x[kPsi], 0, 1e-12);
  }
  // The spin moments of the two coned contacts have axle components of the same sign (spin resistance), so the
  // spin settles at a tiny steady slip instead of exactly V/r0.
  EXPECT_LT(std::abs(out.back().x[kBeta]), 1e-5 * 30 / r0);
  EXPECT_NEAR(out.back().x[kBeta], out[out.size() - 2].x[kBeta], 1e-9);
  // Static balance: each wheel carries half the axle load (normal forces nearly vertical).
  const Evaluation& e = out.back().e;
  EXPECT_TRUE(near_rel(e.V[0], 0.5 * m.axle_load(), 1e-9));
  EXPECT_TRUE(near_rel(e.V[1], 0.5 * m.axle_load(), 1e-9));
}

TEST(WheelsetModel, FrictionlessWheelsetConservesEnergy) {
  // mu = 0, no external forces but the cg load and gravity; a yaw spring suppresses the divergent yaw mode of the
  // free frictionless wheelset (docs/model.md §12.13, E2), and its energy is counted.
  ModelConfig c = table1(30);
  c.contact.mu_tread = c.contact.mu_flange = 0;
  c.suspension.enabled = true;
  c.suspension.longitudinal_stiffness = 2e5;
  c.suspension.half_spacing = 1.0;
  const WheelsetModel m(c, cone());
  const auto out = run(m, {0.005, 0, 0.002, 0, 0}, 1.5, 0.005, 1e-10);
  const double E0 = out.front().e.energy;
  double swing = 0, drift = 0;
  for (const auto& s : out) {
    const double T = 0.5 * c.inertia.mass * s.x[kYd] * s.x[kYd];
    swing = std::max(swing, T);
    drift = std::max(drift, std::abs(s.e.energy - E0));
  }
  // Gravitational stiffness W z'' = 12.5 kN/m at 5 mm stores 0.16 J: the swing must be of that order.
  ASSERT_GT(swing, 0.1);
  EXPECT_LT(drift, 1e-6 * swing) << "energy drift " << drift << " J against a kinetic swing of " << swing << " J";
}

TEST(WheelsetModelSlow, MirroredInitialConditionsGiveMirroredResponses) {
  const WheelsetModel m(table1(20), cone());
  const auto p = run(m, {0.004, 0, 0.001, 0, 0}, 1.0, 0.01);
  const auto n = run(m, {-0.004, 0, -0.001, 0, 0}, 1.0, 0.01);
  ASSERT_EQ(p.size(), n.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k].x[kY], -n[k].x[kY], 1e-9);
    EXPECT_NEAR(p[k].x[kPsi], -n[k].x[kPsi], 1e-9);
    EXPECT_NEAR(p[k].e.contact[0].N, n[k].e.contact[1].N, 1e-6 * m.axle_load());
  }
}

// Frequency of y(t) from its zero up-crossings (linear interpolation), over the samples given.
double frequency_of(const std::vector<solve::Sample>& out) {
  std::vector<double> up;
  for (std::size_t k = 1; k < out.size(); ++k) {
    const double a = out[k - 1].x[kY], b = out[k].x[kY];
    if (a < 0 && b >= 0) up.push_back(out[k - 1].t + (out[k].t - out[k - 1].t) * (-a) / (b - a));
  }
  if (up.size() < 2) return 0;
  return static_cast<double>(up.size() - 1) / (up.back() - up.front());
}

TEST(WheelsetModelSlow, SmallTreadOscillationsHaveTheKlingelFrequency) {
  // Klingel: f = V/(2 pi) sqrt(lambda_e/(a r0)) with the effective conicity lambda_e = lambda a/(a - lambda r0)
  // (docs/model.md §12.4, E5) = 1.9295 Hz at 30 m/s. Klingel ignores inertia, gravitational stiffness and spin creep;
  // the reference prototype's linearised full model gives 1.90 Hz (1.5% lower; docs/model.md §12.15). Tolerance: 3%.
  const WheelsetModel m(table1(30), cone());
  const auto out = run(m, {0.0005, 0, 0, 0, 0}, 2.5, 0.002, 1e-8);
  const double lambda_e = lambda * a0 / (a0 - lambda * r0);
  const double fK = 30 / (2 * std::numbers::pi) * std::sqrt(lambda_e / (a0 * r0));
  EXPECT_TRUE(near_rel(frequency_of(out), fK, 0.03));
}

}  // namespace
}  // namespace wheelset::dynamics

namespace wheelset::dynamics {
namespace {

TEST(WheelsetModelSlow, HalvingTheTolerancesChangesTheMotionByLessThanAMicrometre) {
  const WheelsetModel m(table1(20), cone());
  const auto a = run(m, {0.004, 0, 0.001, 0, 0}, 1.0, 0.01, 1e-7);
  const auto b = run(m, {0.004, 0, 0.001, 0, 0}, 1.0, 0.01, 0.5e-7);
  ASSERT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k].x[kY] - b[k].x[kY]));
  EXPECT_LT(d, 1e-6);  // against an amplitude of 4 mm
}

// The frictionless flexible-rail run of the test below, on the geometry `g`; returns the energy drift relative to
// the kinetic swing, and checks that the rails moved differently.
double flexible_energy_drift(std::shared_ptr<const GeometrySource> g) {
  // As above, with each rail a lateral mass-spring (no damping) and the exact constraint of each wheel on its own
  // rail (docs/model.md §12.5 option (b)): the two rails deflect unequally, so this checks the per-side constraint
  // terms and the rail rows of the normal-force system. Energy includes the rails' kinetic and spring energy.
  ModelConfig c = table1(30);
  c.contact.mu_tread = c.contact.mu_flange = 0;
  c.suspension.enabled = true;
  c.suspension.longitudinal_stiffness = 2e5;
  c.rails.flexible = true;
  c.rails.mass = 200;
  c.rails.stiffness = 2e7;
  c.rails.damping = 0;
  const WheelsetModel m(c, std::move(g));
  const auto out = run(m, {0, 0.015, 0, 0, 0}, 0.25, 0.005, 1e-10);  // 0.2 J of lateral kinetic energy
  const double E0 = out.front().e.energy;
  double swing = 0, drift = 0, rail_difference = 0;
  for (const auto& s : out) {
    swing = std::max(swing, 0.5 * c.inertia.mass * s.x[kYd] * s.x[kYd]);
    drift = std::max(drift, std::abs(s.e.energy - E0));
    rail_difference = std::max(rail_difference, std::abs(s.x[kRailL] - s.x[kRailR]));
  }
  EXPECT_GT(swing, 0.1);
  EXPECT_GT(rail_difference, 1e-5);  // the rails do move differently (option (a) drifted 1.0 J here)
  return drift / swing;
}

// A geometry that knows only the rigid constraint: flexible rails get the default per-side combination
// (combine_sides), as a contact table does.
class RigidOnly final : public GeometrySource {
 public:
  explicit RigidOnly(std::shared_ptr<const GeometrySource> g) : g_(std::move(g)) {}
  void at(double y, double psi, ConstraintGeometry& out) const override { g_->at(y, psi, out); }
  GeometryLimits limits() const override { return g_->limits(); }
  double nominal_radius() const override { return g_->nominal_radius(); }

 private:
  std::shared_ptr<const GeometrySource> g_;
};

// A geometry whose per-side solve reports failure: on flexible rails the evaluation fails (the integrator then
// retries with a smaller step) instead of going on with an unsolved constraint; rigid rails do not use it.
class PerSideSolveFails final : public GeometrySource {
 public:
  void at(double y, double psi, ConstraintGeometry& out) const override { cone_.at(y, psi, out); }
  void at_relative(double uL, double uR, double psi, RelativeConstraint& out, int fixed_side, double fixed_y,
                   const HeldBranches* held) const override {
    GeometrySource::at_relative(uL, uR, psi, out, fixed_side, fixed_y, held);
    out.converged = false;
  }
  GeometryLimits limits() const override { return {}; }
  double nominal_radius() const override { return r0; }

 private:
  test::ConeOnKnifeEdges cone_{lambda, r0, a0};
};

TEST(WheelsetModel, AnUnsolvedPerSideConstraintFailsTheEvaluation) {
  ModelConfig c = table1(20);
  const auto geometry = std::make_shared<PerSideSolveFails>();
  std::vector<double> x(9, 0.0), dx(9);
  x[kY] = 0.002;
  Evaluation e;
  double N[3] = {4e4, 4e4, 0};
  EXPECT_TRUE(WheelsetModel(c, geometry).evaluate(0, x.data(), dx.data(), e, N));
  c.rails.flexible = true;
  c.rails.mass = 200;
  c.rails.stiffness = 2e7;
  EXPECT_FALSE(WheelsetModel(c, geometry).evaluate(0, x.data(), dx.data(), e, N));
  EXPECT_FALSE(e.converged);
}

TEST(WheelsetModelSlow, FrictionlessWheelsetOnFlexibleRailsConservesEnergy) {
  // The exact constraint of each wheel on its own rail: conserved to the integrator's tolerance (measured 1e-7).
  EXPECT_LT(flexible_energy_drift(cone()), 1e-6);
}

TEST(WheelsetModelSlow, FlexibleRailsFromTheRigidConstraintNearlyConserveEnergy) {
  // What a contact table gives: the per-side construction from the rigid constraint (combine_sides with the
  // rolling shift). Its gradients are off by up to 2e-4 (tests/dynamics/flexible_geometry_test.cpp), so the
  // normal forces do a little work: measured 2.0e-5 of the kinetic swing (with a fixed contact distance a instead
  // of each sample's a_i 1.6e-3; without the rolling shift 0.19; option (a) of docs/model.md §12.5, both rails
  // displaced together, 6). Bound: 1e-4.
  EXPECT_LT(flexible_energy_drift(std::make_shared<RigidOnly>(cone())), 1e-4);
}

// The cone with declared contact jumps at +-y_j where the geometry has none: the crossings are events with a
// plastic impact onto "the other side", which here is the same constraint, so nothing may change.
class ConeWithFalseJumps final : public GeometrySource {
 public:
  ConeWithFalseJumps(std::vector<double> left = {0.001}, std::vector<double> right = {-0.001})
      : jumps_{std::move(left), std::move(right)} {}
  void at(double y, double psi, ConstraintGeometry& out) const override { cone_.at(y, psi, out); }
  GeometryLimits limits() const override {
    GeometryLimits l;
    l.other_jumps[0] = jumps_[0];
    l.other_jumps[1] = jumps_[1];
    return l;
  }
  const std::vector<double>& jumps(int side) const override { return jumps_[side]; }
  double nominal_radius() const override { return r0; }

 private:
  test::ConeOnKnifeEdges cone_{lambda, r0, a0};
  std::vector<double> jumps_[2];
};

TEST(WheelsetModelSlow, CrossingAContactJumpOfASmoothConstraintChangesNothing) {
  const WheelsetModel plain(table1(20), cone()), jumps(table1(20), std::make_shared<ConeWithFalseJumps>());
  solve::SimulationResult ra, rb;
  const auto a = run(plain, {0.004, 0, 0.001, 0, 0}, 1.0, 0.01, 1e-8, &ra);
  const auto b = run(jumps, {0.004, 0, 0.001, 0, 0}, 1.0, 0.01, 1e-8, &rb);
  EXPECT_EQ(ra.tread_jumps, 0);
  EXPECT_GE(rb.tread_jumps, 4);  // y swings through +-1 mm at least twice
  EXPECT_LT(rb.impact_energy, 1e-9);
  ASSERT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k].x[kY] - b[k].x[kY]));
  EXPECT_LT(d, 1e-6);  // the integrator's restarts at the crossings change the error, not the motion
}

TEST(WheelsetModelSlow, AJumpCrossedAndRecrossedWithinOneStepIsLocated) {
  // The growing hunting motion on the cone at 20 m/s (peaks of y 4.7, 5.6 and 6.6 mm in 2 s from 4 mm) at the
  // default tolerances, with a declared jump 20 nm below its first peak: the motion spends 0.7 ms beyond it, the
  // steps there take 3 ms, and the event function is negative at both ends of the step that holds the excursion.
  // The step is taken back (solve::OdeSystem::retry_step) and both crossings are located (without it, 4 of 6).
  const solve::InitialState s0{0.004, 0, 0.001, 0, 0};
  auto simulate = [&](const WheelsetModel& m, double end, double dt, std::vector<double>* y) {
    solve::SimulationOptions o;  // the default integrator options
    o.end_time = end;
    o.output_interval = dt;
    return solve::simulate(m, s0, o, [&](const solve::Sample& s) { if (y) y->push_back(s.x[kY]); });
  };
  std::vector<double> y;
  simulate(WheelsetModel(table1(20), cone()), 0.2, 1e-5, &y);  // the first peak, at 0.076 s (the next at 0.87 s)
  const double first_peak = *std::max_element(y.begin(), y.end());
  const WheelsetModel jumps(table1(20),
                            std::make_shared<ConeWithFalseJumps>(std::vector{first_peak - 2e-8}, std::vector<double>{}));
  const solve::SimulationResult r = simulate(jumps, 2.0, 0.01, nullptr);
  EXPECT_EQ(r.tread_jumps, 6);  // in and out at each of the three peaks
}

TEST(WheelsetModelSlow, StiffFlexibleRailsApproachRigidRails) {
  ModelConfig c = table1(20);
  const WheelsetModel rigid(c, cone());
  c.rails.flexible = true;
  c.rails.mass = 50;
  c.rails.stiffness = 5e8;
  c.rails.damping = 2e5;
  const WheelsetModel flex(c, cone());
  const auto a = run(rigid, {0.004, 0, 0, 0, 0}, 0.5, 0.01, 1e-8);
  const auto b = run(flex, {0.004, 0, 0, 0, 0}, 0.5, 0.01, 1e-8);
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k].x[kY] - b[k].x[kY]));
  EXPECT_LT(d, 0.01 * 0.004);
}

}  // namespace
}  // namespace wheelset::dynamics
