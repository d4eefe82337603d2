// The contact-table CSV format (docs/geometry.md): a '#' header with '#@ key = value' annotations (read by
// io/annotated_text), one header row of "name [unit]" columns, one row per tabulated point.
#include "wheelset/io/contact_table_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "wheelset/core/atomic_file.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/annotated_text.hpp"
#include "wheelset/io/csv_number.hpp"

namespace wheelset::io {

using geometry::ContactPoint;
using geometry::TableEvents;
using geometry::TableInfo;
using geometry::TablePoint;
using geometry::Zone;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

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

std::string num(double v) {  // {:.12g}, or empty
  std::string s;
  if (std::isfinite(v)) append_g(s, v, 12);
  return s;
}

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

void write_contact_table(const geometry::ContactTable& table, const std::filesystem::path& path) {
  std::string out;
  out += "# wheelset contact table (rigid wheel-rail contact constraint versus lateral displacement y)\n";
  out += fmt::format("# set-up: {}\n", table.info().description);
  out += "# frames and signs: docs/conventions.md; y left, z up, phi raises the left wheel; SI units\n";
  out += fmt::format("#@ r0 = {:.12g}\n", table.info().r0);
  out += fmt::format("#@ two_point_tolerance = {:.12g}\n", table.info().two_point_tolerance);
  out += fmt::format("#@ flange_angle_threshold = {:.12g}\n", table.info().flange_angle_threshold);
  const char* sn[2] = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    const auto& e = table.events().side[i];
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
  out += fmt::format("#@ end_reason_min = {}\n#@ end_reason_max = {}\n", table.events().end_reason_min, table.events().end_reason_max);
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
  for (std::size_t b = 0; b < table.branches().size(); ++b) {
    for (const auto& p : table.branches()[b]) {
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

namespace {

// The cells of a table file: the column of each name, and the rows (NaN where a cell is empty).
struct Cells {
  std::map<std::string, std::size_t> col;
  struct Row {
    std::vector<double> v;
    int line;
  };
  std::vector<Row> rows;
};

Cells read_cells(const AnnotatedText& text, const std::string& where) {
  Cells out;
  std::vector<std::string> names;
  std::map<std::string, std::size_t>& col = out.col;
  std::vector<Cells::Row>& rows = out.rows;
  for (const AnnotatedText::Line& data : text.data) {
    const int ln = data.number;
    const std::string& line = data.text;
    std::vector<std::string> cells;
    {
      std::string cell;
      std::istringstream ss(line);
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (line.back() == ',') cells.emplace_back();
    }
    if (names.empty()) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        std::string n = cells[k];
        if (const auto br = n.find('['); br != std::string::npos) n = n.substr(0, br);
        n = trim(n);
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
    Cells::Row r;
    r.line = ln;
    r.v.assign(names.size(), kNaN);
    for (std::size_t k = 0; k < cells.size() && k < names.size(); ++k) {
      const std::string c = trim(cells[k]);
      if (c.empty()) continue;
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str())
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", where, ln, names[k], cells[k]));
      r.v[k] = v;
    }
    rows.push_back(std::move(r));
  }
  return out;
}

// The tabulated points, one vector per branch.
std::vector<std::vector<TablePoint>> table_points(const Cells& cells, const std::string& where) {
  if (cells.rows.size() < 2) throw InputError(fmt::format("{}: the contact table needs at least 2 rows", where));
  auto get = [&](const Cells::Row& r, const std::string& n) { return cells.col.count(n) ? r.v[cells.col.at(n)] : kNaN; };
  auto need = [&](const Cells::Row& r, const std::string& n, const char* unit) {
    const double v = get(r, n);
    if (!std::isfinite(v))
      throw InputError(fmt::format("{}:{}: column '{}' [{}] must be a finite number", where, r.line, n, unit));
    return v;
  };
  std::vector<std::vector<TablePoint>> branches(1);
  double last_branch = kNaN;
  for (const auto& r : cells.rows) {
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
    // A wheelset's centre rises by millimetres and rolls by milliradians: a table far beyond is not a table of a
    // wheelset on its rails (e.g. a column in mm, or a corrupt file).
    if (std::abs(p.y) > 0.1 || std::abs(p.z.f) > 0.1 || std::abs(p.phi.f) > 0.5)
      throw InputError(fmt::format("{}:{}: y = {} m, z = {} m, phi = {} rad: beyond a wheelset on its rails (|y|, |z| "
                                   "<= 0.1 m, |phi| <= 0.5 rad; the table is in SI units)",
                                   where, r.line, format_value(p.y), format_value(p.z.f), format_value(p.phi.f)));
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
      if (c.r > 2.0 || c.a > 2.0 || std::abs(c.delta) > 1.6)
        throw InputError(fmt::format("{}:{}: r{} = {} m, a{} = {} m, delta{} = {} rad: beyond a wheel on its rail (r, a "
                                     "<= 2 m, |delta| <= 1.6 rad; SI units)", where, r.line, s, format_value(c.r), s,
                                     format_value(c.a), s, format_value(c.delta)));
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
  const double y0 = branches.front().front().y, y1 = branches.back().back().y;
  if (!(y0 <= 0 && y1 >= 0))
    throw InputError(fmt::format("{}: the contact table covers y from {} to {} m only: it must contain the centred "
                                 "wheelset, y = 0", where, format_value(y0), format_value(y1)));
  return branches;
}

}  // namespace

geometry::ContactTable read_contact_table(const std::filesystem::path& path) {
  const std::string where = path.string();
  const AnnotatedText text = parse_annotated(read_lines(path, "contact table"), where);
  std::map<std::string, std::string> meta;
  for (const auto& [key, a] : text.annotations) meta[key] = a.value;
  const Cells cells = read_cells(text, where);
  std::vector<std::vector<TablePoint>> branches = table_points(cells, where);
  TableInfo info;
  auto meta_num = [&](const char* k, double fallback) {
    if (!meta.count(k) || meta.at(k).empty()) return fallback;
    return std::strtod(meta.at(k).c_str(), nullptr);
  };
  info.r0 = meta_num("r0", info.r0);
  info.two_point_tolerance = meta_num("two_point_tolerance", info.two_point_tolerance);
  info.flange_angle_threshold = meta_num("flange_angle_threshold", info.flange_angle_threshold);
  info.has_yaw = cells.col.count("z_psipsi") > 0;
  info.has_curvatures = cells.col.count("k_wheel_L") > 0;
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
  return geometry::ContactTable(std::move(branches), std::move(ev), std::move(info));
}

}  // namespace wheelset::io
