#pragma once
// The contact-table cache on disk (docs/cases.md, "Cache"): a built table with the flange-back spacing solved for it,
// keyed by everything that defines them (the [geometry] section's profiles, set-up and search options: io/case_file)
// and by the code that built them, so that a second run, and every process of a sweep that shares the geometry,
// loads the table instead of solving the spacing and searching the contacts again.
//
// One file per entry, `<hash>.wstable`, written atomically: a header with the full key and code version (a hash
// collision or another build is a miss, never a wrong table), the data, and a checksum. A file that is truncated or
// corrupt is reported by a warning, removed, and the table rebuilt. The data are the table's points as this build
// lays them out in memory: a file is only ever read by the build that wrote it. The directory keeps the 32 newest
// entries (each rebuilt binary writes new ones).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "wheelset/geometry/contact_table.hpp"

namespace wheelset::io {

struct CachedGeometry {
  double flange_back_spacing = 0;  ///< the spacing the table was built on (solved for a flange clearance) [m]
  geometry::ContactTable table;
};

class TableCache {
 public:
  /// A cache in `dir` (empty: disabled) for the code identified by `code_version`.
  TableCache(std::filesystem::path dir, std::string code_version);
  /// From the environment: WHEELSET_CACHE = off (or 0, false, no) disables it; the directory is WHEELSET_CACHE_DIR,
  /// else $XDG_CACHE_HOME/wheelset, else $HOME/.cache/wheelset (none of them: disabled); the code is build_identity().
  static TableCache from_environment();

  bool enabled() const { return !dir_.empty(); }
  const std::filesystem::path& dir() const { return dir_; }
  /// The entry's file.
  std::filesystem::path path_of(const std::string& key) const;
  /// The entry for key, or nullopt: disabled, absent, or written for another key or code version (silently), or
  /// unreadable (a warning naming the file and what is wrong with it; the file is removed).
  std::optional<CachedGeometry> load(const std::string& key) const;
  /// Writes the entry atomically. Failing to write is a warning: the run goes on without the cache.
  void store(const std::string& key, const CachedGeometry& entry) const;
  /// Removes every entry (and temporary files left by interrupted writes); returns how many files.
  std::size_t clear() const;

 private:
  std::filesystem::path dir_;
  std::string code_version_;
};

/// The identity of the code that builds tables: the version, the cache format, and the path, size and modification
/// time of the binary that holds this library (a rebuilt binary misses every entry of the one before).
std::string build_identity();

}  // namespace wheelset::io
