// Linear stability cross-checks: the numerical linearisation of the non-linear model on the
// exact cone-on-knife-edge geometry against (a) the closed-form 2-DOF critical speed of docs/model.md §12.14 and (b)
// the critical speeds of an independent prototype (docs/model.md §12.15: Table 1 wheelset, W = 89,457 N, 1:20 cone,
// 0.254 m rail crown for the Hertz ellipse, Kalker linear creep with coefficients frozen at the static load).
#include "wheelset/analysis/stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dynamics/cone_knife_edge.hpp"
#include "test_util.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"

#include <algorithm>

namespace wheelset::analysis {
namespace {

using test::near_rel;
constexpr double lambda = 0.05, r0 = 0.42, a0 = 0.75;

// Hertz ellipse of a 0.42 m wheel (flat cone) on a 0.254 m rail crown, per N^(1/3).
contact::HertzPatch unit_patch() { return contact::hertz(1.0, 0.5 / r0, 0.5 / 0.254, contact::Elastic::steel()); }

dynamics::WheelsetModel cone_model(bool lead, bool spin, bool gyro, bool m3) {
  const contact::HertzPatch h = unit_patch();
  dynamics::ModelConfig c = linear_config(dynamics::ModelConfig{}, LinearMethod::classical);
  c.terms.contact_lead = lead;
  c.contact.spin_creep = spin;
  c.terms.gyroscopic = gyro;
  c.contact.spin_moment = m3;
  return dynamics::WheelsetModel(c, std::make_shared<test::ConeOnKnifeEdges>(lambda, r0, a0, h.a, h.b));
}

struct PrototypeCase {
  const char* name;
  bool lead, spin, gyro, m3;
  double critical_speed;  // m/s, docs/model.md §12.15
};
void PrintTo(const PrototypeCase& c, std::ostream* os) { *os << c.name; }

class AgainstSpecPrototype : public ::testing::TestWithParam<PrototypeCase> {};

TEST_P(AgainstSpecPrototype, CriticalSpeedMatchesWithinOnePercent) {
  // The prototype's elastic constants are not stated; the terms that set the critical speed (K_g, K_psig, the
  // spin-creep force) barely depend on them (docs/model.md §12.15), hence 1%.
  const PrototypeCase& p = GetParam();
  const CriticalSpeed c = critical_speed(cone_model(p.lead, p.spin, p.gyro, p.m3), 0.3, 12, 24, 1e-4);
  ASSERT_TRUE(c.found) << c.summary.message;
  EXPECT_TRUE(c.summary.converged());
  EXPECT_TRUE(near_rel(c.speed, p.critical_speed, 0.01));
}

INSTANTIATE_TEST_SUITE_P(
    ConeTable1, AgainstSpecPrototype,
    ::testing::Values(PrototypeCase{"reduced", false, false, false, false, 5.06},
                      PrototypeCase{"with_yaw_gravitational_stiffness", true, false, false, false, 3.75},
                      PrototypeCase{"with_spin_creep_lateral_term", false, true, false, false, 3.89},
                      PrototypeCase{"with_gyroscopic", false, false, true, false, 5.41},
                      PrototypeCase{"with_gyroscopic_and_yaw_stiffness", true, false, true, false, 4.00},
                      PrototypeCase{"all_terms", true, true, true, true, 1.9217}),
    [](const auto& pinfo) { return std::string(pinfo.param.name); });

TEST(Stability, HuntingFrequencyAt30MetresPerSecondMatchesThePrototype) {
  // docs/model.md §12.15: 1.90 Hz with all terms (Klingel with lambda_e: 1.93 Hz).
  const StabilityPoint p = stability_at(cone_model(true, true, true, true), 30);
  ASSERT_TRUE(p.has_hunting);
  EXPECT_TRUE(near_rel(p.hunting.frequency, 1.90, 0.01));
  EXPECT_GT(p.hunting.eigenvalue.real(), 0);  // unstable above 1.92 m/s
}

TEST(Stability, ReducedModelMatchesTheClosedForm2DofCriticalSpeed) {
  // docs/model.md §12.14 with the effective coefficients of the linearised constraint (E5, E6):
  // m -> m_e = m + I_x phi'^2, P = 2 f22 c_y^2, D = 2 f22 c_y / cos(d0), Q = 2 f11 a^2, C = 2 f11 a lambda_e / r0,
  // K = W z''(0), c_y = (1 + r0 phi') cos d0 + a phi' sin d0, with the contact lead, spin creep, gyroscopic terms
  // and spin moment switched off.
  const dynamics::WheelsetModel m = cone_model(false, false, false, false);
  dynamics::ConstraintGeometry g;
  m.geometry().at(0, 0, g);
  const double W = m.axle_load(), d0 = std::atan(lambda);
  const contact::HertzPatch h = unit_patch();
  const double n13 = std::cbrt(0.5 * W);
  const contact::KalkerCoefficients k = contact::kalker_coefficients(h.a / h.b, m.config().contact.elastic.nu);
  const contact::CreepStiffness cs = contact::creep_stiffness(h.a * n13, h.b * n13, m.config().contact.elastic.G, k);
  const double phi1 = g.phi_y, a = g.wheel[0].axial;
  const double me = m.config().inertia.mass + m.config().inertia.roll_inertia * phi1 * phi1;
  const double I = m.config().inertia.yaw_inertia;
  const double cy = (1 + r0 * phi1) * std::cos(d0) + a * phi1 * std::sin(d0);
  const double lambda_e = lambda * a0 / (a0 - lambda * r0);
  const double P = 2 * cs.f22 * cy * cy, D = 2 * cs.f22 * cy / std::cos(d0);
  const double Q = 2 * cs.f11 * a * a, C = 2 * cs.f11 * a * lambda_e / r0, K = W * g.z_yy;
  const double num = (me * Q + I * P) * P * K;
  const double den = (me * Q + I * P) * (me * Q + I * P) * C * D - K * K * I * I * P * Q;
  ASSERT_GT(den, 0);
  const double v_closed = Q * std::sqrt(num / den);
  const CriticalSpeed c = critical_speed(m, 1, 12, 12, 1e-5);
  ASSERT_TRUE(c.found);
  EXPECT_TRUE(near_rel(c.speed, v_closed, 2e-3)) << "closed form " << v_closed << " m/s";
  const double w_c = std::sqrt(K * Q / (me * Q + I * P));
  EXPECT_TRUE(near_rel(2 * std::numbers::pi * c.frequency, w_c, 2e-3));
}

TEST(Stability, ModesOfAKnownMatrix) {
  Eigen::MatrixXd J(2, 2);
  J << 0, 1, -4, -0.4;  // x'' + 0.4 x' + 4 x = 0: lambda = -0.2 +- i sqrt(3.96)
  const auto ms = modes(J);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_NEAR(ms[0].eigenvalue.real(), -0.2, 1e-12);
  EXPECT_NEAR(ms[0].frequency, std::sqrt(3.96) / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(ms[0].damping_ratio, 0.1, 1e-12);
}

}  // namespace
}  // namespace wheelset::analysis

namespace wheelset::analysis {
namespace {

TEST(Stability, GrowthRateAndFrequencyOfASmallOscillationMatchTheLeadingEigenvalue) {
  // The paper's geometry (AAR 1:20 on 136RE), classical linear creep in both: a time simulation from a 0.1 mm
  // offset at 20 m/s grows as exp(Re(lambda) t) and oscillates at Im(lambda)/(2 pi) of the hunting eigenvalue.
  const io::Case c = io::read_case(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  dynamics::ModelConfig config = linear_config(c.model, LinearMethod::classical);
  config.speed = 20;
  const dynamics::WheelsetModel m(config, c.geometry, c.track);
  const StabilityPoint p = stability_at(m, 20);
  ASSERT_TRUE(p.has_hunting);
  solve::SimulationOptions o;
  o.end_time = 5.0;
  o.output_interval = 1e-3;
  o.integrator.rtol = 1e-9;
  o.integrator.atol.assign(5, 1e-14);
  std::vector<double> t, y;
  solve::simulate(m, {1e-4, 0, 0, 0, 0}, o, [&](const solve::Sample& s) {
    t.push_back(s.t);
    y.push_back(s.x[dynamics::kY]);
  });
  std::vector<double> peak_t, peak_y, up;
  for (std::size_t k = 1; k + 1 < y.size(); ++k) {
    if (y[k] > y[k - 1] && y[k] >= y[k + 1] && y[k] > 0) {
      peak_t.push_back(t[k]);
      peak_y.push_back(y[k]);
    }
    if (y[k - 1] < 0 && y[k] >= 0) up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-y[k - 1]) / (y[k] - y[k - 1]));
  }
  ASSERT_GE(peak_y.size(), 4u);
  ASSERT_GE(up.size(), 4u);
  ASSERT_LT(*std::max_element(y.begin(), y.end()), 2e-3);  // still small: linear behaviour
  // Skip the first cycle (the start excites the other modes).
  const std::size_t a = 1, b = peak_y.size() - 1;
  const double growth = std::log(peak_y[b] / peak_y[a]) / (peak_t[b] - peak_t[a]);
  const double frequency = static_cast<double>(up.size() - 2) / (up.back() - up[1]);
  EXPECT_NEAR(growth, p.hunting.eigenvalue.real(), 0.03 * std::abs(p.hunting.eigenvalue.real()));
  EXPECT_TRUE(test::near_rel(frequency, p.hunting.frequency, 0.01));
}

}  // namespace
}  // namespace wheelset::analysis
