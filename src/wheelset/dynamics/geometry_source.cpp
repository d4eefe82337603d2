#include "wheelset/dynamics/geometry_source.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "wheelset/core/roots.hpp"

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

namespace {

/// A function of v = (y_L, y_R, psi) with its gradient and (if H) Hessian (second-order forward differentiation):
/// the algebra of combine_sides, so that its derivatives are those of the function it evaluates. Without the
/// Hessian the value and gradient are the same numbers.
template <bool H>
using Hessian = std::conditional_t<H, Eigen::Matrix3d, std::monostate>;
template <bool H>
Hessian<H> zero_hessian() {
  if constexpr (H) return Eigen::Matrix3d::Zero();
  else return {};
}
template <bool H>
struct JetT {
  double f = 0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  [[no_unique_address]] Hessian<H> h = zero_hessian<H>();
};
template <bool H>
JetT<H> operator+(const JetT<H>& a, const JetT<H>& b) {
  JetT<H> r{a.f + b.f, a.g + b.g};
  if constexpr (H) r.h = a.h + b.h;
  return r;
}
template <bool H>
JetT<H> operator-(const JetT<H>& a, const JetT<H>& b) {
  JetT<H> r{a.f - b.f, a.g - b.g};
  if constexpr (H) r.h = a.h - b.h;
  return r;
}
template <bool H>
JetT<H> operator*(const JetT<H>& a, const JetT<H>& b) {
  JetT<H> r{a.f * b.f, a.f * b.g + b.f * a.g};
  if constexpr (H) r.h = a.f * b.h + b.f * a.h + a.g * b.g.transpose() + b.g * a.g.transpose();
  return r;
}
template <bool H>
JetT<H> inverse(const JetT<H>& a) {
  const double i = 1 / a.f;
  JetT<H> r{i, -i * i * a.g};
  if constexpr (H) r.h = -i * i * a.h + 2 * i * i * i * a.g * a.g.transpose();
  return r;
}
/// A quantity of the sample of side i: a function of v_i (that sample's y) and of psi.
template <bool H>
JetT<H> side_jet(int i, double f, double f_y, double f_psi = 0, double f_yy = 0, double f_ypsi = 0,
                 double f_psipsi = 0) {
  JetT<H> j;
  j.f = f;
  j.g(i) = f_y;
  j.g(2) = f_psi;
  if constexpr (H) {
    j.h(i, i) = f_yy;
    j.h(i, 2) = j.h(2, i) = f_ypsi;
    j.h(2, 2) = f_psipsi;
  }
  return j;
}
using Jet = JetT<true>;
void store(const Jet& j, double& f, double f_q[3], double f_qq[3][3]) {
  f = j.f;
  for (int p = 0; p < 3; ++p) {
    f_q[p] = j.g(p);
    for (int q = 0; q < 3; ++q) f_qq[p][q] = j.h(p, q);
  }
}

// combine_sides' roll: phi = (h_L - h_R)/(a_L + a_R) with h_L = Z_L + a_L Phi_L, h_R = Z_R - a_R Phi_R.
template <bool H>
JetT<H> combined_roll(const ConstraintGeometry& L, const ConstraintGeometry& R, JetT<H>* z = nullptr) {
  const auto ZL = side_jet<H>(0, L.z, L.z_y, L.z_psi, L.z_yy, L.z_ypsi, L.z_psipsi);
  const auto PL = side_jet<H>(0, L.phi, L.phi_y, L.phi_psi, L.phi_yy, L.phi_ypsi, L.phi_psipsi);
  const auto ZR = side_jet<H>(1, R.z, R.z_y, R.z_psi, R.z_yy, R.z_ypsi, R.z_psipsi);
  const auto PR = side_jet<H>(1, R.phi, R.phi_y, R.phi_psi, R.phi_yy, R.phi_ypsi, R.phi_psipsi);
  const auto aL = side_jet<H>(0, L.wheel[0].axial, L.wheel[0].axial_y);
  const auto aR = side_jet<H>(1, R.wheel[1].axial, R.wheel[1].axial_y);
  const auto HL = ZL + aL * PL, HR = ZR - aR * PR;  // each wheel's own contact height (first order in roll)
  const auto iA = inverse(aL + aR);
  if (z) *z = (aR * HL + aL * HR) * iA;
  return (HL - HR) * iA;
}

}  // namespace

RelativeConstraint combine_sides(const ConstraintGeometry& L, const ConstraintGeometry& R) {
  Jet z;
  const Jet phi = combined_roll<true>(L, R, &z);
  RelativeConstraint r;
  store(z, r.z, r.z_q, r.z_qq);
  store(phi, r.phi, r.phi_q, r.phi_qq);
  r.wheel[0] = L.wheel[0];
  r.wheel[1] = R.wheel[1];
  return r;
}

void GeometrySource::at_relative(double u_left, double u_right, double psi, RelativeConstraint& out,
                                 int fixed_side, double fixed_y, const HeldBranches* held) const {
  const double r = nominal_radius();
  const double u[2] = {u_left, u_right};
  double y[2] = {u_left, u_right};
  if (fixed_side >= 0) y[fixed_side] = fixed_y;
  ConstraintGeometry s[2];
  RelativeConstraint c;  // derivatives with respect to v = (y_L, y_R, psi)
  // Given the roll phi, each free sample solves w_i(y) = y + r Phi(y) = u_i + r phi, which is monotone in y; the
  // roll then solves G(phi) = phi - phi(y_L(phi), y_R(phi)) = 0. Both scalar solves are safeguarded and converge
  // across the kinks of Phi at contact jumps, where Newton on the coupled pair (y_L, y_R) cycled: with the
  // wheelset at a flange, the other wheel's sample lies beyond that flange's jump on the rigid table.
  // The iterations read the roll alone (side_roll), then the shape (side_sample from shape_at); the last
  // evaluation, at the solution, the whole samples.
  bool converged = true, whole = false;
  auto place = [&](int i, double phi) {
    if (i != fixed_side) {
      const double target = u[i] + r * phi;
      const core::RootResult p = core::safeguarded_newton(
          [&](double yi, double& d) {
            const core::Eval3 roll = side_roll(i, yi, y[1 - i], psi, held);
            d = 1 + r * roll.d1;
            return yi + r * roll.f - target;
          },
          y[i], 1e-4, 1e-15);
      converged = converged && p.converged;
      y[i] = p.x;
    }
    side_sample(i, y[i], y[1 - i], psi, s[i], whole, held);
  };
  // The iterations combine the roll and its gradient alone; the last, at the solution, the whole constraint.
  auto residual = [&](double phi, double& dG) {
    place(0, phi);
    place(1, phi);
    double roll = 0, roll_q[3];
    if (whole) {
      c = combine_sides(s[0], s[1]);
      roll = c.phi;
      std::copy(c.phi_q, c.phi_q + 3, roll_q);
    } else {
      const JetT<false> j = combined_roll<false>(s[0], s[1]);
      roll = j.f;
      for (int p = 0; p < 3; ++p) roll_q[p] = j.g(p);
    }
    dG = 1;
    for (int i = 0; i < 2; ++i)
      if (i != fixed_side) dG -= roll_q[i] * r / (1 + r * s[i].phi_y);
    return phi - roll;
  };
  side_sample(0, y[0], y[1], psi, s[0], false, held);
  side_sample(1, y[1], y[0], psi, s[1], false, held);
  const core::RootResult roll = core::safeguarded_newton(residual, combined_roll<false>(s[0], s[1]).f, 1e-4, 1e-14);
  double dG = 0;
  converged = true;
  whole = true;
  residual(roll.x, dG);
  converged = converged && roll.converged;
  Eigen::Matrix2d Fy;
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
  out.converged = converged;
  compose(c.z_q, c.z_qq, out.z_q, out.z_qq);
  compose(c.phi_q, c.phi_qq, out.phi_q, out.phi_qq);
  out.sample_y[0] = y[0];
  out.sample_y[1] = y[1];
}

core::Eval3 GeometrySource::roll_at(double y, double psi) const {
  ConstraintGeometry g;
  at(y, psi, g);
  return {g.phi, g.phi_y, g.phi_yy};
}

namespace {

// The branch (lo, hi) between consecutive jumps J (ascending) that holds y; at a jump itself the outer one, as at()
// takes it.
void branch_of(const std::vector<double>& J, double y, double& lo, double& hi) {
  const auto above = y < 0 ? std::lower_bound(J.begin(), J.end(), y) : std::upper_bound(J.begin(), J.end(), y);
  lo = above == J.begin() ? -HUGE_VAL : *(above - 1);
  hi = above == J.end() ? HUGE_VAL : *above;
}

// Where a sample held on the branch (lo, hi) is taken for y: y itself (returns false) or, beyond an end, the point
// b kJumpSide inside it (returns true).
bool off_branch(double lo, double hi, double y, double& b) {
  if (y > lo && y < hi) return false;
  b = y <= lo ? lo + GeometrySource::kJumpSide : hi - GeometrySource::kJumpSide;
  return true;
}

// The branch wheel i's sample is held on: the other wheel's branch at its sample y_other, or both wheels' held ones.
bool side_off_branch(const GeometrySource& geo, int i, double y, double y_other, const HeldBranches* held,
                     double& b) {
  double lo = 0, hi = 0;
  if (held) {
    lo = std::max(held->lo[0], held->lo[1]);
    hi = std::min(held->hi[0], held->hi[1]);
  } else {
    branch_of(geo.jumps(1 - i), y_other, lo, hi);
  }
  return off_branch(lo, hi, y, b);
}

// The second-order Taylor expansion of a sample taken at b, to b + d: z and phi in y to second order, the yaw
// partials to first order (their y-derivatives beyond z_ypsi are not known), and the contact data of wheel `wheel`
// (-1: both) linearly.
void continue_sample(ConstraintGeometry& g, double d, int wheel) {
  g.z += (g.z_y + 0.5 * g.z_yy * d) * d;
  g.z_y += g.z_yy * d;
  g.z_psi += g.z_ypsi * d;
  g.phi += (g.phi_y + 0.5 * g.phi_yy * d) * d;
  g.phi_y += g.phi_yy * d;
  g.phi_psi += g.phi_ypsi * d;
  for (int i = 0; i < 2; ++i) {
    if (wheel >= 0 && i != wheel) continue;
    WheelContact& w = g.wheel[i];
    w.r += w.r_y * d;
    w.delta += w.delta_y * d;
    w.axial += w.axial_y * d;
  }
}

}  // namespace

void GeometrySource::side_sample(int i, double y, double y_other, double psi, ConstraintGeometry& g, bool whole,
                                 const HeldBranches* held) const {
  double b = y;
  const bool off = side_off_branch(*this, i, y, y_other, held, b);
  if (whole) at(b, psi, g);
  else shape_at(b, psi, g);
  if (off) continue_sample(g, y - b, i);
}

core::Eval3 GeometrySource::side_roll(int i, double y, double y_other, double psi, const HeldBranches* held) const {
  double b = y;
  const bool off = side_off_branch(*this, i, y, y_other, held, b);
  core::Eval3 p = roll_at(b, psi);
  if (!off) return p;
  const double d = y - b;
  p.f += (p.d1 + 0.5 * p.d2 * d) * d;  // as continue_sample()
  p.d1 += p.d2 * d;
  return p;
}

void GeometrySource::held_at(double y, double psi, const HeldBranches& held, ConstraintGeometry& g) const {
  double b = y;
  const bool off = off_branch(std::max(held.lo[0], held.lo[1]), std::min(held.hi[0], held.hi[1]), y, b);
  at(b, psi, g);
  if (off) continue_sample(g, y - b, -1);
}

HeldBranches GeometrySource::branches_at(const double p[2]) const {
  HeldBranches h;
  for (int k = 0; k < 2; ++k) branch_of(jumps(k), p[k], h.lo[k], h.hi[k]);
  return h;
}

const std::vector<double>& GeometrySource::jumps(int) const {
  static const std::vector<double> none;
  return none;
}

double GeometrySource::centred_half_spacing() const {
  ConstraintGeometry g;
  at(0.0, 0.0, g);
  return 0.5 * (g.wheel[0].axial + g.wheel[1].axial);
}

}  // namespace wheelset::dynamics
