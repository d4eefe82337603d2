#pragma once
// Case files: every parameter of a run, as TOML. The keys, their units and defaults are documented in
// docs/cases.md; unknown keys and wrong types are errors naming the file, line, column and key.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "wheelset/dynamics/geometry_source.hpp"
#include "wheelset/dynamics/model.hpp"
#include "wheelset/io/case_geometry.hpp"
#include "wheelset/io/irregularity_file.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset::io {

/// A case file as read: every struct filled (the structs hold the defaults; the reader keeps none of its own), the
/// geometry as a description (profiles read, no table built yet).
/// The plausible range of simulation.speed [m/s] (docs/cases.md): below, a run would crawl without end; above, it is
/// no railway. Time simulations at other speeds (limit-cycle tables) keep to it too.
inline constexpr double kMinSpeed = 0.01, kMaxSpeed = 200.0;

struct CaseDescription {
  std::filesystem::path file;           ///< the case file
  std::string title;                    ///< [case] title
  dynamics::ModelConfig model;          ///< [wheelset], [contact], [loads], [suspension], [rails], simulation.speed
  GeometryDescription geometry;         ///< [geometry]
  track::Track track;                   ///< [track]
  IrregularityDescription irregularity; ///< [irregularity] (built into the track by build_case)
  solve::SimulationOptions simulation;  ///< [simulation]
  solve::InitialState initial;          ///< [initial]
};

/// A case ready to run: the description's structs and the contact geometry built from it.
struct Case {
  std::filesystem::path file;
  std::string title;
  dynamics::ModelConfig model;
  std::shared_ptr<const dynamics::GeometrySource> geometry;  ///< the contact table of [geometry]
  /// The placed profiles of [geometry] (what the elastic contact searches); null when it names a table file.
  std::shared_ptr<const geometry::WheelsetTrack> profiles;
  track::Track track;
  solve::SimulationOptions simulation;
  solve::InitialState initial;
};

/// Reads a case file and applies the overrides ("dotted.key=value", TOML syntax) first.
/// Throws InputError (with file:line:col and key) for any invalid or unknown entry, IoError if unreadable.
CaseDescription read_case_description(const std::filesystem::path& file,
                                      const std::vector<std::string>& overrides = {});

/// The one place that builds what a case describes: the contact geometry (the table file read, or the table
/// computed from the profiles, with the flange-back spacing solved for a given flange clearance first).
Case build_case(CaseDescription d);

/// read_case_description, then build_case.
Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// Everything the placed profiles and the contact table of a [geometry] description are built from, as exact text:
/// the key of the contact-table cache on disk (io/table_cache.hpp).
std::string geometry_key(const GeometryDescription& d);

/// The profiles of a [geometry] description placed on the track (the flange-back spacing solved for a given
/// flange clearance first); null when it names a contact-table file.
std::shared_ptr<const geometry::WheelsetTrack> place_profiles(GeometryDescription d);

}  // namespace wheelset::io
