#include "wheelset/geometry/contact_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::geometry {
namespace {


double lerp(double a, double b, double w) { return a + (b - a) * w; }

ContactPoint lerp_contact(const ContactPoint& a, const ContactPoint& b, double w) {
  ContactPoint c;
  c.y_rail = lerp(a.y_rail, b.y_rail, w);
  c.rail_local = lerp(a.rail_local, b.rail_local, w);
  c.wheel_local = lerp(a.wheel_local, b.wheel_local, w);
  c.k_wheel = lerp(a.k_wheel, b.k_wheel, w);
  c.k_rail = lerp(a.k_rail, b.k_rail, w);
  c.A = lerp(a.A, b.A, w);
  c.B = lerp(a.B, b.B, w);
  c.gap = lerp(a.gap, b.gap, w);
  c.r = lerp(a.r, b.r, w);
  c.delta = lerp(a.delta, b.delta, w);
  c.a = lerp(a.a, b.a, w);
  c.dr_dy = lerp(a.dr_dy, b.dr_dy, w);
  c.ddelta_dy = lerp(a.ddelta_dy, b.ddelta_dy, w);
  c.da_dy = lerp(a.da_dy, b.da_dy, w);
  c.r_psipsi = lerp(a.r_psipsi, b.r_psipsi, w);
  c.zone = w < 0.5 ? a.zone : b.zone;
  return c;
}

}  // namespace

ActiveTerms active_terms(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1) {
  const double w = (y - x0) / (x1 - x0);
  ActiveTerms t;
  t.r = core::hermite3(y, x0, x1, a.r, a.dr_dy, b.r, b.dr_dy);
  t.delta = core::hermite3(y, x0, x1, a.delta, a.ddelta_dy, b.delta, b.ddelta_dy);
  t.a = core::hermite3(y, x0, x1, a.a, a.da_dy, b.a, b.da_dy);
  t.r_psipsi = lerp(a.r_psipsi, b.r_psipsi, w);
  t.B = lerp(a.B, b.B, w);
  t.cos_delta = std::cos(t.delta.f);
  return t;
}

ActiveContact active_at(const ActiveTerms& t, double q) {
  ActiveContact r;
  r.r = t.r.f + q * t.r_psipsi;
  r.dr_dy = t.r.d1;
  r.delta = t.delta.f;
  r.ddelta_dy = t.delta.d1;
  r.a = t.a.f;
  r.da_dy = t.a.d1;
  r.A = t.cos_delta / (2 * r.r);
  r.B = t.B;
  return r;
}

ContactPoint interpolate_contact(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1,
                                 double q) {
  ContactPoint r = lerp_contact(a, b, (y - x0) / (x1 - x0));
  const ActiveContact c = interpolate_active(a, b, y, x0, x1, q);
  r.r = c.r;
  r.dr_dy = c.dr_dy;
  r.delta = c.delta;
  r.ddelta_dy = c.ddelta_dy;
  r.a = c.a;
  r.da_dy = c.da_dy;
  r.A = c.A;
  return r;
}

namespace {

/// Fills NaN derivatives of f (value, d1, d2 stored via accessors) with those of a not-a-knot spline.
template <class Get, class Set>
void fill_derivatives(std::vector<TablePoint>& b, Get get, Set set) {
  bool missing = false;
  for (const auto& p : b) {
    const core::Eval3 e = get(p);
    if (std::isnan(e.d1) || std::isnan(e.d2)) missing = true;
  }
  if (!missing) return;
  std::vector<double> x, v;
  for (const auto& p : b) {
    x.push_back(p.y);
    v.push_back(get(p).f);
  }
  const core::CubicSpline s(x, v);
  for (auto& p : b) {
    core::Eval3 e = get(p);
    const core::Eval3 se = s.eval(p.y);
    if (std::isnan(e.d1)) e.d1 = se.d1;
    if (std::isnan(e.d2)) e.d2 = se.d2;
    set(p, e);
  }
}

}  // namespace

const char* to_string(Zone z) { return z == Zone::flange ? "flange" : "tread"; }

ContactTable::ContactTable(std::vector<std::vector<TablePoint>> branches, TableEvents events, TableInfo info)
    : branches_(std::move(branches)), events_(std::move(events)), info_(std::move(info)) {
  if (branches_.empty()) throw InputError("contact table: no points");
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    auto& br = branches_[b];
    if (br.size() < 2) throw InputError(fmt::format("contact table: branch {} has fewer than 2 points", b));
    for (std::size_t k = 1; k < br.size(); ++k)
      if (!(br[k].y > br[k - 1].y))
        throw InputError(fmt::format("contact table: y must increase within a branch (branch {}, y = {} m after {} m)",
                                     b, format_value(br[k].y), format_value(br[k - 1].y)));
    if (b > 0 && branches_[b - 1].back().y > br.front().y + 1e-12)
      throw InputError(fmt::format("contact table: branch {} starts at y = {} m before the previous one ends", b,
                                   format_value(br.front().y)));
    fill_derivatives(br, [](const TablePoint& p) { return p.z; }, [](TablePoint& p, core::Eval3 e) { p.z = e; });
    fill_derivatives(br, [](const TablePoint& p) { return p.phi; }, [](TablePoint& p, core::Eval3 e) { p.phi = e; });
    for (int i = 0; i < 2; ++i) {
      auto fill = [&](auto member, auto dmember) {
        bool missing = false;
        for (const auto& p : br) missing |= std::isnan(p.wheel[i].contact[0].*dmember);
        if (!missing) return;
        std::vector<double> x, v;
        for (const auto& p : br) {
          x.push_back(p.y);
          v.push_back(p.wheel[i].contact[0].*member);
        }
        const core::CubicSpline s(x, v);
        for (auto& p : br)
          if (std::isnan(p.wheel[i].contact[0].*dmember)) p.wheel[i].contact[0].*dmember = s.eval(p.y).d1;
      };
      fill(&ContactPoint::r, &ContactPoint::dr_dy);
      fill(&ContactPoint::delta, &ContactPoint::ddelta_dy);
      fill(&ContactPoint::a, &ContactPoint::da_dy);
      for (auto& p : br)
        if (!std::isfinite(p.wheel[i].contact[0].r_psipsi)) p.wheel[i].contact[0].r_psipsi = 0;
    }
    // Yaw terms: fill isolated NaN (a failed yawed solve) from the neighbours, then spline.
    std::vector<double> x, z2, p2;
    for (const auto& p : br) {
      if (std::isfinite(p.z_psipsi) && std::isfinite(p.phi_psipsi)) {
        x.push_back(p.y);
        z2.push_back(p.z_psipsi);
        p2.push_back(p.phi_psipsi);
      }
    }
    if (x.size() >= 2) {
      z2_.emplace_back(x, z2);
      phi2_.emplace_back(x, p2);
    } else {
      const double y0 = br.front().y, y1 = br.back().y;
      const double zz = x.empty() ? 0.0 : z2[0], pp = x.empty() ? 0.0 : p2[0];
      const double xs[2] = {y0, y1}, zs[2] = {zz, zz}, ps[2] = {pp, pp};
      z2_.emplace_back(xs, zs);
      phi2_.emplace_back(xs, ps);
    }
  }
  y_min_ = branches_.front().front().y;
  y_max_ = branches_.back().back().y;
}

std::size_t ContactTable::size() const {
  std::size_t n = 0;
  for (const auto& b : branches_) n += b.size();
  return n;
}

std::vector<double> ContactTable::branch_boundaries() const {
  std::vector<double> out;
  for (std::size_t b = 1; b < branches_.size(); ++b) out.push_back(branches_[b].front().y);
  return out;
}

ContactTable::Prepared ContactTable::find(double y) const noexcept {
  Prepared p;
  p.y = y;
  if (y < y_min_ || y > y_max_) {
    p.in_range = false;
    y = std::clamp(y, y_min_, y_max_);
  }
  p.y_clamped = y;
  // Branch: the last one starting at or before y; at a boundary with y > 0 that is the outer (+y) branch; for y < 0
  // take the branch ending at y instead (the outer, -y side).
  std::size_t b = 0;
  {
    std::size_t lo = 0, hi = branches_.size();
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (branches_[mid].front().y <= y) lo = mid;
      else hi = mid;
    }
    b = lo;
    if (y < 0 && b > 0 && branches_[b].front().y == y) b = b - 1;
  }
  const auto& br = branches_[b];
  p.branch = b;
  // Interval: k with br[k].y <= y < br[k + 1].y (clamped to the branch); one k satisfies it. The branch's points lie
  // on the table's uniform grid but for its ends (at jumps): y's place between the ends, then a step or two either
  // way, finds it without searching the (large) points; bisection if not.
  const std::size_t last = br.size() - 2;
  auto holds = [&](std::size_t i) { return (i == 0 || br[i].y <= y) && (i == last || y < br[i + 1].y); };
  const double u = (y - br.front().y) / (br.back().y - br.front().y) * static_cast<double>(last + 1);
  std::size_t k = u > 0 ? std::min(static_cast<std::size_t>(u), last) : 0;
  for (int step = 0; step < 3 && !holds(k); ++step) {
    if (y < br[k].y) --k;  // (k > 0 here)
    else ++k;              // (k < last)
  }
  if (!holds(k)) {
    std::size_t lo = 0, hi = br.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (br[mid].y <= y) lo = mid;
      else hi = mid;
    }
    k = lo;
  }
  p.k = k;
  return p;
}

ContactTable::Prepared ContactTable::locate(double y) const noexcept {
  Prepared p = find(y);
  y = p.y_clamped;
  const TablePoint& p0 = branches_[p.branch][p.k];
  const TablePoint& p1 = branches_[p.branch][p.k + 1];
  p.z = core::hermite5(y, p0.y, p1.y, p0.z, p1.z);
  p.phi = core::hermite5(y, p0.y, p1.y, p0.phi, p1.phi);
  std::size_t hint_z = p.k, hint_phi = p.k;  // (the splines' knots are the branch's points, see find())
  p.z2 = z2_[p.branch].eval(y, hint_z);
  p.phi2 = phi2_[p.branch].eval(y, hint_phi);
  return p;
}

namespace {

// A quantity even in psi, f(y) + f2(y) psi^2/2, with its y-derivatives (to second order).
core::Eval3 even_in_psi(const core::Eval3& f, const core::Eval3& f2, double q) {
  return {f.f + q * f2.f, f.d1 + q * f2.d1, f.d2 + q * f2.d2};
}

}  // namespace

void ContactTable::shape(const Prepared& p, double psi, TableShape& s) noexcept {
  const core::Eval3 &z2 = p.z2, &p2 = p.phi2;
  const double q = 0.5 * psi * psi;
  s.psi = psi;
  const core::Eval3 z = even_in_psi(p.z, z2, q), ph = even_in_psi(p.phi, p2, q);
  s.z = z.f;
  s.z_y = z.d1;
  s.z_yy = z.d2;
  s.z_psi = z2.f * psi;
  s.z_psipsi = z2.f;
  s.z_ypsi = z2.d1 * psi;
  s.phi = ph.f;
  s.phi_y = ph.d1;
  s.phi_yy = ph.d2;
  s.phi_psi = p2.f * psi;
  s.phi_psipsi = p2.f;
  s.phi_ypsi = p2.d1 * psi;
}

void ContactTable::shape_at(double y, double psi, TableShape& s, core::Eval3 axial[2]) const noexcept {
  if (branches_.empty()) return;
  const Prepared p = locate(y);
  s.y = y;
  shape(p, psi, s);
  const TablePoint& p0 = branches_[p.branch][p.k];
  const TablePoint& p1 = branches_[p.branch][p.k + 1];
  for (int i = 0; i < 2; ++i) {
    const ContactPoint &a = p0.wheel[i].contact[0], &b = p1.wheel[i].contact[0];
    axial[i] = core::hermite3(p.y_clamped, p0.y, p1.y, a.a, a.da_dy, b.a, b.da_dy);  // as active_terms()
  }
}

core::Eval3 ContactTable::roll_at(double y, double psi) const noexcept {
  if (branches_.empty()) return {};
  const Prepared p = find(y);
  const TablePoint& p0 = branches_[p.branch][p.k];
  const TablePoint& p1 = branches_[p.branch][p.k + 1];
  std::size_t hint = p.k;
  return even_in_psi(core::hermite5(p.y_clamped, p0.y, p1.y, p0.phi, p1.phi), phi2_[p.branch].eval(p.y_clamped, hint),
                     0.5 * psi * psi);
}

ContactTable::Prepared ContactTable::prepare(double y) const noexcept {
  if (branches_.empty()) return {};
  Prepared p = locate(y);
  const TablePoint& p0 = branches_[p.branch][p.k];
  const TablePoint& p1 = branches_[p.branch][p.k + 1];
  for (int i = 0; i < 2; ++i)
    p.contact[i] = active_terms(p0.wheel[i].contact[0], p1.wheel[i].contact[0], p.y_clamped, p0.y, p1.y);
  return p;
}

void ContactTable::constraint_at(const Prepared& p, double psi, ConstraintSample& out) const noexcept {
  out.y = p.y;
  shape(p, psi, out);
  const double q = 0.5 * psi * psi;
  for (int i = 0; i < 2; ++i) {
    out.wheel[i] = active_at(p.contact[i], q);
    out.zone[i] = out.wheel[i].delta >= info_.flange_angle_threshold ? Zone::flange : Zone::tread;
  }
}

void ContactTable::constraint_at(double y, double psi, ConstraintSample& out) const noexcept {
  if (branches_.empty()) return;
  constraint_at(prepare(y), psi, out);
}

TableSample ContactTable::at(double y, double psi) const noexcept {
  TableSample s;
  s.y = y;
  s.psi = psi;
  if (branches_.empty()) return s;
  const Prepared iv = locate(y);
  s.in_range = iv.in_range;
  s.branch = static_cast<int>(iv.branch);
  shape(iv, psi, s);
  y = iv.y_clamped;
  const TablePoint& p0 = branches_[iv.branch][iv.k];
  const TablePoint& p1 = branches_[iv.branch][iv.k + 1];
  const double x0 = p0.y, x1 = p1.y, q = 0.5 * psi * psi;
  const double w = (y - x0) / (x1 - x0);
  for (int i = 0; i < 2; ++i) {
    const ContactPoint& a = p0.wheel[i].contact[0];
    const ContactPoint& c = p1.wheel[i].contact[0];
    ContactPoint r = interpolate_contact(a, c, y, x0, x1, q);
    r.gap = 0;
    r.zone = r.delta >= info_.flange_angle_threshold ? Zone::flange : Zone::tread;
    auto& wc = s.wheel[i];
    wc.count = 1;
    wc.contact[0] = r;
    const bool h0 = p0.wheel[i].count == 2, h1 = p1.wheel[i].count == 2;
    if (h0 && h1 && std::abs(p0.wheel[i].contact[1].wheel_local - p1.wheel[i].contact[1].wheel_local) < 2e-3) {
      wc.count = 2;
      wc.contact[1] = lerp_contact(p0.wheel[i].contact[1], p1.wheel[i].contact[1], w);
    } else if (h0 && (w == 0.0 || !h1) && w < 0.5) {
      wc.count = 2;
      wc.contact[1] = p0.wheel[i].contact[1];
    } else if (h1 && (w == 1.0 || !h0) && w >= 0.5) {
      wc.count = 2;
      wc.contact[1] = p1.wheel[i].contact[1];
    }
  }
  return s;
}

double ContactTable::delta_r(double y) const {
  const TableSample s = at(y);
  return s.wheel[0].contact[0].r - s.wheel[1].contact[0].r;
}

double ContactTable::contact_lead_sin(double delta, Side side, double psi, double phi) {
  const double sg = side_sign(side);
  double st = sg * std::tan(delta) * std::tan(psi);
  for (int it = 0; it < 4; ++it) {
    const double ct = std::sqrt(std::max(0.0, 1 - st * st));
    st = (sg * std::tan(delta) * std::sin(psi) * std::cos(phi) + ct * std::sin(psi) * std::sin(phi)) / std::cos(psi);
  }
  return st;
}

double ContactTable::contact_lead(const ContactPoint& c, Side side, double psi, double phi) {
  return c.r * contact_lead_sin(c.delta, side, psi, phi);
}

// ---- CSV ---------------------------------------------------------------------------------------------------------

}  // namespace wheelset::geometry
