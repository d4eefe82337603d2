#include "wheelset/io/table_cache.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>
#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <cstdio>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "wheelset/core/atomic_file.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/warning.hpp"

namespace wheelset::io {
namespace {

namespace fs = std::filesystem;
using geometry::TablePoint;
static_assert(std::is_trivially_copyable_v<TablePoint>, "the cache stores table points as bytes");

constexpr char kMagic[8] = {'W', 'S', 'T', 'A', 'B', 'L', 'E', '1'};
constexpr int kFormat = 1;  // bump when the file layout changes
constexpr const char* kSuffix = ".wstable";
constexpr std::size_t kMaxEntries = 32;  // about 25 MB of the paper's tables

// A 64-bit hash of bytes, eight at a time (a checksum against truncation and corruption, and the file name; not
// cryptographic: the header's full key decides a hit).
std::uint64_t hash64(std::string_view s) {
  std::uint64_t h = 0x9E3779B97F4A7C15ULL ^ s.size();
  std::size_t i = 0;
  for (; i + 8 <= s.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, s.data() + i, 8);
    h = (h ^ w) * 0xFF51AFD7ED558CCDULL;
    h ^= h >> 32;
  }
  std::uint64_t w = 0;
  std::memcpy(&w, s.data() + i, s.size() - i);
  h = (h ^ w) * 0xC4CEB9FE1A85EC53ULL;
  return h ^ (h >> 29);
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_ += s;
  }
  void put_bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Reads what Writer wrote; running past the end throws (a truncated file).
class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    return std::string(take(n), n);
  }
  const char* take(std::uint64_t n) {
    if (n > in_.size() - pos_) throw std::runtime_error("ends early");
    const char* p = in_.data() + pos_;
    pos_ += n;
    return p;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  std::string_view in_;
  std::size_t pos_ = 0;
};

void put_events(Writer& w, const geometry::TableEvents& e) {
  for (const geometry::SideEvents& s : e.side) {
    w.put(s.flange_onset_y);
    w.put<std::uint64_t>(s.jump_y.size());
    for (double y : s.jump_y) w.put(y);
    w.put(s.max_contact_angle);
    w.put(s.max_contact_angle_y);
    w.put(s.climb_limit_y);
  }
  w.put_string(e.end_reason_min);
  w.put_string(e.end_reason_max);
}

geometry::TableEvents get_events(Reader& r) {
  geometry::TableEvents e;
  for (geometry::SideEvents& s : e.side) {
    s.flange_onset_y = r.get<double>();
    const auto n = r.get<std::uint64_t>();
    if (n > 1000) throw std::runtime_error("has an impossible number of contact jumps");
    for (std::uint64_t i = 0; i < n; ++i) s.jump_y.push_back(r.get<double>());
    s.max_contact_angle = r.get<double>();
    s.max_contact_angle_y = r.get<double>();
    s.climb_limit_y = r.get<double>();
  }
  e.end_reason_min = r.get_string();
  e.end_reason_max = r.get_string();
  return e;
}

void put_payload(Writer& w, const std::string& code_version, const std::string& key, const CachedGeometry& g) {
  w.put_string(code_version);
  w.put_string(key);
  w.put(g.flange_back_spacing);
  const geometry::TableInfo& info = g.table.info();
  w.put(info.two_point_tolerance);
  w.put(info.flange_angle_threshold);
  w.put(info.r0);
  w.put<std::uint8_t>(info.has_yaw);
  w.put<std::uint8_t>(info.has_curvatures);
  w.put_string(info.description);
  put_events(w, g.table.events());
  w.put<std::uint64_t>(sizeof(TablePoint));
  w.put<std::uint64_t>(g.table.branches().size());
  for (const auto& b : g.table.branches()) {
    w.put<std::uint64_t>(b.size());
    w.put_bytes(b.data(), b.size() * sizeof(TablePoint));
  }
}

}  // namespace

TableCache::TableCache(fs::path dir, std::string code_version)
    : dir_(std::move(dir)), code_version_(std::move(code_version)) {}

TableCache TableCache::from_environment() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  const std::string mode = env("WHEELSET_CACHE");
  if (mode == "off" || mode == "0" || mode == "false" || mode == "no") return {{}, {}};
  fs::path dir;
  if (!env("WHEELSET_CACHE_DIR").empty()) dir = env("WHEELSET_CACHE_DIR");
  else if (!env("XDG_CACHE_HOME").empty()) dir = fs::path(env("XDG_CACHE_HOME")) / "wheelset";
  else if (!env("HOME").empty()) dir = fs::path(env("HOME")) / ".cache" / "wheelset";
  return {dir, build_identity()};
}

fs::path TableCache::path_of(const std::string& key) const {
  return dir_ / fmt::format("{:016x}{}", hash64(code_version_ + '\n' + key), kSuffix);
}

std::optional<CachedGeometry> TableCache::load(const std::string& key) const {
  if (!enabled()) return std::nullopt;
  const fs::path path = path_of(key);
  // Mapped, not read: the 0.7 MB come from the page cache without a copy into fresh memory (each fresh page of a
  // short process is a page fault: 699 against 522 for a 1 ms run). Entries are replaced by a rename, never
  // truncated in place, so a mapped file stays whole.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  const std::size_t bytes = ::fstat(fd, &st) == 0 && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) : 0;
  void* mapped = bytes > 0 ? ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0) : MAP_FAILED;
  ::close(fd);
  const std::unique_ptr<void, std::function<void(void*)>> mapping(
      mapped == MAP_FAILED ? nullptr : mapped, [bytes](void* m) { ::munmap(m, bytes); });
  const std::string_view data(static_cast<const char*>(mapping.get()), mapping ? bytes : 0);
  try {
    Reader header(data);
    if (std::memcmp(header.take(sizeof kMagic), kMagic, sizeof kMagic) != 0)
      throw std::runtime_error("is not a wheelset table cache file");
    const auto size = header.get<std::uint64_t>();
    const auto sum = header.get<std::uint64_t>();
    const std::string_view body = data.substr(sizeof kMagic + 16);
    if (body.size() != size)
      throw std::runtime_error(fmt::format("has {} bytes of data, its header says {}", body.size(), size));
    if (hash64(body) != sum) throw std::runtime_error("fails its checksum");
    Reader r(body);
    if (r.get_string() != code_version_ || r.get_string() != key) return std::nullopt;  // another entry's file
    CachedGeometry g;
    g.flange_back_spacing = r.get<double>();
    geometry::TableInfo info;
    info.two_point_tolerance = r.get<double>();
    info.flange_angle_threshold = r.get<double>();
    info.r0 = r.get<double>();
    info.has_yaw = r.get<std::uint8_t>() != 0;
    info.has_curvatures = r.get<std::uint8_t>() != 0;
    info.description = r.get_string();
    geometry::TableEvents events = get_events(r);
    if (r.get<std::uint64_t>() != sizeof(TablePoint)) throw std::runtime_error("was written by another build");
    const auto nb = r.get<std::uint64_t>();
    if (nb == 0 || nb > 1000) throw std::runtime_error(fmt::format("has {} branches", nb));
    std::vector<std::vector<TablePoint>> branches(nb);
    for (auto& b : branches) {
      const auto n = r.get<std::uint64_t>();
      if (n > size / sizeof(TablePoint)) throw std::runtime_error("has a branch longer than the file");
      b.resize(n);
      std::memcpy(b.data(), r.take(n * sizeof(TablePoint)), n * sizeof(TablePoint));
    }
    if (!r.done()) throw std::runtime_error("has data after the table");
    g.table = geometry::ContactTable(std::move(branches), std::move(events), std::move(info));
    return g;
  } catch (const std::exception& e) {
    core::warn(fmt::format("contact-table cache file '{}' {}: it is removed and the table rebuilt", path.string(),
                           e.what()));
    std::error_code ec;
    fs::remove(path, ec);
    return std::nullopt;
  }
}

void TableCache::store(const std::string& key, const CachedGeometry& entry) const {
  if (!enabled()) return;
  // Magic, the data's size and checksum (filled in once the data are written after them), the data.
  Writer w;
  w.put_bytes(kMagic, sizeof kMagic);
  constexpr std::size_t head = sizeof kMagic + 16;
  w.str().resize(head);
  put_payload(w, code_version_, key, entry);
  const std::string_view body = std::string_view(w.str()).substr(head);
  const std::uint64_t size = body.size(), sum = hash64(body);
  std::memcpy(w.str().data() + sizeof kMagic, &size, 8);
  std::memcpy(w.str().data() + sizeof kMagic + 8, &sum, 8);
  try {
    core::write_file_atomic(path_of(key), w.str());
  } catch (const IoError& e) {
    core::warn(fmt::format("the contact table is not cached: {} (WHEELSET_CACHE=off disables the cache)", e.what()));
    return;
  }
  // Bounded: every rebuilt binary writes new entries; the oldest beyond kMaxEntries go.
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == kSuffix) entries.emplace_back(it->last_write_time(ec), it->path());
  if (entries.size() <= kMaxEntries) return;
  std::sort(entries.begin(), entries.end());
  for (std::size_t i = 0; i + kMaxEntries < entries.size(); ++i) fs::remove(entries[i].second, ec);
}

std::size_t TableCache::clear() const {
  if (!enabled()) return 0;
  std::size_t n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    // Entries, and temporaries of interrupted writes (write_file_atomic's "<name>.tmp.<pid>").
    if (name.ends_with(kSuffix) || name.find(std::string(kSuffix) + ".tmp.") != std::string::npos) {
      std::error_code rm;
      if (fs::remove(it->path(), rm)) ++n;
    }
  }
  return n;
}

std::string build_identity() {
  static const std::string identity = [] {
    static const char anchor = 0;
    std::string file = "/proc/self/exe";
    Dl_info info;
    if (dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr && info.dli_fname[0] != '\0') file = info.dli_fname;
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0 && ::stat("/proc/self/exe", &st) == 0) file = "/proc/self/exe";
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(file, ec);
    return fmt::format("wheelset {} cache format {} binary {} size {} mtime {}.{:09d}", WHEELSET_VERSION, kFormat,
                       ec ? file : canonical.string(), static_cast<long long>(st.st_size),
                       static_cast<long long>(st.st_mtim.tv_sec), static_cast<long>(st.st_mtim.tv_nsec));
  }();
  return identity;
}

}  // namespace wheelset::io
