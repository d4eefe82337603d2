// The [geometry] section of a case file: profiles (built-in parametric ones or files), their placement, and the
// contact-table options; or a contact table computed elsewhere (CSV). Keys: docs/cases.md.
#include "wheelset/io/case_geometry.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "wheelset/core/error.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/toml_reader.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/io/profile_file.hpp"

namespace wheelset::io {
namespace {

profile::Profile wheel_profile(Section& s, const std::string& key, const std::string& value, const ProfileLookup& l) {
  try {
    if (auto p = builtin_wheel(value)) return std::move(*p);
  } catch (const InputError& e) {  // a malformed cone:<taper>
    s.fail(key, fmt::format("= \"{}\": {}", value, e.what()));
  }
  const std::filesystem::path p = s.file_path(key);
  if (!std::filesystem::exists(p))
    s.fail(key, fmt::format("= \"{}\": neither a built-in wheel ({}) nor an existing file", value, builtin_wheel_names()));
  io::ProfileReadOptions o = l.wheel_file;
  o.kind = profile::ProfileKind::wheel;
  return io::read_profile(p, o);
}

profile::Profile rail_profile(Section& s, const std::string& key, const std::string& value, const ProfileLookup& l) {
  if (auto p = builtin_rail(value)) return std::move(*p);
  const std::filesystem::path p = s.file_path(key);
  if (!std::filesystem::exists(p))
    s.fail(key, fmt::format("= \"{}\": neither a built-in rail ({}) nor an existing file", value, builtin_rail_names()));
  io::ProfileReadOptions o = l.rail_file;
  o.kind = profile::ProfileKind::rail;
  return io::read_profile(p, o);
}

/// The shipped data (docs/install.md): $WHEELSET_DATA_DIR, else the source tree's data/ where it exists (a build
/// tree), else the installed copy under the install prefix.
const std::string& data_dir() {
  static const std::string dir = [] {
    if (const char* e = std::getenv("WHEELSET_DATA_DIR"); e && *e) return std::string(e);
    if (std::filesystem::is_directory(WHEELSET_SOURCE_DATA_DIR)) return std::string(WHEELSET_SOURCE_DATA_DIR);
    return std::string(WHEELSET_INSTALLED_DATA_DIR);
  }();
  return dir;
}

std::string profile_file(const std::string& name) { return data_dir() + "/profiles/" + name; }

}  // namespace

std::optional<profile::Profile> builtin_wheel(const std::string& name) {
  if (name == "aar-1in20") return profile::aar_1in20_wheel();
  if (name == "s1002") return profile::s1002_wheel();
  if (name == "cone-1in20") return profile::cone_wheel(0.05);
  if (name == "cone-1in40") return profile::cone_wheel(0.025);
  if (name.rfind("cone:", 0) == 0) {
    const std::string t = name.substr(5);
    std::size_t used = 0;
    double taper = std::nan("");
    try {
      taper = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (t.empty() || used != t.size() || !std::isfinite(taper) || taper <= 0 || taper >= 1)
      throw InputError(fmt::format("wheel '{}': the taper after 'cone:' must be a number in (0, 1), got '{}'", name, t));
    return profile::cone_wheel(taper);
  }
  if (name == "na-worn") return io::read_profile(profile_file("wheel_NA_heavy_haul_worn.txt"));
  if (name.size() == 9 && name.rfind("en15302-", 0) == 0 && std::string("abhi").find(name[8]) != std::string::npos)
    return io::read_profile(profile_file(fmt::format(
        "wheel_EN15302_ref{}.txt", static_cast<char>(std::toupper(static_cast<unsigned char>(name[8]))))));
  return std::nullopt;
}

std::optional<profile::Profile> builtin_rail(const std::string& name) {
  if (name == "136re") return profile::arema_136re_rail();
  if (name == "132re") return profile::arema_132re_rail();
  if (name == "knife-edge") return profile::knife_edge_rail();
  if (name == "uic60-1in40") return io::read_profile(profile_file("rail_UIC60_MBench_v3_canted_1in40.txt"));
  if (name == "en15302-a") return io::read_profile(profile_file("rail_EN15302_refA.txt"));
  if (name == "na-worn-high") return io::read_profile(profile_file("rail_NA_heavy_haul_worn_high.txt"));
  return std::nullopt;
}

std::string builtin_wheel_names() {
  return "aar-1in20, s1002, cone-1in20, cone-1in40, cone:<taper>, en15302-a/b/h/i, na-worn";
}
std::string builtin_rail_names() { return "136re, 132re, uic60-1in40, en15302-a, knife-edge, na-worn-high"; }
bool builtin_rail_inclined(const std::string& name) { return name == "uic60-1in40" || name == "en15302-a"; }

GeometryDescription read_geometry_description(Section& s, const ProfileLookup& lookup) {
  GeometryDescription d;
  if (s.has("table")) {
    d.table = s.file_path("table");
    return d;
  }
  geometry::SetupInput& in = d.setup;
  const std::string wheel = s.string("wheel", "aar-1in20");
  d.wheel_names = {s.string("wheel_left", wheel), s.string("wheel_right", wheel)};
  in.wheel[0] = wheel_profile(s, s.has("wheel_left") ? "wheel_left" : "wheel", d.wheel_names[0], lookup);
  in.wheel[1] = wheel_profile(s, s.has("wheel_right") ? "wheel_right" : "wheel", d.wheel_names[1], lookup);
  const std::string rail = s.string("rail", "136re");
  d.rail_names = {s.string("rail_left", rail), s.string("rail_right", rail)};
  in.rail[0] = rail_profile(s, s.has("rail_left") ? "rail_left" : "rail", d.rail_names[0], lookup);
  in.rail[1] = rail_profile(s, s.has("rail_right") ? "rail_right" : "rail", d.rail_names[1], lookup);
  // The North American defaults: the section's default profiles are the paper's AAR wheel on AREMA rail.
  const geometry::SetupDefaults& na = geometry::north_american;
  const double r0 = s.in_range("r0", "m", 0.1, 1.0, na.r0);
  in.r0 = {s.in_range("r0_left", "m", 0.1, 1.0, r0), s.in_range("r0_right", "m", 0.1, 1.0, r0)};
  in.placement.gauge = s.positive("gauge", "m", na.gauge);
  in.placement.gauge_depth = s.positive("gauge_depth", "m", na.gauge_depth);
  // Rails drawn already inclined (uic60-1in40, en15302-a) are not inclined again unless the key says so.
  const bool drawn_inclined = builtin_rail_inclined(d.rail_names[0]) && builtin_rail_inclined(d.rail_names[1]);
  in.inclination = s.in_range("inclination", "rad", -0.2, 0.2, drawn_inclined ? 0.0 : std::atan(1.0 / 40));
  geometry::SearchOptions& opt = d.search;
  const double y_range = s.positive("y_range", "m", 0.03);
  opt.y_min = -y_range;
  opt.y_max = y_range;
  opt.step = s.in_range("step", "m", 1e-6, 1e-3, opt.step);
  opt.two_point_tolerance = s.positive("two_point_tolerance", "m", opt.two_point_tolerance);
  opt.flange_angle_threshold = s.in_range("flange_angle_threshold", "rad", 0.1, 1.4, opt.flange_angle_threshold);
  const bool by_clearance = s.has("flange_clearance");
  if (by_clearance && s.has("flange_back_spacing"))
    s.fail("flange_clearance", "give either flange_clearance or flange_back_spacing, not both");
  if (by_clearance)
    d.flange_clearance = s.in_range("flange_clearance", "m", 1e-4, 0.03);  // the solve starts from the SetupInput default
  else
    in.flange_back_spacing = s.positive("flange_back_spacing", "m", na.flange_back_spacing);
  return d;
}

std::shared_ptr<const geometry::WheelsetTrack> place_profiles(GeometryDescription d) {
  if (!d.table.empty()) return nullptr;
  if (d.flange_clearance)
    d.setup.flange_back_spacing =
        geometry::spacing_for_clearance(d.setup, *d.flange_clearance, d.search).flange_back_spacing;
  return std::make_shared<const geometry::WheelsetTrack>(std::move(d.setup));
}

}  // namespace wheelset::io
