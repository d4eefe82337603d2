#pragma once
// The [geometry] section of a case file (keys, units and defaults: docs/cases.md), parsed in one place for every
// command: read_geometry (io/case_file.hpp) builds the dynamics' contact table from it, `wheelset geometry --case`
// its table, conicity and figures.

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/geometry/wheelset_track.hpp"
#include "wheelset/profile/profile.hpp"
#include "wheelset/profile/read.hpp"

namespace wheelset::io {

class Section;

/// The built-in profiles of docs/cases.md (aar-1in20, s1002, cone-1in20, cone-1in40; 136re, 132re): the profile for
/// a name, or nullopt when the name is not one of them.
std::optional<profile::Profile> builtin_wheel(const std::string& name);
std::optional<profile::Profile> builtin_rail(const std::string& name);

/// How the profile keys (wheel, wheel_left, ..., rail_right) are resolved beyond the built-ins of docs/cases.md.
/// A value is a built-in of docs/cases.md, else one of the extra names here, else a profile file (relative to the
/// case file). The default resolves the built-ins and files only.
struct ProfileLookup {
  /// Extra built-in profiles: the profile for a name, or nullopt when the name is not one of them.
  std::function<std::optional<profile::Profile>(const std::string& name)> wheel, rail;
  std::vector<std::string> wheel_names, rail_names;  ///< the extra names, listed in the error for an unknown one
  profile::ReadOptions wheel_file, rail_file;        ///< how profile files are read (the kind is set here)
};

/// The parsed [geometry] section, before any table is built.
struct GeometryDescription {
  std::filesystem::path table;  ///< `table`: a contact table file (nothing else is read then); empty: profiles
  std::array<std::string, 2> wheel_names, rail_names;  ///< [left, right] profile values as written (names or files)
  geometry::SetupInput setup;   ///< profiles, r0, gauge placement, inclination, flange_back_spacing
  /// `flange_clearance`, when given: the spacing is to be solved for it (geometry::spacing_for_clearance), starting
  /// from setup.flange_back_spacing.
  std::optional<double> flange_clearance;
  geometry::SearchOptions search;  ///< y_range, step, two_point_tolerance, flange_angle_threshold
};

/// Reads the [geometry] section: every key, its unit and default, the profiles (files read here). Throws
/// InputError naming file:line:col and key. Does not call s.finish(): the caller does, after its own checks.
GeometryDescription read_geometry_description(Section& s, const ProfileLookup& lookup = {});

}  // namespace wheelset::io
