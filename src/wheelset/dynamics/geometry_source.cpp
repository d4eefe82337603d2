#include "wheelset/dynamics/geometry_source.hpp"

#include <Eigen/Dense>

namespace wheelset::dynamics {

RelativeConstraint split(const ConstraintGeometry& g) {
  RelativeConstraint r;
  r.z = g.z;
  r.phi = g.phi;
  r.z_q[0] = r.z_q[1] = 0.5 * g.z_y;
  r.phi_q[0] = r.phi_q[1] = 0.5 * g.phi_y;
  r.z_q[2] = g.z_psi;
  r.phi_q[2] = g.phi_psi;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      r.z_qq[i][j] = 0.25 * g.z_yy;
      r.phi_qq[i][j] = 0.25 * g.phi_yy;
    }
    r.z_qq[i][2] = r.z_qq[2][i] = 0.5 * g.z_ypsi;
    r.phi_qq[i][2] = r.phi_qq[2][i] = 0.5 * g.phi_ypsi;
  }
  r.z_qq[2][2] = g.z_psipsi;
  r.phi_qq[2][2] = g.phi_psipsi;
  r.wheel[0] = g.wheel[0];
  r.wheel[1] = g.wheel[1];
  return r;
}

RelativeConstraint combine_sides(const ConstraintGeometry& L, const ConstraintGeometry& R, double a) {
  // z = (Z_L + Z_R)/2 + a (Phi_L - Phi_R)/2 and phi = (Z_L - Z_R)/(2a) + (Phi_L + Phi_R)/2: each is a sum of a
  // function of (u_L, psi) and one of (u_R, psi), so the mixed u_L u_R derivatives vanish.
  auto combine = [](double zl, double pl, double zr, double pr, double a_, double& z, double& phi) {
    z = 0.5 * (zl + zr) + 0.5 * a_ * (pl - pr);
    phi = 0.5 * (zl - zr) / a_ + 0.5 * (pl + pr);
  };
  RelativeConstraint r;
  combine(L.z, L.phi, R.z, R.phi, a, r.z, r.phi);
  // d/du_L only sees the left sample, d/du_R only the right one.
  combine(L.z_y, L.phi_y, 0, 0, a, r.z_q[0], r.phi_q[0]);
  combine(0, 0, R.z_y, R.phi_y, a, r.z_q[1], r.phi_q[1]);
  combine(L.z_psi, L.phi_psi, R.z_psi, R.phi_psi, a, r.z_q[2], r.phi_q[2]);
  combine(L.z_yy, L.phi_yy, 0, 0, a, r.z_qq[0][0], r.phi_qq[0][0]);
  combine(0, 0, R.z_yy, R.phi_yy, a, r.z_qq[1][1], r.phi_qq[1][1]);
  combine(L.z_ypsi, L.phi_ypsi, 0, 0, a, r.z_qq[0][2], r.phi_qq[0][2]);
  combine(0, 0, R.z_ypsi, R.phi_ypsi, a, r.z_qq[1][2], r.phi_qq[1][2]);
  combine(L.z_psipsi, L.phi_psipsi, R.z_psipsi, R.phi_psipsi, a, r.z_qq[2][2], r.phi_qq[2][2]);
  for (int i = 0; i < 2; ++i) {
    r.z_qq[2][i] = r.z_qq[i][2];
    r.phi_qq[2][i] = r.phi_qq[i][2];
  }
  r.wheel[0] = L.wheel[0];
  r.wheel[1] = R.wheel[1];
  return r;
}

void GeometrySource::at_relative(double u_left, double u_right, double psi, RelativeConstraint& out,
                                 int fixed_side, double fixed_y) const {
  const double a = centred_half_spacing(), r = nominal_radius();
  const double u[2] = {u_left, u_right};
  double y[2] = {u_left, u_right};
  if (fixed_side >= 0) y[fixed_side] = fixed_y;
  ConstraintGeometry s[2];
  RelativeConstraint c;  // derivatives with respect to v = (y_L, y_R, psi)
  Eigen::Matrix2d Fy;
  // F_i(v) = y_i + r Phi(y_i) - r phi(v) - u_i = 0 for the free sides; Newton (F_y is close to the identity).
  for (int it = 0; it < 100; ++it) {
    at(y[0], psi, s[0]);
    at(y[1], psi, s[1]);
    c = combine_sides(s[0], s[1], a);
    Eigen::Vector2d F;
    for (int i = 0; i < 2; ++i) {
      F(i) = y[i] + r * s[i].phi - r * c.phi - u[i];
      for (int j = 0; j < 2; ++j) Fy(i, j) = (i == j ? 1 + r * s[i].phi_y : 0.0) - r * c.phi_q[j];
    }
    if (fixed_side >= 0) {
      F(fixed_side) = 0;
      Fy.row(fixed_side) = Eigen::RowVector2d::Unit(fixed_side);
    }
    // Newton; across a contact jump (a kink of Phi, or a step of the table's yaw terms) it can cycle, so after a
    // few steps it goes on with the plain fixed point y_i = u_i + r (phi - Phi_i). That is no contraction where a
    // sample is on a flange branch (r0 dPhi/dy up to ~5); without convergence after 100 steps the last iterate is
    // used (docs/model.md §9, open items).
    const Eigen::Vector2d d = it < 6 ? Eigen::Vector2d(Fy.partialPivLu().solve(F)) : F;
    y[0] -= d(0);
    y[1] -= d(1);
    if (d.cwiseAbs().maxCoeff() < 1e-14) break;
  }
  at(y[0], psi, s[0]);
  at(y[1], psi, s[1]);
  c = combine_sides(s[0], s[1], a);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) Fy(i, j) = (i == j ? 1 + r * s[i].phi_y : 0.0) - r * c.phi_q[j];

  // dv/dp with p = (u_L, u_R, psi): F_y dy/dp = I_(2x3) - F_psi e3^T; the psi row is e3.
  Eigen::Matrix<double, 2, 3> rhs = Eigen::Matrix<double, 2, 3>::Zero();
  for (int i = 0; i < 2; ++i) {
    rhs(i, i) = 1;
    rhs(i, 2) = -(r * s[i].phi_psi - r * c.phi_q[2]);
  }
  if (fixed_side >= 0) {
    Fy.row(fixed_side) = Eigen::RowVector2d::Unit(fixed_side);
    rhs.row(fixed_side).setZero();
  }
  const Eigen::PartialPivLU<Eigen::Matrix2d> lu(Fy);
  Eigen::Matrix3d V = Eigen::Matrix3d::Zero();
  V.topRows<2>() = lu.solve(rhs);
  V(2, 2) = 1;
  // Second derivatives of y(p): F_y d2y/dp_a dp_b = -sum_cd H_F[c][d] V_ca V_db, H_F_i = r (Hess Phi_i - Hess phi).
  Eigen::Matrix3d HF[2];
  for (int i = 0; i < 2; ++i) {
    Eigen::Matrix3d Hphi;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) Hphi(p, q) = c.phi_qq[p][q];
    Eigen::Matrix3d HPhi = Eigen::Matrix3d::Zero();
    HPhi(i, i) = s[i].phi_yy;
    HPhi(i, 2) = HPhi(2, i) = s[i].phi_ypsi;
    HPhi(2, 2) = s[i].phi_psipsi;
    HF[i] = r * (HPhi - Hphi);
  }
  if (fixed_side >= 0) HF[fixed_side].setZero();
  Eigen::Matrix3d Yab[2];  // d2y_i/dp_a dp_b
  {
    const Eigen::Matrix3d A0 = -V.transpose() * HF[0] * V, A1 = -V.transpose() * HF[1] * V;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) {
        const Eigen::Vector2d d = lu.solve(Eigen::Vector2d(A0(p, q), A1(p, q)));
        Yab[0](p, q) = d(0);
        Yab[1](p, q) = d(1);
      }
  }
  // Compose: f(p) = f(v(p)).
  auto compose = [&](const double fq[3], const double fqq[3][3], double out_q[3], double out_qq[3][3]) {
    Eigen::Vector3d g(fq[0], fq[1], fq[2]);
    Eigen::Matrix3d H;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) H(p, q) = fqq[p][q];
    const Eigen::Vector3d gp = V.transpose() * g;
    const Eigen::Matrix3d Hp = V.transpose() * H * V + g(0) * Yab[0] + g(1) * Yab[1];
    for (int p = 0; p < 3; ++p) {
      out_q[p] = gp(p);
      for (int q = 0; q < 3; ++q) out_qq[p][q] = Hp(p, q);
    }
  };
  out = c;
  compose(c.z_q, c.z_qq, out.z_q, out.z_qq);
  compose(c.phi_q, c.phi_qq, out.phi_q, out.phi_qq);
  out.sample_y[0] = y[0];
  out.sample_y[1] = y[1];
}

double GeometrySource::centred_half_spacing() const {
  ConstraintGeometry g;
  at(0.0, 0.0, g);
  return 0.5 * (g.wheel[0].axial + g.wheel[1].axial);
}

}  // namespace wheelset::dynamics
