#pragma once
// Output files are written atomically: to a temporary file beside the target, then renamed over it, so that a
// reader (or a crash) never sees a half-written file.

#include <filesystem>
#include <string_view>

namespace wheelset::core {

/// Writes content to path atomically, creating parent directories. Throws IoError on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace wheelset::core
