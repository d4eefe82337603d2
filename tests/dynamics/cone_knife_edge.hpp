#pragma once
// Reference problem: a wheelset of two cones (taper lambda, radius r0 at axial distance a0 from the centre,
// radius falling outwards) on knife-edge rails at y = +-a0, solved EXACTLY in 3-D for any (y, psi): the rail line
// must touch each cone (min over the line of [distance to the axle - cone radius] = 0). z, phi come from a 2-D
// Newton solve; their derivatives from central differences of the exact solution. Slow, but independent of the
// geometry layer: the yardstick for the constraint terms of the dynamics (energy conservation, docs/model.md §12.4).

#include <cmath>

#include "wheelset/dynamics/geometry_source.hpp"

namespace wheelset::test {

class ConeOnKnifeEdges final : public dynamics::GeometrySource {
 public:
  /// ka, kb: Hertz semi-axes per N^(1/3) of the contact [m N^(-1/3)] (defaults: a circle, a = b = 4.5 mm at 90 kN).
  ConeOnKnifeEdges(double lambda = 0.05, double r0 = 0.42, double a0 = 0.75, double ka = 1e-4, double kb = 1e-4)
      : lambda_(lambda), r0_(r0), a0_(a0), ka_(ka), kb_(kb) {}

  void at(double y, double psi, dynamics::ConstraintGeometry& g) const override {
    const double hy = 1e-5, hp = 1e-4;
    double z00, p00, zpy, ppy, zmy, pmy, zpp, ppp, zmp, pmp, zpq, ppq, zpr, ppr, zmq, pmq, zmr, pmr;
    dynamics::RelativeConstraint contacts;
    solve(y, y, psi, z00, p00, &contacts);
    g.wheel[0] = contacts.wheel[0];
    g.wheel[1] = contacts.wheel[1];
    {
      dynamics::RelativeConstraint cp, cm;
      double zz, pp;
      solve(y + hy, y + hy, psi, zz, pp, &cp);
      solve(y - hy, y - hy, psi, zz, pp, &cm);
      for (int i = 0; i < 2; ++i) g.wheel[i].axial_y = (cp.wheel[i].axial - cm.wheel[i].axial) / (2 * hy);
    }
    solve(y + hy, y + hy, psi, zpy, ppy);
    solve(y - hy, y - hy, psi, zmy, pmy);
    solve(y, y, psi + hp, zpp, ppp);
    solve(y, y, psi - hp, zmp, pmp);
    solve(y + hy, y + hy, psi + hp, zpq, ppq);
    solve(y - hy, y - hy, psi - hp, zmq, pmq);
    solve(y + hy, y + hy, psi - hp, zpr, ppr);
    solve(y - hy, y - hy, psi + hp, zmr, pmr);
    g.z = z00;
    g.phi = p00;
    g.z_y = (zpy - zmy) / (2 * hy);
    g.phi_y = (ppy - pmy) / (2 * hy);
    g.z_psi = (zpp - zmp) / (2 * hp);
    g.phi_psi = (ppp - pmp) / (2 * hp);
    g.z_yy = (zpy - 2 * z00 + zmy) / (hy * hy);
    g.phi_yy = (ppy - 2 * p00 + pmy) / (hy * hy);
    g.z_psipsi = (zpp - 2 * z00 + zmp) / (hp * hp);
    g.phi_psipsi = (ppp - 2 * p00 + pmp) / (hp * hp);
    g.z_ypsi = (zpq - zpr - zmr + zmq) / (4 * hy * hp);
    g.phi_ypsi = (ppq - ppr - pmr + pmq) / (4 * hy * hp);
  }
  dynamics::GeometryLimits limits() const override { return {}; }
  double nominal_radius() const override { return r0_; }

  /// Each rail on its own: the knife edges at relative displacements u_L, u_R (exact for flexible rails).
  void at_relative(double u_left, double u_right, double psi, dynamics::RelativeConstraint& g, int = -1,
                   double = 0, const dynamics::HeldBranches* = nullptr) const override {
    const double h[3] = {1e-5, 1e-5, 1e-4};  // steps in u_L, u_R [m] and psi [rad]
    const double q0[3] = {u_left, u_right, psi};
    auto eval = [&](double du, double dv, double dp, double& z, double& phi) {
      solve(q0[0] + du, q0[1] + dv, q0[2] + dp, z, phi);
    };
    double z0, p0;
    solve(u_left, u_right, psi, z0, p0, &g);
    g.z = z0;
    g.phi = p0;
    g.sample_y[0] = u_left;
    g.sample_y[1] = u_right;
    auto shifted = [&](int i, double a, int j, double b, double& z, double& phi) {
      double d[3] = {0, 0, 0};
      d[i] += a;
      d[j] += b;
      eval(d[0], d[1], d[2], z, phi);
    };
    for (int i = 0; i < 3; ++i) {
      double zp, pp, zm, pm;
      shifted(i, h[i], i, 0, zp, pp);
      shifted(i, -h[i], i, 0, zm, pm);
      g.z_q[i] = (zp - zm) / (2 * h[i]);
      g.phi_q[i] = (pp - pm) / (2 * h[i]);
      g.z_qq[i][i] = (zp - 2 * z0 + zm) / (h[i] * h[i]);
      g.phi_qq[i][i] = (pp - 2 * p0 + pm) / (h[i] * h[i]);
      for (int j = 0; j < i; ++j) {
        double z1, p1, z2, p2, z3, p3, z4, p4;
        shifted(i, h[i], j, h[j], z1, p1);
        shifted(i, -h[i], j, -h[j], z2, p2);
        shifted(i, h[i], j, -h[j], z3, p3);
        shifted(i, -h[i], j, h[j], z4, p4);
        g.z_qq[i][j] = g.z_qq[j][i] = (z1 + z2 - z3 - z4) / (4 * h[i] * h[j]);
        g.phi_qq[i][j] = g.phi_qq[j][i] = (p1 + p2 - p3 - p4) / (4 * h[i] * h[j]);
      }
    }
  }

  /// Exact (z, phi) at (u_L, u_R, psi); fills the contact data when g is given.
  void solve(double uL, double uR, double psi, double& z, double& phi,
             dynamics::RelativeConstraint* g = nullptr) const {
    const double u[2] = {uL, uR};
    z = 0;
    phi = 0;
    for (int it = 0; it < 50; ++it) {
      double r[2], J[2][2];
      residual(u, psi, z, phi, r);
      const double h = 1e-7;
      double rz[2], rp[2];
      residual(u, psi, z + h, phi, rz);
      residual(u, psi, z, phi + h, rp);
      for (int i = 0; i < 2; ++i) {
        J[i][0] = (rz[i] - r[i]) / h;
        J[i][1] = (rp[i] - r[i]) / h;
      }
      const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      const double dz = (J[1][1] * r[0] - J[0][1] * r[1]) / det;
      const double dp = (-J[1][0] * r[0] + J[0][0] * r[1]) / det;
      z -= dz;
      phi -= dp;
      if (std::abs(dz) < 1e-17 && std::abs(dp) < 1e-17) break;
    }
    if (g) {
      double r[2], w[2];
      residual(u, psi, z, phi, r, w);
      for (int i = 0; i < 2; ++i) {
        const double s = i == 0 ? 1.0 : -1.0;
        g->wheel[i].r = radius(s, w[i]);
        g->wheel[i].axial = std::abs(w[i]);
        g->wheel[i].delta = std::atan(lambda_);
        g->wheel[i].ka = ka_;
        g->wheel[i].kb = kb_;
        g->wheel[i].flange = false;
      }
    }
  }

 private:
  double radius(double s, double w) const { return r0_ - lambda_ * (s * w - a0_); }

  // For each wheel: min over the rail line of (distance to the axle - cone radius); w = axial coordinate there.
  void residual(const double u[2], double psi, double z, double phi, double r[2], double* w_out = nullptr) const {
    const double e2x = -std::sin(psi) * std::cos(phi), e2y = std::cos(psi) * std::cos(phi), e2z = std::sin(phi);
    for (int i = 0; i < 2; ++i) {
      const double s = i == 0 ? 1.0 : -1.0;
      const double dy = s * a0_ - u[i], dz = -(r0_ + z);
      double X = 0;
      double w = 0, dist = 0;
      for (int it = 0; it < 50; ++it) {
        w = X * e2x + dy * e2y + dz * e2z;
        const double d2 = X * X + dy * dy + dz * dz;
        dist = std::sqrt(d2 - w * w);
        const double q = X - w * e2x;
        const double g1 = q / dist + s * lambda_ * e2x;              // dG/dX
        const double g2 = ((1 - e2x * e2x) * dist - q * q / dist) / (dist * dist);  // d2G/dX2
        const double step = g1 / g2;
        X -= step;
        if (std::abs(step) < 1e-16) break;
      }
      w = X * e2x + dy * e2y + dz * e2z;
      dist = std::sqrt(X * X + dy * dy + dz * dz - w * w);
      r[i] = dist - radius(s, w);
      if (w_out) w_out[i] = w;
    }
  }

  double lambda_, r0_, a0_, ka_, kb_;
};

}  // namespace wheelset::test
