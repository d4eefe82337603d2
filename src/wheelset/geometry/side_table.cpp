#include "wheelset/geometry/side_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::geometry {

SideTable::SideTable(Side side, std::vector<std::vector<SidePoint>> branches)
    : side_(side), branches_(std::move(branches)) {
  if (branches_.empty()) throw InputError("side table: no points");
  for (const auto& b : branches_) {
    if (b.size() < 2) throw InputError("side table: a branch has fewer than 2 points");
    for (std::size_t k = 1; k < b.size(); ++k)
      if (!(b[k].u > b[k - 1].u)) throw InputError("side table: u must increase within a branch");
  }
}

SideSample SideTable::at(double u) const noexcept {
  SideSample s;
  s.u = u;
  if (branches_.empty()) return s;
  if (u < u_min() || u > u_max()) {
    s.in_range = false;
    u = std::clamp(u, u_min(), u_max());
  }
  std::size_t b = 0;
  while (b + 1 < branches_.size() && branches_[b + 1].front().u <= u) ++b;
  // At a boundary take the outer branch (towards this wheel's flange for u on the flange side).
  const double sg = side_sign(side_);
  if (b > 0 && branches_[b].front().u == u && sg * u < 0) --b;
  const auto& br = branches_[b];
  std::size_t lo = 0, hi = br.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (br[mid].u <= u ? lo : hi) = mid;
  }
  const SidePoint& p0 = br[lo];
  const SidePoint& p1 = br[lo + 1];
  const core::Eval3 h = core::hermite5(u, p0.u, p1.u, p0.h, p1.h);
  s.h = h.f;
  s.h_u = h.d1;
  s.h_uu = h.d2;
  ContactPoint r = interpolate_contact(p0.contacts.contact[0], p1.contacts.contact[0], u, p0.u, p1.u);
  s.contact = r;
  return s;
}

FlexibleSample solve_flexible(const SideTable& L, const SideTable& R, double uL, double uR, double r0) {
  FlexibleSample out;
  double phi = 0;
  SideSample sl = L.at(uL), sr = R.at(uR);
  double rl = sl.contact.r, rr = sr.contact.r, aL = sl.contact.a, aR = sr.contact.a;
  for (int it = 0; it < 60; ++it) {
    sl = L.at(uL + rl * phi);
    sr = R.at(uR + rr * phi);
    rl = sl.contact.r;
    rr = sr.contact.r;
    aL = sl.contact.a;
    aR = sr.contact.a;
    const double A = aL + aR;
    const double D = sl.h - sr.h - A * phi;
    const double dD = sl.h_u * rl - sr.h_u * rr - A;
    if (!(std::abs(dD) > 1e-12)) return out;
    const double step = -D / dD;
    phi += step;
    if (std::abs(step) < 1e-15) {
      out.converged = true;
      break;
    }
  }
  if (!out.converged) return out;
  sl = L.at(uL + rl * phi);
  sr = R.at(uR + rr * phi);
  if (!sl.in_range || !sr.in_range) {
    out.converged = false;
    return out;
  }
  const double A = aL + aR;
  const double hc = sl.h - aL * phi;
  out.z = hc - r0;
  out.phi = phi;
  // Implicit derivatives of G(phi; uL, uR) = hL(uL + rL phi) - hR(uR + rR phi) - A phi = 0 with r_i, a_i held
  // at their values at the solution (their variation is a further O(phi) correction).
  const double Gp = sl.h_u * rl - sr.h_u * rr - A;
  const double Gpp = sl.h_uu * rl * rl - sr.h_uu * rr * rr;
  const std::array<double, 2> Gu{sl.h_u, -sr.h_u};
  const std::array<double, 2> Gpu{sl.h_uu * rl, -sr.h_uu * rr};
  const std::array<double, 2> Guu{sl.h_uu, -sr.h_uu};
  for (int i = 0; i < 2; ++i) out.phi_u[i] = -Gu[i] / Gp;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double Gij = (i == j) ? Guu[i] : 0.0;
      out.phi_uu[i][j] =
          -(Gpp * out.phi_u[i] * out.phi_u[j] + Gpu[i] * out.phi_u[j] + Gpu[j] * out.phi_u[i] + Gij) / Gp;
    }
  // h_c = hL(wL) - aL phi, wL = uL + rL phi.
  for (int i = 0; i < 2; ++i) {
    const double dw_i = (i == 0 ? 1.0 : 0.0) + rl * out.phi_u[i];
    out.z_u[i] = sl.h_u * dw_i - aL * out.phi_u[i];
    for (int j = 0; j < 2; ++j) {
      const double dw_j = (j == 0 ? 1.0 : 0.0) + rl * out.phi_u[j];
      out.z_uu[i][j] = sl.h_uu * dw_i * dw_j + sl.h_u * rl * out.phi_uu[i][j] - aL * out.phi_uu[i][j];
    }
  }
  out.contact = {sl.contact, sr.contact};
  return out;
}

}  // namespace wheelset::geometry
