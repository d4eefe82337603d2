// Term-by-term check of the linear equations of the free wheelset (docs/model.md §12.12 with the corrections E4-E8)
// against the numerical linearisation of the full non-linear right-hand side (analysis::jacobian), on the exact
// cone-on-knife-edge geometry (tests/dynamics/cone_knife_edge.hpp) with the Table 1 wheelset, W at the cg and the
// classical linear analysis (Kalker's linear law, coefficients frozen at the static load W/2, docs/model.md §12.12,
// E9). tests/analysis/stability_test.cpp compares critical speeds and frequencies; this file compares every entry of
// the rows y'' and psi'' of the Jacobian, at several speeds and with the gyroscopic and spin-moment terms switched
// off to isolate G and the M3 (f23, f33) terms.
//
// The linear equations (states y, y', psi, psi'; beta decouples), coefficients named as in docs/model.md §12.12:
//   m_e y''   + c_yy y'   + c_ypsi psi'   + k_yy y   + k_ypsi psi   = 0
//   I_z psi'' + c_psiy y' + c_psipsi psi' + k_psiy y + k_psipsi psi = 0
// with (E5) lambda = dr_L/dy and (E6) c_y = (1 + r0 phi') cos d0 + a phi' sin d0:
//   c_yy     = 2 f22 c_y^2 / V                         (E6)
//   c_ypsi   = 2 f23 c_y cos d0 / V - G                (E6)
//   k_yy     = K_g - 2 f23 c_y cos d0 d'/r0 + K_c,yy   (E4, E8)
//   k_ypsi   = -2 f22 c_y / cos d0                     (E6)  [ - 2 T1_0 (1 + a phi' tan d0) + 2 M_0 phi' sin d0 ]
//   c_psiy   = G - 2 f23 c_y cos d0 / V                (E6, E7: the f23 part is the spin moment's)
//   c_psipsi = 2 f11 a^2 / V + 2 f33 cos^2 d0 / V      (E7)
//   k_psiy   = 2 f11 a lambda rho / r0 - 2 f33 cos^2 d0 d'/r0                 [ + 2 T1_0 da_L/dy ]
//   k_psipsi = K_psig + 2 f23 + K_c,psipsi             (E7: the 2 f23 is the spin moment's; E8)
//   m_e = m + I_x phi'^2, G = I_y rho V phi'/r0, K_g = W z''(0) (E4), K_psig = W z_psipsi(0) = -W tan d0 (a - r0 tan d0).
// Camber-force corrections (E8, derived here by virtual work): the static spin-creep force F_c = f23 sin d0 / r0 on
// each wheel (along its t2, outwards) works through the change of its lever with the position:
//   K_c,yy     = -2 F_c d(c_y,L)/dy = -2 F_c [cos d0 phi' lambda + sin d0 (z'' - phi' + phi' da_L/dy)]
//   K_c,psipsi = -2 F_c sin d0 (r0 + a tan d0 + z_psipsi) = -2 f23 tan^2 d0      (contact lead theta = +-tan d0 psi)
// Braked equilibrium (not classical; the terms in [ ] and rho, all 1e-7 to 1e-6 of their coefficients): the
// static spin moments +-M_0 = +-f33 sin d0/r0 act about normals inclined by d0 to the vertical, so they brake the
// axle; longitudinal creep forces T1_0 = -M_0 sin d0/r0 on each wheel balance them, and the axle spins at
// omega_2 = rho V/r0, rho = 1 - xi_eq, xi_eq = f33 sin^2 d0 rho/(f11 r0^2). Without the spin moment rho = 1 and
// T1_0 = M_0 = 0.
// On a cone the contact angle relative to the axle does not change (d' = 0): the d' terms vanish here (untested).
// The f33 term of c_psipsi carries cos^2 d0 (the spin creepage sum is 2 cos d0 psi'/V and the spin moment acts about
// the normal, whose yaw component is cos d0): the classical form has 2 f33/V, 0.25 % higher for a 1:20 cone.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "dynamics/cone_knife_edge.hpp"
#include "test_util.hpp"
#include "wheelset/analysis/stability.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/contact/kalker.hpp"

namespace wheelset::analysis {
namespace {

using dynamics::kBeta, dynamics::kPsi, dynamics::kPsid, dynamics::kY, dynamics::kYd;
constexpr double cone_slope = 0.05, r0 = 0.42, a0 = 0.75, rail_crown = 0.254;

// Hertz ellipse of a 0.42 m wheel (flat cone) on a 0.254 m rail crown, per N^(1/3) (as stability_test.cpp).
contact::HertzPatch unit_patch() {
  return contact::hertz(1.0, 0.5 / r0, 0.5 / rail_crown, contact::Elastic::steel());
}

std::shared_ptr<const test::ConeOnKnifeEdges> cone() {
  const contact::HertzPatch h = unit_patch();
  return std::make_shared<test::ConeOnKnifeEdges>(cone_slope, r0, a0, h.a, h.b);
}

struct Switches {
  bool gyroscopic = true;
  bool spin_moment = true;
};

// The reduced/classical configuration of stability_test.cpp with every term on unless switched off, at speed V.
dynamics::WheelsetModel cone_model(Switches s, double V) {
  dynamics::ModelConfig c = linear_config(dynamics::ModelConfig{}, LinearMethod::classical);
  c.terms.contact_lead = true;
  c.contact.spin_creep = true;
  c.terms.gyroscopic = s.gyroscopic;
  c.contact.spin_moment = s.spin_moment;
  c.speed = V;
  return dynamics::WheelsetModel(c, cone());
}

// Constants of the exact reference geometry at the centred position, by central differences of its exact solution.
struct ConeGeometry {
  double delta0 = 0;    ///< contact angle at y = 0 [rad]
  double a = 0;         ///< axial distance of the centred contacts [m]
  double phi1 = 0;      ///< phi'(0) [rad/m]
  double z2 = 0;        ///< z''(0) [1/m]
  double z_psipsi = 0;  ///< d2z/dpsi2 at 0 [m]
  double lambda = 0;    ///< dr_L/dy: the lambda of the linear equations (E5) [-]
  double axial1 = 0;    ///< da_L/dy [-]
  double delta1 = 0;    ///< d delta_L/dy [rad/m]
};

ConeGeometry cone_geometry(const test::ConeOnKnifeEdges& c) {
  // z ~ 5e-9 m at these steps: round-off (1e-16 m) and truncation of the second differences both ~1e-9 relative.
  const double hy = 3e-4, hp = 3e-4;
  double z0, p0, zp, pp, zm, pm, zq, pq, zr, pr;
  dynamics::RelativeConstraint g0, gp, gm;
  c.solve(0, 0, 0, z0, p0, &g0);
  c.solve(hy, hy, 0, zp, pp, &gp);
  c.solve(-hy, -hy, 0, zm, pm, &gm);
  c.solve(0, 0, hp, zq, pq);
  c.solve(0, 0, -hp, zr, pr);
  ConeGeometry k;
  k.delta0 = g0.wheel[0].delta;
  k.a = g0.wheel[0].axial;
  k.phi1 = (pp - pm) / (2 * hy);
  k.z2 = (zp - 2 * z0 + zm) / (hy * hy);
  k.z_psipsi = (zq - 2 * z0 + zr) / (hp * hp);
  k.lambda = (gp.wheel[0].r - gm.wheel[0].r) / (2 * hy);
  k.axial1 = (gp.wheel[0].axial - gm.wheel[0].axial) / (2 * hy);
  k.delta1 = (gp.wheel[0].delta - gm.wheel[0].delta) / (2 * hy);
  return k;
}

// Kalker's creep coefficients as the model computes them in the classical analysis: the ellipse of each wheel at
// the static load W/2 (a = ka (W/2)^(1/3), b = kb (W/2)^(1/3)) and the library's Kalker table.
contact::CreepStiffness frozen_creep_coefficients(const dynamics::WheelsetModel& m) {
  dynamics::ConstraintGeometry g;
  m.geometry().at(0, 0, g);
  const double n13 = std::cbrt(0.5 * m.axle_load());
  const double a = g.wheel[0].ka * n13, b = g.wheel[0].kb * n13;
  const contact::Elastic& el = m.config().contact.elastic;
  return contact::creep_stiffness(a, b, el.G, contact::kalker_coefficients(a / b, el.nu));
}

// The closed-form linear equations of docs/model.md §12.12 with E4-E8 (see the header comment for every coefficient).
struct LinearEquations {
  double m_e = 0, I_z = 0;
  double c_yy = 0, c_ypsi = 0, k_yy = 0, k_ypsi = 0;
  double c_psiy = 0, c_psipsi = 0, k_psiy = 0, k_psipsi = 0;
  double G = 0, K_g = 0, K_psig = 0, K_c_yy = 0, K_c_psipsi = 0;  // the named parts, for the report
  double c_y = 0, F_c = 0;                                         // lateral lever, camber force per wheel
  double rho = 1, M_0 = 0, T1_0 = 0, beta_eq = 0;                  // braked equilibrium (spin moment on)

  /// First-order state matrix in the order (y, y', psi, psi') = (kY, kYd, kPsi, kPsid).
  Eigen::Matrix4d state_matrix() const {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(kY, kYd) = 1;
    A(kPsi, kPsid) = 1;
    A(kYd, kY) = -k_yy / m_e;
    A(kYd, kYd) = -c_yy / m_e;
    A(kYd, kPsi) = -k_ypsi / m_e;
    A(kYd, kPsid) = -c_ypsi / m_e;
    A(kPsid, kY) = -k_psiy / I_z;
    A(kPsid, kYd) = -c_psiy / I_z;
    A(kPsid, kPsi) = -k_psipsi / I_z;
    A(kPsid, kPsid) = -c_psipsi / I_z;
    return A;
  }
};

LinearEquations closed_form(const dynamics::WheelsetModel& model, const ConeGeometry& geo) {
  const dynamics::ModelConfig& cfg = model.config();
  const double V = cfg.speed, W = model.axle_load();
  const double m = cfg.inertia.mass, I_x = cfg.inertia.roll_inertia, I_y = cfg.inertia.spin_inertia;
  const contact::CreepStiffness f = frozen_creep_coefficients(model);
  const double f11 = f.f11, f22 = f.f22, f23 = f.f23, f33 = f.f33;
  const double d0 = geo.delta0, cd = std::cos(d0), sd = std::sin(d0), td = std::tan(d0);
  const double a = geo.a, phi1 = geo.phi1, lambda = geo.lambda, d1 = geo.delta1;
  const double m3 = cfg.contact.spin_moment ? 1.0 : 0.0;

  LinearEquations L;
  // Braked equilibrium (spin moment on): the spin moments +-M_0 about the inclined normals have an axle component
  // -M_0 sin d0 each, balanced by longitudinal creep forces r0 T1_0 = -M_0 sin d0, i.e. the axle spins at
  // omega_2 = rho V/r0 with rho = 1 - xi_eq and xi_eq = -T1_0/f11 (beta_eq = -xi_eq V/r0).
  L.rho = 1 / (1 + m3 * f33 * sd * sd / (f11 * r0 * r0));
  L.M_0 = m3 * f33 * sd * L.rho / r0;
  L.T1_0 = -L.M_0 * sd / r0;
  L.beta_eq = (L.rho - 1) * V / r0;

  L.m_e = m + I_x * phi1 * phi1;
  L.I_z = cfg.inertia.yaw_inertia;
  L.G = cfg.terms.gyroscopic ? I_y * V * L.rho * phi1 / r0 : 0.0;
  L.K_g = W * geo.z2;
  L.K_psig = W * geo.z_psipsi;
  const double c_y = (1 + r0 * phi1) * cd + a * phi1 * sd;
  const double F_c = f23 * sd * L.rho / r0;  // static camber force per wheel
  L.c_y = c_y;
  L.F_c = F_c;
  const double dc_y = cd * phi1 * lambda + sd * (geo.z2 - phi1 + phi1 * geo.axial1);  // d(c_y,L)/dy, phi'' = 0
  L.K_c_yy = -2 * F_c * dc_y;
  L.K_c_psipsi = -2 * F_c * sd * (r0 + a * td + geo.z_psipsi);

  L.c_yy = 2 * f22 * c_y * c_y / V;
  L.c_ypsi = 2 * f23 * c_y * cd / V - L.G;
  L.k_yy = L.K_g - 2 * f23 * c_y * cd * d1 / r0 + L.K_c_yy;
  L.k_ypsi = -2 * f22 * c_y / cd - 2 * L.T1_0 * (1 + a * phi1 * td) + 2 * L.M_0 * phi1 * sd;
  L.c_psiy = L.G - m3 * 2 * f23 * c_y * cd / V;
  L.c_psipsi = 2 * f11 * a * a / V + m3 * 2 * f33 * cd * cd / V;
  L.k_psiy = 2 * f11 * a * lambda * L.rho / r0 + 2 * L.T1_0 * geo.axial1 - m3 * 2 * f33 * cd * cd * d1 / r0;
  L.k_psipsi = L.K_psig + m3 * 2 * f23 + L.K_c_psipsi;
  return L;
}

// Numerical linearisation of the full model about its (centred) equilibrium.
Eigen::MatrixXd numerical_jacobian(const dynamics::WheelsetModel& m) {
  const Equilibrium eq = find_equilibrium(m, m.inputs(), std::vector<double>(5, 0.0));
  EXPECT_TRUE(eq.summary.converged()) << eq.summary.message;
  EXPECT_LT(std::abs(eq.x[kY]), 1e-12);
  EXPECT_LT(std::abs(eq.x[kPsi]), 1e-12);
  const std::optional<Eigen::MatrixXd> J = jacobian(m, m.inputs(), eq.x);
  EXPECT_TRUE(J.has_value());
  return J.value_or(Eigen::MatrixXd::Zero(5, 5));
}

// Relative tolerance of each entry of the rows y'' and psi'' (columns y, y', psi, psi'). Observed agreement: the
// stiffness entries to 4e-9 (limited by the second differences z''(0), z_psipsi(0) of the exact geometry in the
// closed form), the damping entries to 7e-10 (the Jacobian's central differences; with Kalker's linear law and
// frozen coefficients the creep forces do not depend on N, so the normal-force iteration adds no noise). The
// tolerances, 2e-8 and 1e-8, are far below the E8 corrections (1e-3 of k_yy, 3e-3 of k_psipsi) and below the
// braked-equilibrium terms (6e-8 to 6e-7, see SpinMomentTerms...), and they resolve the f33 term (1e-5 of c_psipsi)
// and its cos^2 d0 factor (2.5e-8 of the entry; checked to 1e-3 of the term by switching the spin moment off).
constexpr double tol_lateral[4] = {2e-8, 1e-8, 2e-8, 1e-8};
constexpr double tol_yaw[4] = {2e-8, 1e-8, 2e-8, 1e-8};

bool print_table() { return std::getenv("WHEELSET_PRINT_LINEAR") != nullptr; }

struct Case {
  const char* name;
  double speed;
  Switches switches;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class LinearEquationsAgainstJacobian : public ::testing::TestWithParam<Case> {};

TEST_P(LinearEquationsAgainstJacobian, EveryEntryOfTheAccelerationRowsMatches) {
  const Case& c = GetParam();
  const dynamics::WheelsetModel m = cone_model(c.switches, c.speed);
  const LinearEquations L = closed_form(m, cone_geometry(*cone()));
  const Eigen::Matrix4d A = L.state_matrix();
  const Eigen::MatrixXd J = numerical_jacobian(m);
  const char* names[4] = {"y", "y'", "psi", "psi'"};
  for (int j = 0; j < 4; ++j) {
    EXPECT_TRUE(test::near_rel(J(kYd, j), A(kYd, j), tol_lateral[j])) << "d y''/d " << names[j];
    EXPECT_TRUE(test::near_rel(J(kPsid, j), A(kPsid, j), tol_yaw[j])) << "d psi''/d " << names[j];
  }
  // beta decouples: the spin perturbation changes both wheels' creepages alike (no net lateral force or yaw moment).
  // Absolute bound: 1e-9 of the largest entry of the row.
  EXPECT_LT(std::abs(J(kYd, kBeta)), 1e-9 * J.row(kYd).cwiseAbs().maxCoeff());
  EXPECT_LT(std::abs(J(kPsid, kBeta)), 1e-9 * J.row(kPsid).cwiseAbs().maxCoeff());

  if (print_table()) {
    const double num[8] = {-L.m_e * J(kYd, kYd), -L.m_e * J(kYd, kPsid), -L.m_e * J(kYd, kY), -L.m_e * J(kYd, kPsi),
                           -L.I_z * J(kPsid, kYd), -L.I_z * J(kPsid, kPsid), -L.I_z * J(kPsid, kY),
                           -L.I_z * J(kPsid, kPsi)};
    const double cf[8] = {L.c_yy, L.c_ypsi, L.k_yy, L.k_ypsi, L.c_psiy, L.c_psipsi, L.k_psiy, L.k_psipsi};
    const char* cn[8] = {"c_yy", "c_ypsi", "k_yy", "k_ypsi", "c_psiy", "c_psipsi", "k_psiy", "k_psipsi"};
    const contact::CreepStiffness fc = frozen_creep_coefficients(m);
    std::printf("%s (V = %g m/s): f11 %.8g f22 %.8g f23 %.8g f33 %.8g c_y %.10g m_e %.8g F_c %.8g\n", c.name,
                c.speed, fc.f11, fc.f22, fc.f23, fc.f33, L.c_y, L.m_e, L.F_c);
    std::printf("  G %.8g  K_g %.8g  K_psig %.8g  K_c,yy %.6g  K_c,psipsi %.6g  T1_0 %.6g  M_0 %.6g  rho-1 %.4g\n", L.G,
                L.K_g, L.K_psig, L.K_c_yy, L.K_c_psipsi, L.T1_0, L.M_0, L.rho - 1);
    for (int k = 0; k < 8; ++k)
      std::printf("  %-9s closed %18.10g  numerical %18.10g  rel %.2e\n", cn[k], cf[k], num[k],
                  std::abs(num[k] - cf[k]) / std::abs(cf[k]));
  }
}

INSTANTIATE_TEST_SUITE_P(
    ConeTable1, LinearEquationsAgainstJacobian,
    ::testing::Values(Case{"all_terms_5", 5, {}}, Case{"all_terms_20", 20, {}}, Case{"all_terms_40", 40, {}},
                      Case{"no_gyroscopic_5", 5, {false, true}}, Case{"no_gyroscopic_40", 40, {false, true}},
                      Case{"no_spin_moment_5", 5, {true, false}}, Case{"no_spin_moment_40", 40, {true, false}}),
    [](const auto& pinfo) { return std::string(pinfo.param.name); });

TEST(LinearEquations, GeometryConstantsOfTheExactConeMatchTheSpecFormulas) {
  // The finite differences of the exact geometry used above against the closed forms of docs/model.md §12.4: phi',
  // z''(0) (E4), lambda = dr/dy (E5), z_psipsi (E1), d' = 0 and, from the contact's axial coordinate
  // a_L = (a0 - y) cos phi - (r0 + z) sin phi, da_L/dy = -(1 + r0 phi').
  const ConeGeometry g = cone_geometry(*cone());
  const double l = cone_slope, phi1 = l / (a0 - l * r0);
  EXPECT_TRUE(test::near_rel(g.delta0, std::atan(l), 1e-14));
  EXPECT_TRUE(test::near_rel(g.a, a0, 1e-14));
  EXPECT_TRUE(test::near_rel(g.phi1, phi1, 1e-9));
  EXPECT_TRUE(test::near_rel(g.z2, 2 * phi1 + phi1 * phi1 * (r0 + l * a0), 2e-8));
  EXPECT_TRUE(test::near_rel(g.lambda, l * a0 / (a0 - l * r0), 1e-9));
  EXPECT_TRUE(test::near_rel(g.z_psipsi, -l * (a0 - r0 * l), 2e-8));  // tan d0 = lambda
  EXPECT_TRUE(test::near_rel(g.axial1, -(1 + r0 * phi1), 1e-9));
  EXPECT_EQ(g.delta1, 0.0);
}

// Switching one term off: the change of every entry of the rows y'' and psi'' of the numerical Jacobian against
// the change of the closed form, within 1e-3 of the change (the changes are 1e-8 to 1 of the entries; the
// Jacobian's noise is ~1e-11 of an entry, hence the floor of 1e-9 of the entry for the changes that vanish).
void expect_change_matches(const Switches& off, double V) {
  const ConeGeometry geo = cone_geometry(*cone());
  const dynamics::WheelsetModel m_on = cone_model({}, V), m_off = cone_model(off, V);
  const Eigen::MatrixXd D = numerical_jacobian(m_on) - numerical_jacobian(m_off);
  const Eigen::Matrix4d A_on = closed_form(m_on, geo).state_matrix();
  const Eigen::Matrix4d Dc = A_on - closed_form(m_off, geo).state_matrix();
  for (const int i : {kYd, kPsid})
    for (int j = 0; j < 4; ++j)
      EXPECT_LE(std::abs(D(i, j) - Dc(i, j)), 1e-3 * std::abs(Dc(i, j)) + 1e-9 * std::abs(A_on(i, j)))
          << "row " << i << " column " << j << " at " << V << " m/s: numerical change " << D(i, j)
          << ", closed form " << Dc(i, j);
}

TEST(LinearEquations, GyroscopicTermsAreTheSkewPairG) {
  // Switching the gyroscopic moments off changes exactly two entries: y''/psi' by +G/m_e and psi''/y' by -G/I_z,
  // G = I_y omega_2 phi' with the equilibrium spin omega_2 = rho V/r0.
  for (const double V : {5.0, 20.0, 40.0}) {
    const LinearEquations L = closed_form(cone_model({}, V), cone_geometry(*cone()));
    const double phi1 = cone_slope / (a0 - cone_slope * r0);
    EXPECT_TRUE(test::near_rel(L.G, 200 * L.rho * V * phi1 / r0, 1e-9));
    expect_change_matches({false, true}, V);
  }
}

TEST(LinearEquations, SpinMomentTermsAreTheYawF23AndF33TermsAndTheBrakedEquilibrium) {
  // The spin moment M3 = f23 eta - f33 phi_s (E7): psi''/y' by +2 f23 c_y cos d0/(V I_z), psi''/psi by
  // -2 f23/I_z and psi''/psi' by -2 f33 cos^2 d0/(V I_z), the last 1e-5 of its entry.
  // Not classical: the static spin moments +-M_0 = +-f33 sin d0/r0 (4.09 N m) act about normals inclined by d0, so
  // they brake the axle by 2 M_0 sin d0 (0.41 N m). The equilibrium spins slower, beta_eq = -xi_eq V/r0 with
  // xi_eq = f33 sin^2 d0/(f11 r0^2) = 6.2e-8, and the longitudinal creep forces T1_0 = -0.486 N per wheel add
  // 2 T1_0 da_L/dy + 2 f11 a lambda (rho - 1)/r0 = +0.91 N m/m to k_psiy (6e-7 of it) and
  // -2 T1_0 (1 + a phi' tan d0) + 2 M_0 phi' sin d0 = +1.00 N/rad to k_ypsi (7e-8); G scales with rho (6e-8).
  // Leaving them out fails the all-terms comparison above at 6e-7 (psi''/y) and 1.5e-7 (y''/psi' at 40 m/s).
  for (const double V : {5.0, 20.0, 40.0}) {
    expect_change_matches({true, false}, V);
    const dynamics::WheelsetModel m = cone_model({}, V);
    const Equilibrium eq = find_equilibrium(m, m.inputs(), std::vector<double>(5, 0.0));
    EXPECT_TRUE(test::near_rel(eq.x[kBeta], closed_form(m, cone_geometry(*cone())).beta_eq, 1e-6));
  }
}

TEST(LinearEquations, CamberForceCorrectionsMatchTheSpecPrototypeAndAreResolved) {
  // E8 and the reference prototype's figures (docs/model.md §12.15, E7-E9; its f23 = 15.2 kN m, its elastic constants
  // unstated, hence 1 %): K_c,yy -12.8 N/m, K_c,psipsi about -76 N m/rad, k_yy 12,451 N/m, k_psipsi 27,089 N m/rad and
  // -3,337 N m/rad without the spin moment. The corrections are more than 1e4 times the tolerances used above.
  const dynamics::WheelsetModel m = cone_model({}, 20);
  const LinearEquations L = closed_form(m, cone_geometry(*cone()));
  const LinearEquations L_no_m3 = closed_form(cone_model({true, false}, 20), cone_geometry(*cone()));
  const contact::CreepStiffness f = frozen_creep_coefficients(m);
  const double td = cone_slope;  // tan d0
  EXPECT_TRUE(test::near_rel(L.K_c_psipsi, -2 * f.f23 * td * td * L.rho, 1e-9));
  EXPECT_TRUE(test::near_rel(L.K_c_yy, -12.8, 0.01));
  EXPECT_TRUE(test::near_rel(L.K_c_psipsi, -76, 0.01));
  EXPECT_TRUE(test::near_rel(L.k_yy, 12451, 0.01));
  EXPECT_TRUE(test::near_rel(L.k_psipsi, 27089, 0.01));
  EXPECT_TRUE(test::near_rel(L_no_m3.k_psipsi, -3337, 0.01));
  EXPECT_GT(std::abs(L.K_c_yy / L.k_yy), 1e4 * tol_lateral[kY]);
  EXPECT_GT(std::abs(L.K_c_psipsi / L.k_psipsi), 1e4 * tol_yaw[kPsi]);
}

}  // namespace
}  // namespace wheelset::analysis
