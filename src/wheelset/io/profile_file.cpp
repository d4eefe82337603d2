#include "wheelset/io/profile_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/annotated_text.hpp"

namespace wheelset::io {

using profile::Profile;
using profile::ProfileKind;
using profile::ProfilePoint;
using profile::Curve;
using profile::Piece;
namespace {

struct RawPoint {
  double y, z;
  int line;
};

struct RawFile {
  std::vector<RawPoint> points;
  std::map<std::string, std::string> header;  // lower-case keys
  std::map<std::string, int> header_line;
};

/// Parses up to `want` numbers from s (separators: whitespace, comma, semicolon). Returns how many were read;
/// `bad` receives the first token that is not a number.
int parse_numbers(const std::string& s, double* out, int want, std::string& bad) {
  std::string t = s;
  for (char& c : t)
    if (c == ',' || c == ';' || c == '\t') c = ' ';
  std::istringstream ss(t);
  int n = 0;
  for (std::string tok; ss >> tok;) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') {
      bad = tok;
      return n;
    }
    if (n < want) out[n] = v;
    ++n;
  }
  return n;
}

RawFile parse_text(const std::filesystem::path& path, const std::vector<std::string>& lines) {
  RawFile f;
  const AnnotatedText t = parse_annotated(lines, path.string());
  for (const auto& [key, a] : t.annotations) {
    f.header[key] = a.value;
    f.header_line[key] = a.line;
  }
  for (const AnnotatedText::Line& l : t.data) {
    double v[2];
    std::string bad;
    const int n = parse_numbers(l.text, v, 2, bad);
    if (!bad.empty() || n < 2)
      throw InputError(fmt::format("{}:{}: expected two numbers 'y z', got '{}'", path.string(), l.number, l.text));
    f.points.push_back({v[0], v[1], l.number});
  }
  return f;
}

RawFile parse_simpack(const std::filesystem::path& path, const std::vector<std::string>& lines) {
  RawFile f;
  bool in_points = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    std::string l = lines[i];
    if (const auto h = l.find('!'); h != std::string::npos) l.erase(h);
    l = trim(l);
    if (l.empty()) continue;
    const std::string ll = lower(l);
    if (ll == "point.begin") { in_points = true; continue; }
    if (ll == "point.end") { in_points = false; continue; }
    if (in_points) {
      double v[3];
      std::string bad;
      const int n = parse_numbers(l, v, 3, bad);
      if (!bad.empty() || n < 2)
        throw InputError(fmt::format("{}:{}: expected 'y z [weight]' in point.begin .. point.end, got '{}'",
                                     path.string(), ln, l));
      f.points.push_back({v[0], v[1], ln});
      continue;
    }
    if (const auto eq = l.find('='); eq != std::string::npos) {
      const std::string key = lower(trim(l.substr(0, eq)));
      std::string val = trim(l.substr(eq + 1));
      if (val.size() >= 2 && val.front() == '\'' && val.back() == '\'') val = val.substr(1, val.size() - 2);
      f.header[key] = val;
      f.header_line[key] = ln;
    }
  }
  if (f.points.empty())
    throw InputError(fmt::format("{}: no 'point.begin' ... 'point.end' block with points", path.string()));
  return f;
}

RawFile parse_miniprof(const std::filesystem::path& /*path*/, const std::vector<std::string>& lines) {
  RawFile f;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    std::string l = trim(lines[i]);
    if (!l.empty() && l.front() == '"') l = trim(l.substr(1));
    if (l.empty()) continue;
    double v[2];
    std::string bad;
    const int n = parse_numbers(l, v, 2, bad);
    if (bad.empty() && n >= 2) {
      f.points.push_back({v[0], v[1], ln});
    } else if (const auto eq = l.find('='); eq != std::string::npos && f.points.empty()) {
      f.header[lower(trim(l.substr(0, eq)))] = trim(l.substr(eq + 1));
      f.header_line[lower(trim(l.substr(0, eq)))] = ln;
    } else if (!f.points.empty()) {
      break;  // text after the data block ends it
    }
  }
  return f;
}

double header_number(const RawFile& f, const std::string& key, const std::filesystem::path& path) {
  const std::string& v = f.header.at(key);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || !trim(end).empty() || !std::isfinite(x))
    throw InputError(fmt::format("{}:{}: '{}' must be a number, got '{}'", path.string(), f.header_line.at(key), key, v));
  return x;
}

std::string header_choice(const RawFile& f, const std::string& key, const std::vector<std::string>& choices,
                          const std::filesystem::path& path) {
  const std::string v = lower(f.header.at(key));
  for (const auto& c : choices)
    if (v == c) return v;
  std::string all;
  for (const auto& c : choices) all += (all.empty() ? "" : ", ") + c;
  throw InputError(fmt::format("{}:{}: '{}' must be one of {}, got '{}'", path.string(), f.header_line.at(key), key,
                               all, f.header.at(key)));
}

/// Signed area test for the crossing of segments p1p2 and p3p4 (proper crossings only).
bool segments_cross(const RawPoint& p1, const RawPoint& p2, const RawPoint& p3, const RawPoint& p4) {
  auto orient = [](const RawPoint& a, const RawPoint& b, const RawPoint& c) {
    return (b.y - a.y) * (c.z - a.z) - (b.z - a.z) * (c.y - a.y);
  };
  const double d1 = orient(p3, p4, p1), d2 = orient(p3, p4, p2), d3 = orient(p1, p2, p3), d4 = orient(p1, p2, p4);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

/// Checks on the raw point list (file units). `scale` converts to metres for the tolerances.
void check_raw(const std::vector<RawPoint>& p, const std::string& where, double scale) {
  if (p.size() < 10)
    throw InputError(fmt::format("{}: a profile needs at least 10 points, got {}", where, p.size()));
  for (const auto& q : p)
    if (!std::isfinite(q.y) || !std::isfinite(q.z))
      throw InputError(fmt::format("{}:{}: point ({}, {}) is not finite", where, q.line, q.y, q.z));
  const double eps = 1e-10 / scale;  // 0.1 nm in file units
  for (std::size_t i = 1; i < p.size(); ++i)
    if (std::abs(p[i].y - p[i - 1].y) <= eps && std::abs(p[i].z - p[i - 1].z) <= eps)
      throw InputError(fmt::format("{}:{}: duplicate point ({}, {}), the same as line {}", where, p[i].line, p[i].y,
                                   p[i].z, p[i - 1].line));
  // Self-intersection (only possible when y is not monotone; O(n^2) then, acceptable for a bad file).
  const bool increasing = p.back().y > p.front().y;
  std::size_t turn = 0;
  for (std::size_t i = 1; i < p.size() && turn == 0; ++i) {
    const double dy = p[i].y - p[i - 1].y;
    if (increasing ? dy <= 0 : dy >= 0) turn = i;
  }
  if (turn == 0) return;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    for (std::size_t j = i + 2; j + 1 < p.size(); ++j)
      if (segments_cross(p[i], p[i + 1], p[j], p[j + 1]))
        throw InputError(fmt::format("{}:{}: the profile intersects itself (segment at lines {}-{} crosses lines "
                                     "{}-{})",
                                     where, p[j].line, p[i].line, p[i + 1].line, p[j].line, p[j + 1].line));
  throw InputError(fmt::format("{}:{}: the points are not in order along y (y = {} after {} at line {}): the profile "
                               "must be a single-valued function z(y), sorted in either direction",
                               where, p[turn].line, p[turn].y, p[turn - 1].y, p[turn - 1].line));
}

}  // namespace

Profile profile_from_points(ProfileKind kind, std::vector<ProfilePoint> pts, const std::string& where,
                            const std::string& name, bool require_flange, double flange_back_t,
                            double max_end_slope_deg, double smoothing) {
  if (pts.size() < 10)
    throw InputError(fmt::format("{}: a profile needs at least 10 points, got {}", where, pts.size()));
  if (pts.back().t < pts.front().t) std::reverse(pts.begin(), pts.end());
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (!(pts[i].t > pts[i - 1].t))
      throw InputError(fmt::format("{}:{}: the points are not strictly ordered along the profile (t = {} m after {} m)",
                                   where, pts[i].line, format_value(pts[i].t), format_value(pts[i - 1].t)));
  if (!(max_end_slope_deg > 45 && max_end_slope_deg <= 90))
    throw InputError(fmt::format("maximum end slope must be in (45, 90] deg, got {}", max_end_slope_deg));
  const double smax = std::tan(std::min(max_end_slope_deg, 89.999) * std::numbers::pi / 180);
  std::size_t lo = 0, hi = pts.size() - 1;
  auto steep = [&](std::size_t a, std::size_t b) {
    return std::abs(pts[b].z - pts[a].z) > smax * (pts[b].t - pts[a].t);
  };
  while (hi - lo > 10 && steep(lo, lo + 1)) ++lo;
  while (hi - lo > 10 && steep(hi - 1, hi)) --hi;
  const std::size_t trimmed = lo + (pts.size() - 1 - hi);
  std::vector<ProfilePoint> kept(pts.begin() + static_cast<std::ptrdiff_t>(lo),
                                 pts.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
  const double width = kept.back().t - kept.front().t;
  if (width < 0.020 || width > 0.400)
    throw InputError(fmt::format("{}: the profile is {} mm wide; expected 20 to 400 mm (wrong units? give units = mm "
                                 "or m)",
                                 where, format_value(width * 1e3)));
  std::vector<double> t(kept.size()), z(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    t[i] = kept[i].t;
    z[i] = kept[i].z;
  }
  core::CubicSpline s;
  if (smoothing > 0) {
    const double sig[1] = {smoothing};
    // The smoothing spline attenuates a component of wavenumber k by 1 / (1 + lambda k^4 sigma^2 h / 2) (h the
    // mean point spacing). lambda is chosen to attenuate point-to-point noise (k = pi / h) tenfold, which leaves
    // features longer than ~20 points (k = pi / (10 h)) within 0.1 %.
    const double mean_h = width / static_cast<double>(kept.size() - 1);
    const double pi4 = std::pow(std::numbers::pi, 4);
    s = core::CubicSpline::smoothing(t, z, sig, 18 * mean_h * mean_h * mean_h / (pi4 * smoothing * smoothing));
  } else {
    s = core::CubicSpline(t, z);
  }
  Profile p(kind, Curve({Piece::from_spline(std::move(s))}), name, where);
  p.set_points(std::move(kept));
  if (trimmed > 0)
    p.add_note(fmt::format("{} end point(s) steeper than {} deg trimmed", trimmed, format_value(max_end_slope_deg)));
  if (kind == ProfileKind::wheel) {
    p.set_flange_back(flange_back_t);
    if (require_flange) {
      try {
        (void)wheel_features(p);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", where, e.what()));
      }
    }
  }
  return p;
}

Profile read_profile(const std::filesystem::path& path, const ProfileReadOptions& opt) {
  const std::string ext = lower(path.extension().string());
  std::string format = opt.format ? lower(*opt.format) : "";
  if (format.empty()) {
    if (ext == ".prw" || ext == ".prr") format = "simpack";
    else if (ext == ".ban" || ext == ".whl") format = "miniprof";
    else format = "text";
  }
  const auto lines = read_lines(path, "profile file");
  const std::string where = path.string();
  RawFile f;
  if (format == "text") f = parse_text(path, lines);
  else if (format == "simpack") f = parse_simpack(path, lines);
  else if (format == "miniprof") f = parse_miniprof(path, lines);
  else throw InputError(fmt::format("unknown profile format '{}' (text, simpack, miniprof)", format));

  // Kind.
  std::optional<ProfileKind> kind = opt.kind;
  std::optional<ProfileKind> file_kind;
  if (format == "text" && f.header.count("kind"))
    file_kind = header_choice(f, "kind", {"wheel", "rail"}, path) == "wheel" ? ProfileKind::wheel : ProfileKind::rail;
  if (format == "simpack" && f.header.count("type"))
    file_kind = header_number(f, "type", path) == 1 ? ProfileKind::wheel : ProfileKind::rail;
  if (!file_kind && (ext == ".prw" || ext == ".whl")) file_kind = ProfileKind::wheel;
  if (!file_kind && (ext == ".prr" || ext == ".ban")) file_kind = ProfileKind::rail;
  if (kind && file_kind && *kind != *file_kind)
    throw InputError(fmt::format("{}: the file is a {} profile, given as a {}", where, to_string(*file_kind),
                                 to_string(*kind)));
  if (!kind) kind = file_kind;
  if (!kind)
    throw InputError(fmt::format("{}: is it a wheel or a rail profile? give kind (header '#@ kind = wheel') or the "
                                 "option",
                                 where));

  // Units, orientation.
  double scale = 1e-3;  // file units -> m
  std::string units = opt.units ? lower(*opt.units) : "";
  if (units.empty() && format == "text" && f.header.count("units")) units = header_choice(f, "units", {"mm", "m"}, path);
  if (format == "simpack" && !opt.units && f.header.count("units.len.f")) {
    const double fac = header_number(f, "units.len.f", path);
    if (!(fac > 0)) throw InputError(fmt::format("{}: units.len.f must be > 0, got {}", where, fac));
    scale = 1 / fac;
  } else if (!units.empty()) {
    if (units == "mm") scale = 1e-3;
    else if (units == "m") scale = 1;
    else throw InputError(fmt::format("profile units must be mm or m, got '{}'", units));
  }
  bool z_up = true;
  int inside = -1;
  if (format == "simpack") z_up = false;
  if (format == "text" && f.header.count("z")) z_up = header_choice(f, "z", {"up", "down"}, path) == "up";
  if (format == "text" && f.header.count("inside")) inside = header_choice(f, "inside", {"-y", "+y"}, path) == "-y" ? -1 : 1;
  if (format == "miniprof" && (!opt.z_up || !opt.inside))
    throw InputError(fmt::format("{}: MiniProf files have no public format specification and public examples differ "
                                 "in orientation: give the z direction and the inside (track-centre) side as options",
                                 where));
  if (opt.z_up) z_up = *opt.z_up;
  if (opt.inside) {
    if (*opt.inside != -1 && *opt.inside != 1) throw InputError("inside must be -1 (-y) or +1 (+y)");
    inside = *opt.inside;
  }

  std::vector<RawPoint> raw = f.points;
  if (format == "simpack") {
    if (f.header.count("rotate") && header_number(f, "rotate", path) != 0)
      throw InputError(fmt::format("{}:{}: 'rotate' other than 0 is not supported (its sense is not publicly "
                                   "documented); rotate the points first",
                                   where, f.header_line.at("rotate")));
    const bool my = f.header.count("mirror.y") && header_number(f, "mirror.y", path) != 0;
    const bool mz = f.header.count("mirror.z") && header_number(f, "mirror.z", path) != 0;
    const double sy = f.header.count("shift.y") ? header_number(f, "shift.y", path) : 0.0;
    const double sz = f.header.count("shift.z") ? header_number(f, "shift.z", path) : 0.0;
    for (auto& q : raw) {
      if (my) q.y = -q.y;
      if (mz) q.z = -q.z;
      q.y += sy;
      q.z += sz;
    }
    auto bounds = [&](const char* lo, const char* hi, bool is_y) {
      if (!f.header.count(lo) || !f.header.count(hi)) return;
      const double a = header_number(f, lo, path), b = header_number(f, hi, path);
      if (!(a < b)) return;  // min >= max: no bound (as in the public examples)
      std::erase_if(raw, [&](const RawPoint& q) { const double v = is_y ? q.y : q.z; return v < a || v > b; });
    };
    bounds("bound.y.min", "bound.y.max", true);
    bounds("bound.z.min", "bound.z.max", false);
  }
  check_raw(raw, where, scale);

  // Canonical frame: t towards the field side, z up, metres.
  std::vector<ProfilePoint> pts;
  pts.reserve(raw.size());
  for (const auto& q : raw) pts.push_back({-inside * q.y * scale, (z_up ? q.z : -q.z) * scale, q.line});
  if (pts.back().t < pts.front().t) std::reverse(pts.begin(), pts.end());

  bool require_flange = true;
  if (format == "text" && f.header.count("flange"))
    require_flange = header_choice(f, "flange", {"required", "none"}, path) == "required";
  if (opt.require_flange) require_flange = *opt.require_flange;

  double flange_back_t = std::numeric_limits<double>::quiet_NaN();
  if (*kind == ProfileKind::wheel) {
    std::optional<double> fb = opt.flange_back, tl = opt.taping_line;
    if (!fb && format == "text" && f.header.count("flange_back")) fb = header_number(f, "flange_back", path);
    if (!tl && format == "text" && f.header.count("taping_line")) tl = header_number(f, "taping_line", path);
    if (!tl && format == "simpack") tl = 0.0;
    const double fb_t = fb ? -inside * *fb * scale : pts.front().t;
    const double tl_t = tl ? -inside * *tl * scale : fb_t + 0.070;
    if (fb_t < pts.front().t - 1e-3 || fb_t > pts.back().t)
      throw InputError(fmt::format("{}: the flange back ({} mm) lies outside the profile", where,
                                   format_value(fb_t * 1e3)));
    if (tl_t <= pts.front().t || tl_t >= pts.back().t)
      throw InputError(fmt::format("{}: the taping line (y = {} in file units) lies outside the profile", where,
                                   format_value(-inside * tl_t / scale)));
    // Height of the profile at the taping line: linear interpolation of the points is enough for the offset, then
    // refined on the spline below.
    for (auto& q : pts) q.t -= tl_t;
    flange_back_t = fb_t - tl_t;
    const std::string nm = !opt.name.empty() ? opt.name : (f.header.count("name") ? f.header.at("name") : path.stem().string());
    Profile tmp = profile_from_points(*kind, pts, where, nm, false, flange_back_t, opt.max_end_slope_deg, opt.smoothing);
    const double z0 = tmp.curve().eval(0.0).f;
    for (auto& q : pts) q.z -= z0;
    Profile p = profile_from_points(*kind, std::move(pts), where, nm, require_flange, flange_back_t,
                                    opt.max_end_slope_deg, opt.smoothing);
    for (const char* k : {"source", "licence", "license"})
      if (f.header.count(k)) p.add_note(fmt::format("{}: {}", k, f.header.at(k)));
    return p;
  }
  const std::string nm = !opt.name.empty() ? opt.name : (f.header.count("name") ? f.header.at("name") : path.stem().string());
  Profile p = profile_from_points(*kind, std::move(pts), where, nm, false, flange_back_t, opt.max_end_slope_deg,
                                  opt.smoothing);
  for (const char* k : {"source", "licence", "license"})
    if (f.header.count(k)) p.add_note(fmt::format("{}: {}", k, f.header.at(k)));
  return p;
}

void write_profile(const std::filesystem::path& path, const Profile& profile, const std::vector<std::string>& comments,
                   double step) {
  std::string out;
  for (const auto& c : comments) out += "# " + c + "\n";
  out += fmt::format("#@ kind = {}\n#@ units = mm\n#@ z = up\n#@ inside = -y\n", to_string(profile.kind()));
  out += fmt::format("#@ name = {}\n", profile.name());
  if (profile.kind() == ProfileKind::wheel) {
    out += "#@ taping_line = 0\n";
    out += fmt::format("#@ flange_back = {:.6f}\n", profile.flange_back() * 1e3);
  }
  out += "# y_mm z_mm   (y towards the field side, z up; wheel: z = 0 at the taping line, z < 0 on the flange)\n";
  std::vector<double> ts = profile.curve().samples(step);
  for (double t : ts) out += fmt::format("{:.6f} {:.6f}\n", t * 1e3, profile.curve().eval(t).f * 1e3);
  core::write_file_atomic(path, out);
}

}  // namespace wheelset::io
