#pragma once
// Output files are written atomically: to a temporary file beside the target ("<name>.tmp.<pid>"), then renamed
// over it, so that a reader (or a crash) never sees a half-written file.

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace wheelset::core {

/// A file written as it goes (a long time series streamed to disk): its temporary is created at once, written by
/// write(), and renamed over the target by commit(); destroyed uncommitted (an exception), the temporary is removed.
class AtomicFile {
 public:
  /// Creates the parent directories and the temporary. Throws IoError.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  /// Appends bytes (throws IoError on a failed write).
  void write(std::string_view bytes);
  /// Overwrites bytes at `offset` from the start, then goes on at the end (the .npy header's row count).
  void write_at(long offset, std::string_view bytes);
  /// Flushes to disk and renames the temporary over the target. Throws IoError.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, tmp_;
  std::FILE* f_ = nullptr;
};

/// Writes content to path atomically, creating parent directories. Throws IoError on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace wheelset::core
