// wheelset geometry: the rigid contact table of a wheelset on a track (docs/cli.md), from profile
// files / built-in profiles and options, or from a case file's [geometry] section.
#include <fmt/format.h>

#include <cctype>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ranges.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/geometry/conicity.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/geometry/side_table.hpp"
#include "wheelset/io/contact_table_file.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/case_geometry.hpp"
#include "wheelset/io/toml_reader.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/io/profile_file.hpp"

namespace wheelset::cli {
namespace {

constexpr double unset = std::numeric_limits<double>::quiet_NaN();

/// How to read a profile file given on the command line (the file header, if any, is the default).
struct FileOptions {
  std::string units, z, inside;
  double taping_line = unset, flange_back = unset;
};

struct GeometryOptions {
  std::string case_file;
  std::vector<std::string> set;
  std::string wheel = "s1002", wheel_left, wheel_right;
  std::string rail = "uic60-1in40", rail_left, rail_right;
  FileOptions wheel_file, rail_file;
  // The defaults of the default profiles (S1002 on UIC60): geometry::european, and the search's own.
  double r0 = geometry::european.r0, r0_left = unset, r0_right = unset;
  double spacing = unset, clearance = unset;
  double gauge = geometry::european.gauge, gauge_depth = geometry::european.gauge_depth, rail_origin_y = unset;
  std::string inclination;  // "1:40", "none", or radians; default: 1:40, none for pre-inclined built-in rails
  double y_range = unset, y_min = unset, y_max = unset, step = unset;
  double flange_angle_threshold = unset, two_point_tolerance = unset;
  bool no_yaw = false;
  std::vector<double> amplitudes;  // m
  double e = 1.5;
  std::string out = "results/geometry";
  bool json = false, plot = false;
  std::vector<std::string> setup_flags_given;  // profile, radius, gauge and inclination flags on the command line
};


io::ProfileReadOptions read_options(const FileOptions& f, profile::ProfileKind kind) {
  io::ProfileReadOptions o;
  o.kind = kind;
  if (!f.units.empty()) o.units = f.units;
  if (!f.z.empty()) o.z_up = f.z == "up";
  if (!f.inside.empty()) o.inside = f.inside == "-y" ? -1 : 1;
  if (!std::isnan(f.taping_line)) o.taping_line = f.taping_line;
  if (!std::isnan(f.flange_back)) o.flange_back = f.flange_back;
  return o;
}

profile::Profile wheel_profile(const std::string& v, const FileOptions& f) {
  if (auto p = io::builtin_wheel(v)) return std::move(*p);
  if (!std::filesystem::exists(v))
    throw InputError(fmt::format("wheel '{}': neither a built-in wheel ({}) nor an existing file", v,
                                 io::builtin_wheel_names()));
  return io::read_profile(v, read_options(f, profile::ProfileKind::wheel));
}

profile::Profile rail_profile(const std::string& v, const FileOptions& f) {
  if (auto p = io::builtin_rail(v)) return std::move(*p);
  if (!std::filesystem::exists(v))
    throw InputError(fmt::format("rail '{}': neither a built-in rail ({}) nor an existing file", v,
                                 io::builtin_rail_names()));
  return io::read_profile(v, read_options(f, profile::ProfileKind::rail));
}

double parse_inclination(const std::string& s) {
  if (s == "none" || s == "0") return 0;
  if (const auto c = s.find(':'); c != std::string::npos) {
    const double a = parse_number(s.substr(0, c), "--inclination"), b = parse_number(s.substr(c + 1), "--inclination");
    if (!(a > 0 && b > 0)) throw InputError(fmt::format("--inclination '{}': expected 1:N with N > 0", s));
    return std::atan(a / b);
  }
  return parse_number(s, "--inclination");
}

/// The set-up and table options before the table is built, with the flange-back spacing or clearance asked for.
struct Setup {
  geometry::SetupInput in;
  geometry::SearchOptions opt;
  std::string rail_left, rail_right;  // as given: names or files
  double clearance = unset, spacing = unset;
};

/// The set-up from the case file's [geometry] section, read by the io layer's reader of that section (the one
/// the dynamics uses, io/case_geometry.hpp), with this command's built-in profiles and profile-file options.
Setup case_setup(const GeometryOptions& o) {
  toml::table root = io::parse_toml_file(o.case_file);
  for (const auto& a : o.set) io::apply_override(root, a);
  io::Section top(root, "", o.case_file);
  auto g = top.table("geometry");
  if (!g) throw InputError(fmt::format("{}: no [geometry] section", o.case_file));
  io::Section& s = *g;
  io::ProfileLookup lookup;
  lookup.wheel_file = read_options(o.wheel_file, profile::ProfileKind::wheel);
  lookup.rail_file = read_options(o.rail_file, profile::ProfileKind::rail);
  // The case file describes the profiles, radii, gauge and inclination (its defaults where it is silent): a flag for
  // one of them would change nothing, so it is refused rather than ignored.
  if (!o.setup_flags_given.empty()) {
    std::string key = o.setup_flags_given.front().substr(2);
    std::replace(key.begin(), key.end(), '-', '_');
    throw InputError(fmt::format("{}: with --case the set-up comes from {}'s [geometry] section (give it as --set "
                                 "geometry.{}=VALUE)",
                                 o.setup_flags_given.front(), o.case_file, key));
  }
  io::GeometryDescription d = io::read_geometry_description(s, lookup);
  if (!d.table.empty())
    throw InputError(fmt::format("{}: [geometry] gives a table file; 'wheelset geometry' computes tables from "
                                 "profiles",
                                 s.where("table")));
  s.finish();
  Setup u;
  u.in = std::move(d.setup);
  u.opt = d.search;
  u.rail_left = d.rail_names[0];
  u.rail_right = d.rail_names[1];
  // Command-line values of these keys apply when the section does not give them (the other keys take the case
  // file's defaults); where it does, the flag would be ignored, so it is refused.
  const std::pair<const char*, double> flags[] = {{"two_point_tolerance", o.two_point_tolerance},
                                                  {"flange_angle_threshold", o.flange_angle_threshold},
                                                  {"step", o.step},
                                                  {"y_range", o.y_range},
                                                  {"flange_clearance", o.clearance},
                                                  {"flange_back_spacing", o.spacing}};
  for (const auto& [key, v] : flags) {
    std::string flag = std::string("--") + key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (!std::isnan(v) && s.has(key))
      throw InputError(fmt::format("{} {}: the case file sets geometry.{}, which the flag would not change (use "
                                   "--set geometry.{}=VALUE)", flag, v, key, key));
  }
  if (!std::isnan(o.two_point_tolerance)) u.opt.two_point_tolerance = o.two_point_tolerance;
  if (!std::isnan(o.flange_angle_threshold)) u.opt.flange_angle_threshold = o.flange_angle_threshold;
  if (!std::isnan(o.step)) u.opt.step = o.step;
  if (!std::isnan(o.y_range)) u.opt.y_min = -(u.opt.y_max = require_positive(o.y_range, "--y-range", "m"));
  u.clearance = d.flange_clearance ? *d.flange_clearance : o.clearance;
  u.spacing = s.has("flange_back_spacing") ? u.in.flange_back_spacing : o.spacing;
  if (std::isnan(u.clearance) && std::isnan(u.spacing)) u.spacing = u.in.flange_back_spacing;  // the case default
  return u;
}

/// The profiles, radii and inclination from the command line.
Setup command_line_setup(GeometryOptions& o) {
  Setup u;
  const std::string wl = o.wheel_left.empty() ? o.wheel : o.wheel_left, wr = o.wheel_right.empty() ? o.wheel : o.wheel_right;
  u.rail_left = o.rail_left.empty() ? o.rail : o.rail_left;
  u.rail_right = o.rail_right.empty() ? o.rail : o.rail_right;
  u.in.wheel = {wheel_profile(wl, o.wheel_file), wheel_profile(wr, o.wheel_file)};
  u.in.rail = {rail_profile(u.rail_left, o.rail_file), rail_profile(u.rail_right, o.rail_file)};
  u.in.r0 = {std::isnan(o.r0_left) ? o.r0 : o.r0_left, std::isnan(o.r0_right) ? o.r0 : o.r0_right};
  if (o.inclination.empty()) o.inclination = io::builtin_rail_inclined(u.rail_left) || io::builtin_rail_inclined(u.rail_right) ? "none" : "1:40";
  u.in.inclination = parse_inclination(o.inclination);
  return u;
}

nlohmann::json side_json(const geometry::ContactTable& t, double geometry::SideEvents::*m) {
  auto v = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"left", v(t.events().side[0].*m)}, {"right", v(t.events().side[1].*m)}};
}

int run(GeometryOptions o) {
  const auto t_start = std::chrono::steady_clock::now();
  const bool from_case = !o.case_file.empty();
  Setup setup = from_case ? case_setup(o) : command_line_setup(o);
  geometry::SetupInput& in = setup.in;
  if (setup.rail_left == "en15302-a" || setup.rail_right == "en15302-a") {
    // EN 15302 rail A is given in track position: its origin under the taping line (750 mm) unless overridden.
    if (std::isnan(o.rail_origin_y)) o.rail_origin_y = 0.75;
  }
  if (!std::isnan(o.rail_origin_y)) {
    in.placement = geometry::RailPlacement{};  // a case file's gauge and gauge_depth do not apply
    in.placement.mode = geometry::RailPlacement::Mode::origin;
    in.placement.origin_y = require_positive(o.rail_origin_y, "--rail-origin-y", "m");
  } else if (!from_case) {
    in.placement.gauge = require_positive(o.gauge, "--gauge", "m");
    in.placement.gauge_depth = require_positive(o.gauge_depth, "--gauge-depth", "m");
  }
  geometry::SearchOptions& opt = setup.opt;
  if (!from_case) {
    if (!std::isnan(o.y_range)) opt.y_min = -(opt.y_max = require_positive(o.y_range, "--y-range", "m"));
    if (!std::isnan(o.step)) opt.step = o.step;
    if (!std::isnan(o.flange_angle_threshold)) opt.flange_angle_threshold = o.flange_angle_threshold;
    if (!std::isnan(o.two_point_tolerance)) opt.two_point_tolerance = o.two_point_tolerance;
    setup.clearance = o.clearance;
    setup.spacing = o.spacing;
  }
  if (!(opt.step >= 1e-6 && opt.step <= 1e-3))
    throw InputError(fmt::format("--step must be in [1e-06, 0.001] m, got {} m", opt.step));
  if (!std::isnan(o.y_min)) opt.y_min = o.y_min;
  if (!std::isnan(o.y_max)) opt.y_max = o.y_max;
  opt.yaw_terms = !o.no_yaw;
  nlohmann::json j;
  if (!std::isnan(setup.clearance) && !std::isnan(setup.spacing))
    throw InputError("give either --flange-clearance or --flange-back-spacing, not both");
  if (!std::isnan(setup.clearance)) {
    in.flange_back_spacing = std::isnan(setup.spacing) ? geometry::european.flange_back_spacing : setup.spacing;
    const auto c = geometry::spacing_for_clearance(in, require_positive(setup.clearance, "--flange-clearance", "m"), opt);
    in.flange_back_spacing = c.flange_back_spacing;
    j["flange_clearance_target"] = setup.clearance;
  } else {
    in.flange_back_spacing = require_positive(
        std::isnan(setup.spacing) ? geometry::european.flange_back_spacing : setup.spacing, "--flange-back-spacing", "m");
  }
  const geometry::WheelsetTrack track(in);
  const auto t_table = std::chrono::steady_clock::now();
  const geometry::ContactTable table = geometry::build_contact_table(track, opt);
  const double table_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_table).count();

  // Conicity (EN 15302 Annex B): from the roll-free rolling-radius difference (the EN 15302 convention, see
  // docs/geometry.md) and, for comparison, from the rolled rigid wheelset of the table.
  if (o.amplitudes.empty())
    for (int k = 2; k <= 14; ++k) o.amplitudes.push_back(0.5e-3 * k);
  geometry::SearchOptions sopt = opt;
  sopt.yaw_terms = false;
  const auto L = geometry::build_side_table(track, geometry::Side::left, sopt);
  const auto R = geometry::build_side_table(track, geometry::Side::right, sopt);
  geometry::DeltaR free_dr, rolled_dr;
  const double ya = std::max({table.y_min(), L.u_min(), R.u_min()}), yb = std::min({table.y_max(), L.u_max(), R.u_max()});
  for (double y = ya; y <= yb; y += 1e-5) {
    free_dr.y.push_back(y);
    free_dr.dr.push_back(L.at(y).contact.r - R.at(y).contact.r);
    rolled_dr.y.push_back(y);
    rolled_dr.dr.push_back(table.delta_r(y));
  }
  geometry::ConicityOptions copt;
  copt.e = o.e;
  copt.r0 = track.r0_mean();
  std::vector<geometry::ConicityPoint> con_free, con_rolled;
  std::string con_csv = "# equivalent conicity, EN 15302 Annex B; e = " + fmt::format("{} m, r0 = {} m\n", copt.e, copt.r0) +
                        "# en15302: from the roll-free dr (wheels on their rails without wheelset roll, as EN 15302)\n"
                        "# rolled: from the rigid rolled wheelset of the contact table\n"
                        "amplitude [m],conicity_en15302 [-],conicity_rolled [-]\n";
  try {
    con_free = geometry::equivalent_conicity(free_dr, o.amplitudes, copt);
    con_rolled = geometry::equivalent_conicity(rolled_dr, o.amplitudes, copt);
    for (std::size_t k = 0; k < o.amplitudes.size(); ++k)
      con_csv += fmt::format("{:.6g},{},{}\n", o.amplitudes[k], con_free[k].valid ? fmt::format("{:.6g}", con_free[k].conicity) : "",
                             con_rolled[k].valid ? fmt::format("{:.6g}", con_rolled[k].conicity) : "");
  } catch (const InputError& e) {
    con_csv += fmt::format("# not computed: {}\n", e.what());
  }

  // Outputs.
  const std::filesystem::path dir(o.out);
  io::write_contact_table(table, dir / "contact_table.csv");
  core::write_file_atomic(dir / "conicity.csv", con_csv);
  std::string prof = "# profiles for the figures: wheels in their local frame (t from the taping line, field side +, z "
                     "up from the taping-line level); rails in the track frame (y left, z up, rail top at 0)\n"
                     "side,kind,x [m],z [m]\n";
  for (geometry::Side s : {geometry::Side::left, geometry::Side::right}) {
    const auto& w = in.wheel[geometry::index(s)].curve();
    for (double t : w.samples(2e-4)) prof += fmt::format("{},wheel,{:.9g},{:.9g}\n", geometry::to_string(s), t, w.eval(t).f);
    profile::CurveHint h;
    const double u0 = track.rail_u_min(s), u1 = track.rail_u_max(s);
    for (double u = u0; u <= u1; u += 2e-4) prof += fmt::format("{},rail,{:.9g},{:.9g}\n", geometry::to_string(s), u, track.rail(s, u, h).eta);
  }
  core::write_file_atomic(dir / "profiles.csv", prof);

  const double total_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  j["flange_contact_y"] = side_json(table, &geometry::SideEvents::flange_onset_y);
  j["max_contact_angle"] = side_json(table, &geometry::SideEvents::max_contact_angle);
  j["max_contact_angle_y"] = side_json(table, &geometry::SideEvents::max_contact_angle_y);
  j["climb_limit_y"] = side_json(table, &geometry::SideEvents::climb_limit_y);
  j["two_point_contact_y"] = {{"left", table.events().side[0].jump_y}, {"right", table.events().side[1].jump_y}};
  j["table_y_min"] = table.y_min();
  j["table_y_max"] = table.y_max();
  j["table_end_reason"] = {{"min", table.events().end_reason_min}, {"max", table.events().end_reason_max}};
  j["table_points"] = table.size();
  j["table_branches"] = table.branch_count();
  j["flange_back_spacing"] = in.flange_back_spacing;
  if (in.placement.mode == geometry::RailPlacement::Mode::gauge) j["gauge"] = in.placement.gauge;
  try {
    j["gauge_measured"] = track.measured_gauge(in.placement.gauge_depth);
  } catch (const InputError&) {
  }
  j["inclination"] = in.inclination;
  j["r0"] = {{"left", in.r0[0]}, {"right", in.r0[1]}};
  j["flange_angle_threshold"] = opt.flange_angle_threshold;
  nlohmann::json con = nlohmann::json::array();
  for (std::size_t k = 0; k < con_free.size(); ++k)
    con.push_back({{"amplitude", o.amplitudes[k]},
                   {"en15302", con_free[k].valid ? nlohmann::json(con_free[k].conicity) : nlohmann::json(nullptr)},
                   {"rolled", con_rolled[k].valid ? nlohmann::json(con_rolled[k].conicity) : nlohmann::json(nullptr)}});
  j["equivalent_conicity"] = con;
  j["table_time_s"] = table_time;
  j["total_time_s"] = total_time;
  j["setup"] = track.describe();
  j["files"] = {(dir / "contact_table.csv").string(), (dir / "conicity.csv").string(), (dir / "profiles.csv").string(),
                (dir / "summary.json").string()};
  core::write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  if (o.plot) run_script("plot_geometry", dir);
  if (o.json) {
    fmt::print("{}\n", j.dump());
  } else {
    const auto& e = table.events().side;
    fmt::print("{}\n", track.describe());
    fmt::print("table: {} points, y in [{:.4g}, {:.4g}] mm, {} branch(es), {:.1f} ms\n", table.size(), table.y_min() * 1e3,
               table.y_max() * 1e3, table.branch_count(), table_time * 1e3);
    for (int i = 0; i < 2; ++i)
      fmt::print("{:5s}: flange contact at y = {:.4g} mm, max contact angle {:.3f} deg at y = {:.4g} mm, climb limit "
                 "{}\n",
                 i == 0 ? "left" : "right", e[i].flange_onset_y * 1e3, e[i].max_contact_angle * 180 / std::numbers::pi,
                 e[i].max_contact_angle_y * 1e3,
                 std::isfinite(e[i].climb_limit_y) ? fmt::format("{:.4g} mm", e[i].climb_limit_y * 1e3)
                                                   : std::string("not reached in the range"));
    fmt::print("wrote {}/contact_table.csv, conicity.csv, profiles.csv, summary.json\n", o.out);
  }
  return kOk;
}

}  // namespace

void register_geometry(CLI::App& app) {
  auto o = std::make_shared<GeometryOptions>();
  CLI::App* c = app.add_subcommand("geometry", "Rigid wheel-rail contact table of a wheelset on a track, with "
                                               "conicity (EN 15302) and figures");
  c->add_option("--case", o->case_file, "take the set-up from this case file's [geometry] section")
      ->check(CLI::ExistingFile);
  c->add_option("--set", o->set, "override a case-file key: --set geometry.gauge=1.436 (repeatable)");
  c->add_option("--wheel", o->wheel, "both wheels: built-in (" + io::builtin_wheel_names() + ") or a profile file "
                                     "(default s1002)");
  c->add_option("--wheel-left", o->wheel_left, "left wheel (default --wheel)");
  c->add_option("--wheel-right", o->wheel_right, "right wheel (default --wheel)");
  c->add_option("--rail", o->rail, "both rails: built-in (" + io::builtin_rail_names() + ") or a file "
                                   "(default uic60-1in40)");
  c->add_option("--rail-left", o->rail_left, "left rail (default --rail)");
  c->add_option("--rail-right", o->rail_right, "right rail (default --rail)");
  for (auto [prefix, f] : {std::pair{"wheel", &o->wheel_file}, std::pair{"rail", &o->rail_file}}) {
    const std::string p(prefix);
    c->add_option("--" + p + "-units", f->units, p + " file units when it has no header: mm or m")
        ->check(CLI::IsMember({"mm", "m"}));
    c->add_option("--" + p + "-z", f->z, p + " file z direction: up or down")->check(CLI::IsMember({"up", "down"}));
    c->add_option("--" + p + "-inside", f->inside, p + " file: direction of the track centre, -y or +y")
        ->check(CLI::IsMember({"-y", "+y"}));
  }
  c->add_option("--wheel-taping-line", o->wheel_file.taping_line, "wheel file: y of the taping line [file units]");
  c->add_option("--wheel-flange-back", o->wheel_file.flange_back, "wheel file: y of the flange back [file units]");
  c->add_option("--r0", o->r0, "rolling radius at the taping lines [m]")->capture_default_str();
  c->add_option("--r0-left", o->r0_left, "left wheel rolling radius [m]");
  c->add_option("--r0-right", o->r0_right, "right wheel rolling radius [m]");
  c->add_option("--flange-back-spacing", o->spacing,
                fmt::format("distance between the flange backs [m] (default {})", geometry::european.flange_back_spacing));
  c->add_option("--flange-clearance", o->clearance, "instead: set the spacing to give this flange clearance [m]");
  c->add_option("--gauge", o->gauge, "track gauge [m]")->capture_default_str();
  c->add_option("--gauge-depth", o->gauge_depth, "depth of the gauge points below the rail top [m]")
      ->capture_default_str();
  c->add_option("--rail-origin-y", o->rail_origin_y, "place the rail profile origins at +-this [m] instead of by gauge");
  c->add_option("--inclination", o->inclination, "rail inclination: 1:40, 1:20, none, or radians (default 1:40; "
                                                 "none for the pre-inclined built-in rails)");
  c->add_option("--y-range", o->y_range, "table range +-y [m] (default 0.06, the table stops at the climb limit)");
  c->add_option("--y-min", o->y_min, "lower end of the table [m]");
  c->add_option("--y-max", o->y_max, "upper end of the table [m]");
  c->add_option("--step", o->step, "table step [m], 1e-6 to 1e-3 (default 5e-5)");
  c->add_option("--flange-angle-threshold", o->flange_angle_threshold, "contact angle counted as flange contact "
                                                                       "[rad] (default 0.5236 = 30 deg)");
  c->add_option("--two-point-tolerance", o->two_point_tolerance, "gap below which a second contact touches [m] "
                                                                 "(default 1e-5)");
  c->add_flag("--no-yaw", o->no_yaw, "skip the yaw terms z_psipsi, phi_psipsi (faster)");
  c->add_option("--amplitudes", o->amplitudes, "conicity amplitudes [m] (default 1 to 7 mm every 0.5 mm)");
  c->add_option("--e", o->e, "distance between the contact points for the conicity [m] (default 1.5)");
  c->add_option("--out", o->out, "output directory (default results/geometry)");
  c->add_flag("--json", o->json, "print the summary as one JSON object (SI units)");
  c->add_flag("--plot", o->plot, "also draw the figures (PNG) with the Python module wheelset_py.plot_geometry");
  std::vector<CLI::Option*> setup_flags;
  for (const char* name : {"--wheel", "--wheel-left", "--wheel-right", "--rail", "--rail-left", "--rail-right", "--r0",
                           "--r0-left", "--r0-right", "--gauge", "--gauge-depth", "--inclination"})
    setup_flags.push_back(c->get_option(name));
  c->callback([o, setup_flags] {
    for (const CLI::Option* f : setup_flags)
      if (f->count() > 0) o->setup_flags_given.push_back(f->get_name());
    run(*o);
  });
}

}  // namespace wheelset::cli
