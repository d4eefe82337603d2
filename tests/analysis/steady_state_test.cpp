// Steady state: cross-checks against the time integration and reference cases (docs/model.md §6, §12.16 checks 3, 5).
#include "wheelset/analysis/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/cone_knife_edge.hpp"
#include "test_util.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"

namespace wheelset::analysis {
namespace {

using dynamics::ModelConfig;
using dynamics::WheelsetModel;
constexpr double r0 = 0.42, a0 = 0.75;

std::shared_ptr<const dynamics::GeometrySource> cone(double lambda) {
  return std::make_shared<test::ConeOnKnifeEdges>(lambda, r0, a0, 1.52e-4, 1.09e-4);
}

TEST(SteadyState, ASteadyStateStaysPutWhenIntegratedInTime) {
  ModelConfig c;
  c.speed = 20;
  const WheelsetModel m(c, cone(0.05));
  const SteadyState s = steady_state(m, {0.003, 0.002, 0});
  ASSERT_TRUE(s.converged) << s.message;
  // Apply the required force and moment and start at rest in that position with the equilibrium spin.
  c.loads.lateral_force = s.required_lateral_force;
  c.loads.yaw_moment = s.required_yaw_moment;
  const WheelsetModel held(c, cone(0.05));
  solve::SimulationOptions o;
  o.end_time = 0.3;
  o.output_interval = 0.01;
  o.integrator.rtol = 1e-10;
  o.integrator.atol.assign(5, 1e-13);
  double max_dev = 0;
  const auto r = solve::simulate(held, {0.003, 0, 0.002, 0, s.beta}, o, [&](const solve::Sample& p) {
    max_dev = std::max({max_dev, std::abs(p.x[dynamics::kY] - 0.003), std::abs(p.x[dynamics::kPsi] - 0.002)});
  });
  EXPECT_EQ(r.termination, solve::Termination::end_time);
  EXPECT_LT(max_dev, 1e-9);  // the free wheelset is unstable here (hunting); roundoff grows only to this level
}

TEST(SteadyState, CylindricalWheelsInFullLateralSlipGiveUnitNormalisedLateralForce) {
  ModelConfig c;
  c.speed = 20;
  const WheelsetModel m(c, cone(0.0));
  const double psi = 0.02;  // lateral creepage -0.02: u = f22 |eta| / (mu N) ~ 10, fully saturated
  const SteadyState s = steady_state(m, {0.0, psi, 0});
  ASSERT_TRUE(s.converged) << s.message;
  // The saturated force lies along the axle, so its track-lateral part is mu W cos(psi) -> mu W.
  EXPECT_NEAR(std::abs(s.lateral_force_norm), std::cos(psi), 1e-6);
  EXPECT_NEAR(std::abs(s.lateral_force_norm), 1.0, 1e-3);
  // The spin equilibrium removes the longitudinal creepage: the wheel rolls at V cos(psi) along its heading.
  EXPECT_NEAR(s.beta, 20 * (std::cos(psi) - 1) / r0, 1e-8);
}

TEST(SteadyState, CylindricalWheelsInFullYawSlipGiveUnitNormalisedYawMoment) {
  // Pure yaw rotation psid = 2 rad/s at 20 m/s: longitudinal creepages -+ a psid / V = -+0.075, saturated.
  ModelConfig c;
  c.speed = 20;
  const WheelsetModel m(c, cone(0.0));
  std::vector<double> x(5, 0.0), dx(5);
  x[dynamics::kPsid] = 2.0;
  dynamics::Evaluation e;
  double N[3] = {0.5 * m.axle_load(), 0.5 * m.axle_load(), 0.0};
  ASSERT_TRUE(m.evaluate(0, x.data(), dx.data(), e, N));
  EXPECT_NEAR(std::abs(m.normalized_yaw_moment(e)), 1.0, 1e-3);
}

TEST(SteadyState, OnThePureRollingLineOfACurveTheLongitudinalCreepVanishes) {
  // docs/model.md §12.11: a coned wheelset rolls without longitudinal creep at y_pr = a r0 kappa / lambda_e
  // (r_L - r_R = 2 a r0 kappa), where beta_eq ~ 0. The cant-deficiency force is taken by Q.
  const double R = 500, lambda = 0.05;
  ModelConfig c;
  c.speed = 15;
  const track::Track t({{track::Segment::Kind::curve, 1000, R, 0.0}});
  const WheelsetModel m(c, cone(lambda), t);
  const double lambda_e = lambda * a0 / (a0 - lambda * r0);
  const double y_pr = a0 * r0 / (R * lambda_e);
  const SteadyState s = steady_state(m, {y_pr, 0.0, 100});
  ASSERT_TRUE(s.converged) << s.message;
  // Pure rolling to first order: |xi| and r0 beta / V of order (y_pr)^2 terms only.
  EXPECT_LT(std::abs(s.e.contact[0].xi), 2e-5);
  EXPECT_LT(std::abs(s.e.contact[1].xi), 2e-5);
  EXPECT_LT(std::abs(s.beta_fraction), 2e-5);
  // Away from it, creep appears with opposite signs on the two wheels.
  const SteadyState off = steady_state(m, {0.0, 0.0, 100});
  EXPECT_GT(std::abs(off.e.contact[0].xi), 5e-4);
  EXPECT_LT(off.e.contact[0].xi * off.e.contact[1].xi, 0);
}

// Two-point contact (tread + flange) on rigid rails, docs/model.md §6 and §12.10: the paper's free wheelset (AAR 1:20
// on 136RE, 72,280 N at the cg, 30 m/s), y locked at the contact jump, Q_in given, Newton on (beta, M).
const io::Case& haque() {
  static const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  return c;
}

WheelsetModel haque_model(const track::Track& t = {}) { return WheelsetModel(haque().model, haque().geometry, t); }

SteadyInput two_point(int wheel, double psi, double Q, double station = 0) {
  SteadyInput in;
  in.psi = psi;
  in.station = station;
  in.contact = wheel == 0 ? dynamics::ContactMode::two_point_left : dynamics::ContactMode::two_point_right;
  in.lateral_force = Q;
  return in;
}

double jump(const WheelsetModel& m, int wheel) {
  return wheel == 0 ? m.geometry().limits().flange_onset_left : m.geometry().limits().flange_onset_right;
}

TEST(SteadyStateTwoPoint, WithTheTreadSideRequiredForceTheFlangeCarriesNothing) {
  // Just on the tread side of the jump the single-point steady state needs Q_req. Two-point contact with Q_in =
  // Q_req must then put nothing on the flange and reproduce the single-point forces, spin and yaw moment.
  const WheelsetModel m = haque_model();
  const double W = m.axle_load();
  for (int wheel : {0, 1})
    for (double psi : {0.0, 0.005, -0.005}) {
      SCOPED_TRACE(::testing::Message() << "wheel " << wheel << ", yaw " << psi);
      const double side = wheel == 0 ? 1.0 : -1.0;
      const SteadyState one = steady_state(m, {jump(m, wheel) - side * 1e-9, psi, 0});
      ASSERT_TRUE(one.converged) << one.message;
      ASSERT_FALSE(one.e.contact[wheel].geometry.flange);
      const SteadyState two = steady_state(m, two_point(wheel, psi, one.required_lateral_force));
      ASSERT_EQ(two.solver.iterations > 0 && two.e.contacts == 3, true) << two.message;
      EXPECT_TRUE(two.e.contact[wheel].geometry.flange);
      EXPECT_FALSE(two.e.contact[2].geometry.flange);
      EXPECT_NEAR(two.e.contact[wheel].N, 0.0, 1e-6 * W);                           // flange
      EXPECT_NEAR(two.e.contact[2].N, one.e.contact[wheel].N, 1e-6 * W);            // tread
      EXPECT_NEAR(two.e.contact[1 - wheel].N, one.e.contact[1 - wheel].N, 1e-6 * W);  // other wheel
      EXPECT_NEAR(two.beta, one.beta, 1e-7);
      EXPECT_NEAR(two.required_yaw_moment, one.required_yaw_moment, 1e-6 * W * m.contact_half_spacing());
      EXPECT_NEAR(two.lateral_force_norm, one.lateral_force_norm, 1e-7);
      EXPECT_NEAR(two.two_point_range[0], one.required_lateral_force, 1e-9 * W);
    }
}

TEST(SteadyStateTwoPoint, MoreLateralForceMovesLoadFromTreadToFlangeLinearly) {
  const WheelsetModel m = haque_model();
  const double W = m.axle_load();
  for (double psi : {0.0, 0.005}) {
    SCOPED_TRACE(::testing::Message() << "yaw " << psi);
    const double Q0 = steady_state(m, two_point(0, psi, 0.0)).two_point_range[0];
    ASSERT_TRUE(std::isfinite(Q0));
    double Nf[4], Nt[4], No[4];
    for (int i = 0; i < 4; ++i) {
      const SteadyState s = steady_state(m, two_point(0, psi, Q0 + 0.05 * W + 0.1 * W * i));
      ASSERT_TRUE(s.converged) << s.message;
      ASSERT_EQ(s.two_point, TwoPointStatus::compressive);
      Nf[i] = s.e.contact[0].N;
      Nt[i] = s.e.contact[2].N;
      No[i] = s.e.contact[1].N;
    }
    // At zero yaw each 0.1 W of lateral force adds the same flange load (second differences < 3 % of the first),
    // a little more than the force itself: the flange takes it at its contact angle, dN_f/dQ ~ 1/sin(delta_f) > 1.
    // With yaw the tread's lateral creep force is saturated and shrinks with the tread load, so the split is only
    // roughly linear (measured slopes 0.72 to 0.84 at 5 mrad): there only the direction and the size are checked.
    const double d1 = Nf[1] - Nf[0];
    if (psi == 0.0) {
      EXPECT_GT(d1, 0.1 * W);
      EXPECT_LT(d1, 0.13 * W);
      for (int i = 1; i < 3; ++i) EXPECT_NEAR(Nf[i + 1] - 2 * Nf[i] + Nf[i - 1], 0.0, 0.03 * d1);
    } else {
      for (int i = 1; i < 4; ++i) {
        EXPECT_GT(Nf[i] - Nf[i - 1], 0.06 * W);
        EXPECT_LT(Nf[i] - Nf[i - 1], 0.13 * W);
      }
    }
    // The tread and the other wheel give up load as the flange takes it (the flange's normal lifts the wheelset).
    for (int i = 1; i < 4; ++i) {
      EXPECT_LT(Nt[i], Nt[i - 1]);
      EXPECT_LT(No[i], No[i - 1]);
    }
  }
}

TEST(SteadyStateTwoPoint, ContactForcesBalanceTheAppliedLoads) {
  // All accelerations zero: sum of the rail-on-wheelset forces + Q_in + the centripetal and gravity terms = 0.
  for (double R : {0.0, 500.0}) {
    const track::Track t = R > 0 ? track::Track({{track::Segment::Kind::curve, 1e5, R, 0.0}}) : track::Track{};
    const WheelsetModel m = haque_model(t);
    const double W = m.axle_load(), mass = haque().model.inertia.mass, V = haque().model.speed;
    const double centripetal = R > 0 ? mass * V * V / R : 0.0;
    for (int wheel : {0, 1})
      for (double psi : {0.0, 0.005, -0.005})
        for (double Q : {0.45 * W, 0.75 * W}) {  // inside the two-point range at these yaws
          SCOPED_TRACE(::testing::Message() << "R " << R << ", wheel " << wheel << ", yaw " << psi << ", Q " << Q);
          const double Qin = wheel == 0 ? Q : -Q;
          const SteadyState s = steady_state(m, two_point(wheel, psi, Qin, R > 0 ? 10.0 : 0.0));
          ASSERT_TRUE(s.converged) << s.message;
          double Fy = 0, Fz = 0;
          for (int c = 0; c < s.e.contacts; ++c) {
            Fy += s.e.contact[c].force.y();
            Fz += s.e.contact[c].force.z();
          }
          EXPECT_NEAR(Fy + Qin + centripetal, 0.0, 1e-9 * W);
          EXPECT_NEAR(Fz, W, 1e-9 * W);
          EXPECT_NEAR(s.e.lateral_total, Fy, 1e-9 * W);
          EXPECT_NEAR(s.e.V[0] + s.e.V[1], W, 1e-9 * W);
          EXPECT_NEAR(s.required_lateral_force, Qin, 0.0);
        }
  }
}

TEST(SteadyStateTwoPoint, ATwoPointSteadyStateStaysPutWhenIntegrated) {
  // The model's own dynamics in two-point mode, with Q_in and the solved M applied and the solved spin: psi'' and
  // beta' vanish, and an explicit RK4 integration (y locked at the jump) stays there.
  for (double psi : {0.0, 0.005, -0.005}) {
    SCOPED_TRACE(::testing::Message() << "yaw " << psi);
    WheelsetModel base = haque_model();
    const double Q = 0.4 * base.axle_load();
    const SteadyState s = steady_state(base, two_point(0, psi, Q));
    ASSERT_TRUE(s.converged) << s.message;
    ModelConfig c = haque().model;
    c.loads.lateral_force = Q;
    c.loads.yaw_moment = s.required_yaw_moment;
    c.contact.normal_tolerance = 1e-12;
    const WheelsetModel held(c, haque().geometry);
    const dynamics::ContactMode mode = dynamics::ContactMode::two_point_left;
    std::vector<double> x = {jump(held, 0), 0.0, psi, 0.0, s.beta}, dx(5);
    double N[3] = {s.e.contact[0].N, s.e.contact[1].N, s.e.contact[2].N};
    dynamics::Evaluation e;
    ASSERT_TRUE(held.evaluate(0, x.data(), dx.data(), e, N, mode));
    EXPECT_LT(std::abs(e.psidd), 1e-8);
    EXPECT_LT(std::abs(e.betad), 1e-8);
    EXPECT_EQ(dx[dynamics::kY], 0.0);
    EXPECT_EQ(dx[dynamics::kYd], 0.0);
    const double h = 2e-4;
    std::vector<double> k1(5), k2(5), k3(5), k4(5), xt(5);
    auto f = [&](const std::vector<double>& xs, std::vector<double>& d) {
      ASSERT_TRUE(held.evaluate(0, xs.data(), d.data(), e, N, mode));
      for (int q = 0; q < 3; ++q) EXPECT_GT(e.contact[q].N, 0.0);
    };
    double dev_psi = 0, dev_beta = 0;
    for (int step = 0; step < 1000; ++step) {  // 0.2 s
      f(x, k1);
      for (int q = 0; q < 5; ++q) xt[q] = x[q] + 0.5 * h * k1[q];
      f(xt, k2);
      for (int q = 0; q < 5; ++q) xt[q] = x[q] + 0.5 * h * k2[q];
      f(xt, k3);
      for (int q = 0; q < 5; ++q) xt[q] = x[q] + h * k3[q];
      f(xt, k4);
      for (int q = 0; q < 5; ++q) x[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
      dev_psi = std::max(dev_psi, std::abs(x[dynamics::kPsi] - psi));
      dev_beta = std::max(dev_beta, std::abs(x[dynamics::kBeta] - s.beta));
    }
    EXPECT_EQ(x[dynamics::kY], jump(held, 0));
    EXPECT_LT(dev_psi, 1e-9);
    EXPECT_LT(dev_beta, 1e-7);
  }
}

TEST(SteadyStateTwoPoint, ALateralForceOutsideTheTwoPointRangeIsReportedNotSolved) {
  const WheelsetModel m = haque_model();
  const double W = m.axle_load();
  const SteadyState inside = steady_state(m, two_point(0, 0.0, 0.3 * W));
  ASSERT_TRUE(inside.converged) << inside.message;
  const double lo = inside.two_point_range[0], hi = inside.two_point_range[1];
  ASSERT_TRUE(std::isfinite(lo) && std::isfinite(hi));
  EXPECT_LT(lo, 0.3 * W);
  EXPECT_GT(hi, 0.3 * W);
  // Too little force: the flange would have to pull.
  const SteadyState below = steady_state(m, two_point(0, 0.0, lo - 0.1 * W));
  EXPECT_FALSE(below.converged);
  EXPECT_EQ(below.two_point, TwoPointStatus::flange_lifts);
  EXPECT_LT(below.e.contact[0].N, 0.0);
  EXPECT_NE(below.message.find("leaves the flange"), std::string::npos) << below.message;
  // Too much: the tread would have to pull: flange-only contact, the wheel climbs.
  const SteadyState above = steady_state(m, two_point(0, 0.0, hi + 0.1 * W));
  EXPECT_FALSE(above.converged);
  EXPECT_EQ(above.two_point, TwoPointStatus::tread_lifts);
  EXPECT_LT(above.e.contact[2].N, 0.0);
  EXPECT_NE(above.message.find("climbs"), std::string::npos) << above.message;
  // At the ends of the range the tread (hi) and the flange (lo) force vanish.
  EXPECT_NEAR(steady_state(m, two_point(0, 0.0, hi)).e.contact[2].N, 0.0, 1e-6 * W);
  EXPECT_NEAR(steady_state(m, two_point(0, 0.0, lo)).e.contact[0].N, 0.0, 1e-6 * W);
}

// Two-point contact on flexible rails (docs/model.md §12.10 table, last row): y is given, u_k = y - y_rk is locked
// where wheel k's contact is at the jump, the rail equation splits tread and flange and Q is an output. The paper's
// wheelset at 30 m/s on rails of 200 kg, 2e7 N/m, 2e5 N s/m per rail.
ModelConfig flexible_config(double stiffness = 2e7) {
  ModelConfig c = haque().model;
  c.speed = 30;
  c.rails.flexible = true;
  c.rails.mass = 200;
  c.rails.stiffness = stiffness;
  c.rails.damping = 2e5;
  return c;
}

WheelsetModel flexible_model(double stiffness = 2e7, const track::Track& t = {}) {
  return WheelsetModel(flexible_config(stiffness), haque().geometry, t);
}

SteadyInput flexible_two_point(int wheel, double psi, double y, double station = 0) {
  SteadyInput in = two_point(wheel, psi, 0.0, station);
  in.y = y;
  return in;
}

// A rail deflection of 2 mm (40 kN on the flanging rail) is inside the two-point range at these yaws (at -5 mrad
// the flange force vanishes at 1.1 mm, at 0 and 5 mrad the tread force at 4.1 mm).
constexpr double kDeflection = 2e-3;

double r_nominal(const WheelsetModel& m) { return m.geometry().nominal_radius(); }

std::vector<double> flexible_state(const SteadyState& s, double psi) {
  return {s.y, 0.0, psi, 0.0, s.beta, s.rail_deflection[0], 0.0, s.rail_deflection[1], 0.0};
}

TEST(SteadyStateTwoPointFlexible, TheLockPutsTheFlangingWheelsContactAtTheJump) {
  const WheelsetModel m = flexible_model();
  for (int wheel : {0, 1})
    for (double psi : {0.0, 0.005, -0.005}) {
      SCOPED_TRACE(::testing::Message() << "wheel " << wheel << ", yaw " << psi);
      const double side = wheel == 0 ? 1.0 : -1.0;
      const SteadyState s = steady_state(m, flexible_two_point(wheel, psi, jump(m, wheel) + side * kDeflection));
      ASSERT_TRUE(s.converged) << s.message;
      EXPECT_EQ(s.two_point, TwoPointStatus::compressive);
      ASSERT_EQ(s.e.contacts, 3);
      EXPECT_TRUE(s.e.contact[wheel].geometry.flange);
      EXPECT_FALSE(s.e.contact[2].geometry.flange);
      // The flexible-rail construction (docs/model.md §5.1) puts wheel k's contact at the jump: with y_k = y_f and
      // the other wheel at its sample, y_i + r0 Phi(y_i) = u_i + r0 phi holds for both wheels, u_i = y - y_ri, Phi
      // as each wheel sees it (side_sample: the other wheel's sample is 2 mm beyond wheel k's jump).
      const double u[2] = {s.y - s.rail_deflection[0], s.y - s.rail_deflection[1]};
      dynamics::RelativeConstraint g;
      m.geometry().at_relative(u[0], u[1], psi, g, wheel, jump(m, wheel));
      EXPECT_EQ(g.sample_y[wheel], jump(m, wheel));
      for (int i = 0; i < 2; ++i) {
        dynamics::ConstraintGeometry rigid;
        m.geometry().side_sample(i, g.sample_y[i], g.sample_y[1 - i], psi, rigid);
        EXPECT_NEAR(g.sample_y[i] + r_nominal(m) * rigid.phi, u[i] + r_nominal(m) * g.phi, 1e-12) << "wheel " << i;
      }
      // u_k = y - y_rk is the jump up to the construction's rolling shift (r0 phi' ~ 1.4 % of u_L - u_R).
      EXPECT_NEAR(s.rail_deflection[wheel], side * kDeflection, 0.03 * kDeflection);
      EXPECT_NEAR(s.y, jump(m, wheel) + side * kDeflection, 0.0);
    }
}

TEST(SteadyStateTwoPointFlexible, ASteadyStateStaysPutUnderTheTwoPointDynamics) {
  // The model's own two-point dynamics with the solved Q and M applied, the solved spin and rail deflections: all
  // accelerations vanish, and an explicit RK4 integration of all nine states stays there.
  for (double psi : {0.0, 0.005, -0.005}) {
    SCOPED_TRACE(::testing::Message() << "yaw " << psi);
    const WheelsetModel base = flexible_model();
    const SteadyState s = steady_state(base, flexible_two_point(0, psi, jump(base, 0) + kDeflection));
    ASSERT_TRUE(s.converged) << s.message;
    ModelConfig c = flexible_config();
    c.loads.lateral_force = s.required_lateral_force;
    c.loads.yaw_moment = s.required_yaw_moment;
    c.contact.normal_tolerance = 1e-12;
    const WheelsetModel held(c, haque().geometry);
    const dynamics::ContactMode mode = dynamics::ContactMode::two_point_left;
    std::vector<double> x = flexible_state(s, psi), dx(9);
    const std::vector<double> x0 = x;
    double N[3] = {s.e.contact[0].N, s.e.contact[1].N, s.e.contact[2].N};
    dynamics::Evaluation e;
    ASSERT_TRUE(held.evaluate(0, x.data(), dx.data(), e, N, mode));
    EXPECT_LT(std::abs(e.ydd), 1e-8);
    EXPECT_LT(std::abs(e.psidd), 1e-8);
    EXPECT_LT(std::abs(e.betad), 1e-8);
    EXPECT_LT(std::abs(e.rail_acc[0]), 1e-8);
    EXPECT_LT(std::abs(e.rail_acc[1]), 1e-8);
    EXPECT_NEAR(e.rail_acc[0], e.ydd, 1e-12);  // the lock
    const double h = 2e-4;
    std::vector<double> k1(9), k2(9), k3(9), k4(9), xt(9);
    auto f = [&](const std::vector<double>& xs, std::vector<double>& d) {
      ASSERT_TRUE(held.evaluate(0, xs.data(), d.data(), e, N, mode));
      for (int q = 0; q < 3; ++q) EXPECT_GT(e.contact[q].N, 0.0);
    };
    double dev_y = 0, dev_psi = 0, dev_beta = 0, dev_rail = 0;
    for (int step = 0; step < 1000; ++step) {  // 0.2 s
      f(x, k1);
      for (int q = 0; q < 9; ++q) xt[q] = x[q] + 0.5 * h * k1[q];
      f(xt, k2);
      for (int q = 0; q < 9; ++q) xt[q] = x[q] + 0.5 * h * k2[q];
      f(xt, k3);
      for (int q = 0; q < 9; ++q) xt[q] = x[q] + h * k3[q];
      f(xt, k4);
      for (int q = 0; q < 9; ++q) x[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
      dev_y = std::max(dev_y, std::abs(x[dynamics::kY] - x0[dynamics::kY]));
      dev_psi = std::max(dev_psi, std::abs(x[dynamics::kPsi] - psi));
      dev_beta = std::max(dev_beta, std::abs(x[dynamics::kBeta] - s.beta));
      dev_rail = std::max({dev_rail, std::abs(x[dynamics::kRailL] - x0[dynamics::kRailL]),
                           std::abs(x[dynamics::kRailR] - x0[dynamics::kRailR])});
    }
    EXPECT_LT(dev_y, 1e-10);
    EXPECT_LT(dev_rail, 1e-10);
    EXPECT_LT(dev_psi, 1e-9);
    EXPECT_LT(dev_beta, 1e-7);
  }
}

TEST(SteadyStateTwoPointFlexible, EachRailsDeflectionBalancesItsWheelsLateralForceAndTheForcesBalance) {
  // k_r y_ri = -sum F_y of the contacts on rail i (tread + flange on the flanging rail), and the contact forces
  // balance the required Q, the centripetal force and the axle load; on tangent track and a 500 m curve.
  for (double R : {0.0, 500.0}) {
    const track::Track t = R > 0 ? track::Track({{track::Segment::Kind::curve, 1e5, R, 0.0}}) : track::Track{};
    const WheelsetModel m = flexible_model(2e7, t);
    const double W = m.axle_load(), kr = 2e7, mass = haque().model.inertia.mass;
    const double centripetal = R > 0 ? mass * 30.0 * 30.0 / R : 0.0;
    for (int wheel : {0, 1})
      for (double psi : {0.0, 0.005, -0.005}) {
        SCOPED_TRACE(::testing::Message() << "R " << R << ", wheel " << wheel << ", yaw " << psi);
        const double side = wheel == 0 ? 1.0 : -1.0;
        const SteadyState s =
            steady_state(m, flexible_two_point(wheel, psi, jump(m, wheel) + side * kDeflection, R > 0 ? 10.0 : 0.0));
        ASSERT_TRUE(s.converged) << s.message;
        double rail_Fy[2] = {0, 0}, Fy = 0, Fz = 0;
        for (int c = 0; c < s.e.contacts; ++c) {
          rail_Fy[s.e.contact[c].wheel] += s.e.contact[c].force.y();
          Fy += s.e.contact[c].force.y();
          Fz += s.e.contact[c].force.z();
        }
        for (int i = 0; i < 2; ++i) EXPECT_NEAR(kr * s.rail_deflection[i], -rail_Fy[i], 1e-9 * W) << "rail " << i;
        EXPECT_NEAR(Fy + s.required_lateral_force + centripetal, 0.0, 1e-9 * W);
        EXPECT_NEAR(Fz, W, 1e-9 * W);
        EXPECT_NEAR(s.e.lateral_total, Fy, 1e-9 * W);
        // The flanging rail is pushed outward and carries most of the lateral force.
        EXPECT_GT(side * s.rail_deflection[wheel], 0.0);
        EXPECT_GT(std::abs(s.rail_deflection[wheel]), std::abs(s.rail_deflection[1 - wheel]));
      }
  }
}

TEST(SteadyStateTwoPointFlexible, VeryStiffRailsGiveTheRigidTwoPointSolutionAtTheSameLateralForce) {
  // k_r = 1e10 N/m, flanging rail deflected by 3 um (30 kN): the flexible solution's required Q, applied as Q_in on
  // rigid rails, gives the same normal-force split within 1e-4 W, and every difference shrinks as 1/k_r (checked at
  // 1e12 N/m), with yaw too (measured at 5 mrad: N 0.26 -> 0.0027 N, beta 1.8e-5 -> 1.8e-7 rad/s). Before the
  // other wheel's sample was kept on the flanging wheel's branch (GeometrySource::side_sample) a finite difference
  // remained with yaw (N 4-5 N, M 0.3 %): the table's per-branch yaw terms step at the jump.
  const WheelsetModel rigid = haque_model();
  const double W = rigid.axle_load();
  for (int wheel : {0, 1})
    for (double psi : {0.0, 0.005, -0.005}) {
      SCOPED_TRACE(::testing::Message() << "wheel " << wheel << ", yaw " << psi);
      const double side = wheel == 0 ? 1.0 : -1.0;
      double dN[2] = {0, 0}, dbeta[2] = {0, 0}, dM[2] = {0, 0};
      for (int stiffer = 0; stiffer < 2; ++stiffer) {
        const double kr = stiffer ? 1e12 : 1e10;
        const WheelsetModel stiff = flexible_model(kr);
        const SteadyState f =
            steady_state(stiff, flexible_two_point(wheel, psi, jump(stiff, wheel) + side * 3e4 / kr));
        ASSERT_TRUE(f.converged) << f.message;
        EXPECT_NEAR(std::abs(f.rail_deflection[wheel]), 3e4 / kr, 0.1 * 3e4 / kr);
        const SteadyState r = steady_state(rigid, two_point(wheel, psi, f.required_lateral_force));
        ASSERT_TRUE(r.converged) << r.message;
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(f.e.contact[c].N, r.e.contact[c].N, 1e-4 * W) << "contact " << c;
          dN[stiffer] = std::max(dN[stiffer], std::abs(f.e.contact[c].N - r.e.contact[c].N));
        }
        dbeta[stiffer] = std::abs(f.beta - r.beta);
        dM[stiffer] = std::abs(f.required_yaw_moment - r.required_yaw_moment);
        EXPECT_LT(dbeta[stiffer], 5e-4);  // rad/s: r0 beta / V within 7e-6
        EXPECT_LT(dM[stiffer], 4e-3 * std::abs(r.required_yaw_moment));
      }
      EXPECT_LT(dN[1], 0.02 * dN[0] + 1e-9 * W);
      EXPECT_LT(dbeta[1], 0.02 * dbeta[0] + 1e-9);
      EXPECT_LT(dM[1], 0.02 * dM[0] + 1e-6);
    }
}

TEST(SteadyStateTwoPointFlexible, AYOutsideTheTwoPointRangeIsReportedNotSolved) {
  const WheelsetModel m = flexible_model();
  const double W = m.axle_load(), yf = jump(m, 0);
  const SteadyState inside = steady_state(m, flexible_two_point(0, 0.0, yf + kDeflection));
  ASSERT_TRUE(inside.converged) << inside.message;
  const double lo = inside.two_point_y_range[0], hi = inside.two_point_y_range[1];
  ASSERT_TRUE(std::isfinite(lo) && std::isfinite(hi)) << inside.message;
  EXPECT_LT(lo, yf + kDeflection);
  EXPECT_GT(hi, yf + kDeflection);
  ASSERT_TRUE(std::isfinite(inside.two_point_range[0]) && std::isfinite(inside.two_point_range[1]));
  EXPECT_LT(inside.two_point_range[0], inside.required_lateral_force);
  EXPECT_GT(inside.two_point_range[1], inside.required_lateral_force);
  // At the ends the flange (lo) and the tread (hi) force vanish.
  EXPECT_NEAR(steady_state(m, flexible_two_point(0, 0.0, lo)).e.contact[0].N, 0.0, 1e-6 * W);
  EXPECT_NEAR(steady_state(m, flexible_two_point(0, 0.0, hi)).e.contact[2].N, 0.0, 1e-6 * W);
  // Less deflection than at lo: the flange would have to pull.
  const SteadyState below = steady_state(m, flexible_two_point(0, 0.0, lo - 5e-4));
  EXPECT_FALSE(below.converged);
  EXPECT_EQ(below.two_point, TwoPointStatus::flange_lifts);
  EXPECT_LT(below.e.contact[0].N, 0.0);
  EXPECT_NE(below.message.find("leaves the flange"), std::string::npos) << below.message;
  // More than at hi: the tread would have to pull, the wheel climbs.
  const SteadyState above = steady_state(m, flexible_two_point(0, 0.0, hi + 5e-4));
  EXPECT_FALSE(above.converged);
  EXPECT_EQ(above.two_point, TwoPointStatus::tread_lifts);
  EXPECT_LT(above.e.contact[2].N, 0.0);
  EXPECT_NE(above.message.find("climbs"), std::string::npos) << above.message;
}

}  // namespace
}  // namespace wheelset::analysis
