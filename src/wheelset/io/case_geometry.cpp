// The [geometry] section of a case file: profiles (built-in parametric ones or files), their placement, and the
// contact-table options; or a contact table computed elsewhere (CSV). Keys: docs/cases.md.
#include "wheelset/io/case_geometry.hpp"

#include <fmt/format.h>

#include <cmath>

#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/table_geometry.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/toml_reader.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/profile/read.hpp"

namespace wheelset::io {
namespace {

std::vector<std::string> builtin_wheels(const ProfileLookup& l) {
  std::vector<std::string> w = {"aar-1in20", "s1002", "cone-1in20", "cone-1in40"};
  w.insert(w.end(), l.wheel_names.begin(), l.wheel_names.end());
  return w;
}
std::vector<std::string> builtin_rails(const ProfileLookup& l) {
  std::vector<std::string> r = {"136re", "132re"};
  r.insert(r.end(), l.rail_names.begin(), l.rail_names.end());
  return r;
}

profile::Profile wheel_profile(Section& s, const std::string& key, const std::string& value, const ProfileLookup& l) {
  if (auto p = builtin_wheel(value)) return std::move(*p);
  if (l.wheel)
    if (auto p = l.wheel(value)) return std::move(*p);
  const std::filesystem::path p = s.file_path(key);
  if (!std::filesystem::exists(p))
    s.fail(key, fmt::format("= \"{}\": neither a built-in wheel ({}) nor an existing file", value,
                            fmt::join(builtin_wheels(l), ", ")));
  profile::ReadOptions o = l.wheel_file;
  o.kind = profile::ProfileKind::wheel;
  return profile::read_profile(p, o);
}

profile::Profile rail_profile(Section& s, const std::string& key, const std::string& value, const ProfileLookup& l) {
  if (auto p = builtin_rail(value)) return std::move(*p);
  if (l.rail)
    if (auto p = l.rail(value)) return std::move(*p);
  const std::filesystem::path p = s.file_path(key);
  if (!std::filesystem::exists(p))
    s.fail(key, fmt::format("= \"{}\": neither a built-in rail ({}) nor an existing file", value,
                            fmt::join(builtin_rails(l), ", ")));
  profile::ReadOptions o = l.rail_file;
  o.kind = profile::ProfileKind::rail;
  return profile::read_profile(p, o);
}

}  // namespace

std::optional<profile::Profile> builtin_wheel(const std::string& name) {
  if (name == "aar-1in20") return profile::aar_1in20_wheel();
  if (name == "s1002") return profile::s1002_wheel();
  if (name == "cone-1in20") return profile::cone_wheel(0.05);
  if (name == "cone-1in40") return profile::cone_wheel(0.025);
  return std::nullopt;
}

std::optional<profile::Profile> builtin_rail(const std::string& name) {
  if (name == "136re") return profile::arema_136re_rail();
  if (name == "132re") return profile::arema_132re_rail();
  return std::nullopt;
}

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
  const double r0 = s.positive("r0", "m", 0.42);
  in.r0 = {s.positive("r0_left", "m", r0), s.positive("r0_right", "m", r0)};
  in.placement.gauge = s.positive("gauge", "m", 1.4351);
  in.placement.gauge_depth = s.positive("gauge_depth", "m", 0.015875);
  in.inclination = s.in_range("inclination", "rad", -0.2, 0.2, std::atan(1.0 / 40));
  geometry::SearchOptions& opt = d.search;
  const double y_range = s.positive("y_range", "m", 0.03);
  opt.y_min = -y_range;
  opt.y_max = y_range;
  opt.step = s.in_range("step", "m", 1e-6, 1e-3, 5e-5);
  opt.two_point_tolerance = s.positive("two_point_tolerance", "m", opt.two_point_tolerance);
  opt.flange_angle_threshold = s.in_range("flange_angle_threshold", "rad", 0.1, 1.4, opt.flange_angle_threshold);
  const bool by_clearance = s.has("flange_clearance");
  if (by_clearance && s.has("flange_back_spacing"))
    s.fail("flange_clearance", "give either flange_clearance or flange_back_spacing, not both");
  if (by_clearance)
    d.flange_clearance = s.positive("flange_clearance", "m");  // the solve starts from the SetupInput default
  else
    in.flange_back_spacing = s.positive("flange_back_spacing", "m", 1.3462);
  return d;
}

std::shared_ptr<const dynamics::GeometrySource> read_geometry(Section& s, const contact::Elastic& elastic) {
  GeometryDescription d = read_geometry_description(s);
  if (!d.table.empty()) {
    s.finish();
    auto table = std::make_shared<const geometry::ContactTable>(geometry::ContactTable::read_csv(d.table));
    return std::make_shared<dynamics::TableGeometry>(table, elastic);
  }
  if (d.flange_clearance)
    d.setup.flange_back_spacing =
        geometry::spacing_for_clearance(d.setup, *d.flange_clearance, d.search).flange_back_spacing;
  s.finish();
  const geometry::WheelsetTrack track(std::move(d.setup));
  auto table = std::make_shared<const geometry::ContactTable>(geometry::build_contact_table(track, d.search));
  return std::make_shared<dynamics::TableGeometry>(table, elastic);
}

}  // namespace wheelset::io
