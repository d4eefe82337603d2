#include "wheelset/geometry/contact_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"

namespace wheelset::geometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

ContactPoint interpolate_contact(const ContactPoint& a, const ContactPoint& b, double y, double x0, double x1,
                                 double q) {
  ContactPoint r = lerp_contact(a, b, (y - x0) / (x1 - x0));
  const core::Eval3 er = core::hermite3(y, x0, x1, a.r, a.dr_dy, b.r, b.dr_dy);
  const core::Eval3 ed = core::hermite3(y, x0, x1, a.delta, a.ddelta_dy, b.delta, b.ddelta_dy);
  const core::Eval3 ea = core::hermite3(y, x0, x1, a.a, a.da_dy, b.a, b.da_dy);
  r.r = er.f + q * r.r_psipsi;
  r.dr_dy = er.d1;
  r.delta = ed.f;
  r.ddelta_dy = ed.d1;
  r.a = ea.f;
  r.da_dy = ea.d1;
  r.A = std::cos(r.delta) / (2 * r.r);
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

TableSample ContactTable::at(double y, double psi) const noexcept {
  TableSample s;
  s.y = y;
  s.psi = psi;
  if (branches_.empty()) return s;
  if (y < y_min_ || y > y_max_) {
    s.in_range = false;
    y = std::clamp(y, y_min_, y_max_);
  }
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
  s.branch = static_cast<int>(b);
  // Interval: k with br[k].y <= y < br[k + 1].y (clamped to the branch). The yaw splines' knots are the branch's
  // points (less any failed yawed solve) in one array of doubles, far quicker to search than the (large) points:
  // their interval is tried first.
  const std::size_t last = br.size() - 2;
  std::size_t k = std::min(z2_[b].interval(y), last);
  if (!((k == 0 || br[k].y <= y) && (k == last || y < br[k + 1].y))) {
    std::size_t lo = 0, hi = br.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (br[mid].y <= y) lo = mid;
      else hi = mid;
    }
    k = lo;
  }
  const TablePoint& p0 = br[k];
  const TablePoint& p1 = br[k + 1];
  const double x0 = p0.y, x1 = p1.y;
  const core::Eval3 z = core::hermite5(y, x0, x1, p0.z, p1.z);
  const core::Eval3 ph = core::hermite5(y, x0, x1, p0.phi, p1.phi);
  std::size_t hint_z = k, hint_phi = k;  // (the splines' knots are the branch's points, see above)
  const core::Eval3 z2 = z2_[b].eval(y, hint_z), p2 = phi2_[b].eval(y, hint_phi);
  const double q = 0.5 * psi * psi;
  s.z = z.f + q * z2.f;
  s.z_y = z.d1 + q * z2.d1;
  s.z_yy = z.d2 + q * z2.d2;
  s.z_psi = z2.f * psi;
  s.z_psipsi = z2.f;
  s.z_ypsi = z2.d1 * psi;
  s.phi = ph.f + q * p2.f;
  s.phi_y = ph.d1 + q * p2.d1;
  s.phi_yy = ph.d2 + q * p2.d2;
  s.phi_psi = p2.f * psi;
  s.phi_psipsi = p2.f;
  s.phi_ypsi = p2.d1 * psi;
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

namespace {

struct Column {
  const char* name;
  const char* unit;
  const char* meaning;
  bool required;
};

// Per-side columns; "{s}" is L or R.
const std::vector<Column>& base_columns() {
  static const std::vector<Column> c{
      {"y", "m", "wheelset lateral displacement, positive to the left", true},
      {"branch", "-", "contact branch index (a contact jump starts a new branch; the jump y appears twice)", false},
      {"z", "m", "centre height above the rail-top plane minus the mean nominal rolling radius", true},
      {"z_y", "-", "dz/dy", false},
      {"z_yy", "1/m", "d2z/dy2", false},
      {"phi", "rad", "roll, positive raises the left wheel", true},
      {"phi_y", "rad/m", "dphi/dy", false},
      {"phi_yy", "rad/m^2", "d2phi/dy2", false},
      {"z_psipsi", "m/rad^2", "d2z/dpsi2 at psi = 0 (z is even in psi)", false},
      {"phi_psipsi", "1/rad", "d2phi/dpsi2 at psi = 0", false},
  };
  return c;
}

const std::vector<Column>& side_columns() {
  static const std::vector<Column> c{
      {"r", "m", "rolling radius of the active contact", true},
      {"dr_dy", "-", "dr/dy", false},
      {"delta", "rad", "contact angle relative to the axle, > 0 towards the track centre", true},
      {"ddelta_dy", "rad/m", "ddelta/dy", false},
      {"a", "m", "axial distance of the contact circle from the wheelset centre (> 0)", true},
      {"da_dy", "-", "da/dy", false},
      {"y_rail", "m", "lateral position of the contact point, track frame", false},
      {"rail_local", "m", "contact point from the rail gauge point (origin), towards the field side", false},
      {"wheel_local", "m", "contact point on the wheel profile from the taping line, towards the field side", false},
      {"k_wheel", "1/m", "wheel transverse curvature at the contact, convex > 0", false},
      {"k_rail", "1/m", "rail transverse curvature at the contact, convex > 0", false},
      {"A", "1/m", "Hertz gap coefficient, rolling direction, cos(delta)/(2r)", false},
      {"B", "1/m", "Hertz gap coefficient, lateral, (k_wheel + k_rail)/2", false},
      {"zone", "-", "0 tread, 1 flange", false},
      {"r_psipsi", "m/rad^2", "d2r/dpsi2 of the active contact at psi = 0", false},
      {"gap2", "m", "vertical gap of the second candidate contact (empty if none; 0 = two-point contact)", false},
      {"r2", "m", "second contact: rolling radius", false},
      {"delta2", "rad", "second contact: contact angle", false},
      {"a2", "m", "second contact: axial distance", false},
      {"y_rail2", "m", "second contact: lateral position on the rail, track frame", false},
      {"rail_local2", "m", "second contact: from the rail gauge point", false},
      {"wheel_local2", "m", "second contact: on the wheel profile", false},
      {"k_wheel2", "1/m", "second contact: wheel transverse curvature", false},
      {"k_rail2", "1/m", "second contact: rail transverse curvature", false},
      {"A2", "1/m", "second contact: Hertz A", false},
      {"B2", "1/m", "second contact: Hertz B", false},
  };
  return c;
}

double* side_field(ContactPoint& c, std::size_t k) {
  switch (k) {
    case 0: return &c.r;
    case 1: return &c.dr_dy;
    case 2: return &c.delta;
    case 3: return &c.ddelta_dy;
    case 4: return &c.a;
    case 5: return &c.da_dy;
    case 6: return &c.y_rail;
    case 7: return &c.rail_local;
    case 8: return &c.wheel_local;
    case 9: return &c.k_wheel;
    case 10: return &c.k_rail;
    case 11: return &c.A;
    case 12: return &c.B;
    default: return nullptr;
  }
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.12g}", v) : std::string(); }

}  // namespace

std::vector<std::string> contact_table_csv_columns() {
  std::vector<std::string> out;
  for (const auto& c : base_columns())
    out.push_back(fmt::format("{} [{}]: {}{}", c.name, c.unit, c.meaning, c.required ? " (required)" : ""));
  for (const char* s : {"L", "R"})
    for (const auto& c : side_columns())
      out.push_back(fmt::format("{}_{} [{}]: {} wheel, {}{}", c.name, s, c.unit, s[0] == 'L' ? "left" : "right",
                                c.meaning, c.required ? " (required)" : ""));
  return out;
}

void ContactTable::write_csv(const std::filesystem::path& path) const {
  std::string out;
  out += "# wheelset contact table (rigid wheel-rail contact constraint versus lateral displacement y)\n";
  out += fmt::format("# set-up: {}\n", info_.description);
  out += "# frames and signs: docs/conventions.md; y left, z up, phi raises the left wheel; SI units\n";
  out += fmt::format("#@ r0 = {:.12g}\n", info_.r0);
  out += fmt::format("#@ two_point_tolerance = {:.12g}\n", info_.two_point_tolerance);
  out += fmt::format("#@ flange_angle_threshold = {:.12g}\n", info_.flange_angle_threshold);
  const char* sn[2] = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    const auto& e = events_.side[i];
    out += fmt::format("#@ flange_onset_y_{} = {}\n", sn[i], num(e.flange_onset_y));
    out += fmt::format("#@ max_contact_angle_{} = {}\n", sn[i], num(e.max_contact_angle));
    out += fmt::format("#@ max_contact_angle_y_{} = {}\n", sn[i], num(e.max_contact_angle_y));
    out += fmt::format("#@ climb_limit_y_{} = {}\n", sn[i], num(e.climb_limit_y));
    std::string j;
    for (double v : e.jump_y) {
      if (!j.empty()) j += ' ';
      j += num(v);
    }
    out += fmt::format("#@ jump_y_{} = {}\n", sn[i], j);
  }
  out += fmt::format("#@ end_reason_min = {}\n#@ end_reason_max = {}\n", events_.end_reason_min, events_.end_reason_max);
  out += "# columns:\n";
  for (const auto& c : contact_table_csv_columns()) out += fmt::format("#   {}\n", c);
  // Header row.
  std::string head;
  for (const auto& c : base_columns()) {
    if (!head.empty()) head += ',';
    head += fmt::format("{} [{}]", c.name, c.unit);
  }
  for (const char* s : {"L", "R"})
    for (const auto& c : side_columns()) head += fmt::format(",{}_{} [{}]", c.name, s, c.unit);
  out += head;
  out += '\n';
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    for (const auto& p : branches_[b]) {
      std::string row = fmt::format("{},{},{},{},{},{},{},{},{},{}", num(p.y), b, num(p.z.f), num(p.z.d1), num(p.z.d2),
                                    num(p.phi.f), num(p.phi.d1), num(p.phi.d2), num(p.z_psipsi), num(p.phi_psipsi));
      for (int i = 0; i < 2; ++i) {
        ContactPoint c0 = p.wheel[i].contact[0];
        for (std::size_t k = 0; k < 13; ++k) {
          row += ',';
          row += num(*side_field(c0, k));
        }
        row += fmt::format(",{},{}", c0.zone == Zone::flange ? 1 : 0, num(c0.r_psipsi));
        if (p.wheel[i].count == 2) {
          ContactPoint c1 = p.wheel[i].contact[1];
          row += ',';
          row += num(c1.gap);
          for (std::size_t k : {0u, 2u, 4u, 6u, 7u, 8u, 9u, 10u, 11u, 12u}) {
            row += ',';
            row += num(*side_field(c1, k));
          }
        } else {
          row += ",,,,,,,,,,,";
        }
      }
      out += row;
      out += '\n';
    }
  }
  core::write_file_atomic(path, out);
}

ContactTable ContactTable::read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(fmt::format("cannot open contact table '{}'", path.string()));
  const std::string where = path.string();
  std::map<std::string, std::string> meta;
  std::vector<std::string> names;
  std::map<std::string, std::size_t> col;
  struct Row {
    std::vector<double> v;
    int line;
  };
  std::vector<Row> rows;
  int ln = 0;
  for (std::string line; std::getline(in, line);) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("#@", 0) == 0) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) {
        auto trim = [](std::string s) {
          const auto b = s.find_first_not_of(" \t");
          const auto e = s.find_last_not_of(" \t");
          return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
        };
        meta[trim(line.substr(2, eq - 2))] = trim(line.substr(eq + 1));
      }
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    {
      std::string cell;
      std::istringstream ss(line);
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (!line.empty() && line.back() == ',') cells.emplace_back();
    }
    if (names.empty()) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        std::string n = cells[k];
        if (const auto br = n.find('['); br != std::string::npos) n = n.substr(0, br);
        while (!n.empty() && (n.back() == ' ' || n.back() == '\t')) n.pop_back();
        while (!n.empty() && (n.front() == ' ' || n.front() == '\t')) n.erase(n.begin());
        names.push_back(n);
        col[n] = k;
      }
      for (const auto& c : base_columns())
        if (c.required && !col.count(c.name))
          throw InputError(fmt::format("{}:{}: the contact table has no '{}' column ({} [{}])", where, ln, c.name,
                                       c.meaning, c.unit));
      for (const char* s : {"L", "R"})
        for (const auto& c : side_columns())
          if (c.required && !col.count(fmt::format("{}_{}", c.name, s)))
            throw InputError(fmt::format("{}:{}: the contact table has no '{}_{}' column ({} [{}])", where, ln, c.name,
                                         s, c.meaning, c.unit));
      continue;
    }
    Row r;
    r.line = ln;
    r.v.assign(names.size(), kNaN);
    for (std::size_t k = 0; k < cells.size() && k < names.size(); ++k) {
      std::string c = cells[k];
      const auto b = c.find_first_not_of(" \t");
      if (b == std::string::npos) continue;
      c = c.substr(b);
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str())
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", where, ln, names[k], cells[k]));
      r.v[k] = v;
    }
    rows.push_back(std::move(r));
  }
  if (rows.size() < 2) throw InputError(fmt::format("{}: the contact table needs at least 2 rows", where));
  auto get = [&](const Row& r, const std::string& n) { return col.count(n) ? r.v[col.at(n)] : kNaN; };
  auto need = [&](const Row& r, const std::string& n, const char* unit) {
    const double v = get(r, n);
    if (!std::isfinite(v))
      throw InputError(fmt::format("{}:{}: column '{}' [{}] must be a finite number", where, r.line, n, unit));
    return v;
  };
  std::vector<std::vector<TablePoint>> branches(1);
  double last_branch = kNaN;
  for (const auto& r : rows) {
    TablePoint p;
    p.y = need(r, "y", "m");
    const double b = get(r, "branch");
    const bool new_branch = !branches.back().empty() &&
                            ((std::isfinite(b) && std::isfinite(last_branch) && b != last_branch) ||
                             (!std::isfinite(b) && p.y == branches.back().back().y));
    if (!branches.back().empty() && p.y < branches.back().back().y)
      throw InputError(fmt::format("{}:{}: y must not decrease ({} m after {} m)", where, r.line, format_value(p.y),
                                   format_value(branches.back().back().y)));
    if (new_branch) branches.emplace_back();
    last_branch = b;
    p.z = {need(r, "z", "m"), get(r, "z_y"), get(r, "z_yy")};
    p.phi = {need(r, "phi", "rad"), get(r, "phi_y"), get(r, "phi_yy")};
    p.z_psipsi = get(r, "z_psipsi");
    p.phi_psipsi = get(r, "phi_psipsi");
    for (int i = 0; i < 2; ++i) {
      const std::string s = i == 0 ? "_L" : "_R";
      auto& wc = p.wheel[i];
      wc.count = 1;
      ContactPoint& c = wc.contact[0];
      for (std::size_t k = 0; k < 13; ++k) *side_field(c, k) = get(r, std::string(side_columns()[k].name) + s);
      c.r = need(r, "r" + s, "m");
      c.delta = need(r, "delta" + s, "rad");
      c.a = need(r, "a" + s, "m");
      if (!(c.r > 0) || !(c.a > 0))
        throw InputError(fmt::format("{}:{}: r{} and a{} must be > 0 m", where, r.line, s, s));
      const double zone = get(r, "zone" + s);
      c.zone = std::isfinite(zone) && zone != 0 ? Zone::flange : Zone::tread;
      c.r_psipsi = get(r, "r_psipsi" + s);
      if (std::isnan(c.A)) c.A = std::cos(c.delta) / (2 * c.r);
      const double gap2 = get(r, "gap2" + s);
      if (std::isfinite(gap2)) {
        wc.count = 2;
        ContactPoint& c1 = wc.contact[1];
        c1.gap = gap2;
        const char* n2[] = {"r2", "delta2", "a2", "y_rail2", "rail_local2", "wheel_local2", "k_wheel2", "k_rail2", "A2", "B2"};
        double* f2[] = {&c1.r, &c1.delta, &c1.a, &c1.y_rail, &c1.rail_local, &c1.wheel_local, &c1.k_wheel, &c1.k_rail, &c1.A, &c1.B};
        for (std::size_t k = 0; k < 10; ++k) *f2[k] = get(r, std::string(n2[k]) + s);
      }
    }
    branches.back().push_back(p);
  }
  TableInfo info;
  auto meta_num = [&](const char* k, double fallback) {
    if (!meta.count(k) || meta.at(k).empty()) return fallback;
    return std::strtod(meta.at(k).c_str(), nullptr);
  };
  info.r0 = meta_num("r0", info.r0);
  info.two_point_tolerance = meta_num("two_point_tolerance", info.two_point_tolerance);
  info.flange_angle_threshold = meta_num("flange_angle_threshold", info.flange_angle_threshold);
  info.has_yaw = col.count("z_psipsi") > 0;
  info.has_curvatures = col.count("k_wheel_L") > 0;
  info.description = fmt::format("read from {}", where);
  TableEvents ev;
  const char* sn[2] = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    auto& e = ev.side[i];
    e.flange_onset_y = meta_num(fmt::format("flange_onset_y_{}", sn[i]).c_str(), kNaN);
    e.max_contact_angle = meta_num(fmt::format("max_contact_angle_{}", sn[i]).c_str(), kNaN);
    e.max_contact_angle_y = meta_num(fmt::format("max_contact_angle_y_{}", sn[i]).c_str(), kNaN);
    e.climb_limit_y = meta_num(fmt::format("climb_limit_y_{}", sn[i]).c_str(), kNaN);
    if (const auto it = meta.find(fmt::format("jump_y_{}", sn[i])); it != meta.end()) {
      std::istringstream ss(it->second);
      for (double v; ss >> v;) e.jump_y.push_back(v);
    }
    // Events not given in the header: from the data (maximum angle).
    if (std::isnan(e.max_contact_angle)) {
      double best = -1e300, yb = kNaN;
      for (const auto& b : branches)
        for (const auto& p : b)
          if (p.wheel[i].contact[0].delta > best) {
            best = p.wheel[i].contact[0].delta;
            yb = p.y;
          }
      e.max_contact_angle = best;
      e.max_contact_angle_y = yb;
    }
  }
  if (meta.count("end_reason_min")) ev.end_reason_min = meta.at("end_reason_min");
  if (meta.count("end_reason_max")) ev.end_reason_max = meta.at("end_reason_max");
  return ContactTable(std::move(branches), std::move(ev), std::move(info));
}

}  // namespace wheelset::geometry
