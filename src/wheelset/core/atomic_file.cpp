#include "wheelset/core/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <system_error>

#include "wheelset/core/error.hpp"

namespace wheelset::core {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path(), ec);
  if (ec) throw IoError(fmt::format("cannot create directory '{}': {}", path_.parent_path().string(), ec.message()));
  tmp_ = fs::path(path_.string() + fmt::format(".tmp.{}", ::getpid()));
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw IoError(fmt::format("cannot open '{}' for writing", tmp_.string()));
}

AtomicFile::~AtomicFile() {
  if (!f_) return;
  std::fclose(f_);
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    throw IoError(fmt::format("cannot write '{}'", path_.string()));
}

void AtomicFile::write_at(long offset, std::string_view bytes) {
  if (std::fseek(f_, offset, SEEK_SET) != 0) throw IoError(fmt::format("cannot write '{}'", path_.string()));
  write(bytes);
  if (std::fseek(f_, 0, SEEK_END) != 0) throw IoError(fmt::format("cannot write '{}'", path_.string()));
}

void AtomicFile::commit() {
  const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  std::error_code ec;
  if (!ok || !closed) {
    fs::remove(tmp_, ec);
    throw IoError(fmt::format("cannot write '{}'", path_.string()));
  }
  fs::rename(tmp_, path_, ec);
  if (ec) {
    fs::remove(tmp_, ec);
    throw IoError(fmt::format("cannot rename '{}' to '{}'", tmp_.string(), path_.string()));
  }
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

}  // namespace wheelset::core
