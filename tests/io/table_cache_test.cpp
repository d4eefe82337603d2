// The contact-table cache on disk (io/table_cache.hpp): a hit gives the table that was built, to the bit; another
// profile, set-up key or code version misses; a corrupt or truncated file is rebuilt with a warning, never used.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "wheelset/core/warning.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/table_cache.hpp"

namespace wheelset::io {
namespace {

namespace fs = std::filesystem;

const std::string kCase = WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml";

// The paper's geometry with a coarse table (a quick build), and its key.
struct Built {
  std::string key;
  CachedGeometry entry;
};
Built build(std::vector<std::string> set = {}) {
  set.push_back("geometry.step=0.0005");
  const CaseDescription d = read_case_description(kCase, set);
  const auto profiles = place_profiles(d.geometry);
  return {geometry_key(d.geometry),
          {profiles->input().flange_back_spacing, geometry::build_contact_table(*profiles, d.geometry.search)}};
}

std::string build_key_only(const std::string& set) {
  return geometry_key(read_case_description(kCase, {set, "geometry.step=0.0005"}).geometry);
}

// The same double to the bit (NaN included: an absent event).
std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Points, samples between them and the events: to the bit.
void expect_same_table(const geometry::ContactTable& a, const geometry::ContactTable& b) {
  ASSERT_EQ(a.branches().size(), b.branches().size());
  for (std::size_t i = 0; i < a.branches().size(); ++i) {
    ASSERT_EQ(a.branches()[i].size(), b.branches()[i].size());
    for (std::size_t k = 0; k < a.branches()[i].size(); ++k) {
      const geometry::TablePoint &p = a.branches()[i][k], &q = b.branches()[i][k];
      EXPECT_EQ(bits(p.y), bits(q.y));
      EXPECT_EQ(bits(p.z.f), bits(q.z.f));
      EXPECT_EQ(bits(p.phi.d2), bits(q.phi.d2));
      EXPECT_EQ(bits(p.wheel[1].contact[0].delta), bits(q.wheel[1].contact[0].delta));
    }
  }
  for (double y = a.y_min(); y <= a.y_max(); y += 1.3e-4) {
    const geometry::TableSample s = a.at(y, 0.004), t = b.at(y, 0.004);
    EXPECT_EQ(bits(s.z), bits(t.z)) << y;
    EXPECT_EQ(bits(s.phi_psipsi), bits(t.phi_psipsi)) << y;
    EXPECT_EQ(bits(s.wheel[0].contact[0].r), bits(t.wheel[0].contact[0].r)) << y;
  }
  EXPECT_EQ(a.events().side[0].jump_y, b.events().side[0].jump_y);
  EXPECT_EQ(bits(a.events().side[1].climb_limit_y), bits(b.events().side[1].climb_limit_y));
  EXPECT_EQ(a.events().end_reason_max, b.events().end_reason_max);
  EXPECT_EQ(a.info().description, b.info().description);
  EXPECT_EQ(a.info().has_yaw, b.info().has_yaw);
}

// Warnings of the library, collected while alive.
struct Warnings {
  std::vector<std::string> got;
  core::WarningHandler previous;
  Warnings() { previous = core::set_warning_handler([this](std::string_view m) { got.emplace_back(m); }); }
  ~Warnings() { core::set_warning_handler(previous); }
};

TEST(TableCache, AHitIsTheBuiltTableAndItsSpacing) {
  const fs::path dir = test::temp_dir("table_cache_hit");
  const TableCache cache(dir, "test 1");
  const Built b = build();
  EXPECT_FALSE(cache.load(b.key).has_value());
  cache.store(b.key, b.entry);
  ASSERT_TRUE(fs::exists(cache.path_of(b.key)));
  const std::optional<CachedGeometry> hit = cache.load(b.key);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->flange_back_spacing, b.entry.flange_back_spacing);
  expect_same_table(hit->table, b.entry.table);
  EXPECT_EQ(cache.clear(), 1u);
  EXPECT_FALSE(cache.load(b.key).has_value());
  fs::remove_all(dir);
}

TEST(TableCache, AnotherProfileSetUpKeyOrCodeVersionMisses) {
  const fs::path dir = test::temp_dir("table_cache_miss");
  const TableCache cache(dir, "test 1");
  const Built b = build();
  cache.store(b.key, b.entry);
  for (const char* set : {"geometry.wheel=\"s1002\"", "geometry.rail=\"132re\"", "geometry.flange_clearance=0.007",
                          "geometry.gauge=1.436", "geometry.inclination=0.03"}) {
    const std::string other = build_key_only(set);
    EXPECT_NE(other, b.key) << set;
    EXPECT_NE(cache.path_of(other), cache.path_of(b.key)) << set;
    EXPECT_FALSE(cache.load(other).has_value()) << set;
  }
  const TableCache rebuilt(dir, "test 2");  // another binary
  EXPECT_FALSE(rebuilt.load(b.key).has_value());
  // A file holding another entry under this one's name (a hash collision) is a miss too.
  fs::copy_file(cache.path_of(b.key), rebuilt.path_of(b.key));
  EXPECT_FALSE(rebuilt.load(b.key).has_value());
  EXPECT_TRUE(cache.load(b.key).has_value());
  fs::remove_all(dir);
}

TEST(TableCache, ACorruptOrTruncatedFileIsRebuiltWithAWarning) {
  const fs::path dir = test::temp_dir("table_cache_corrupt");
  const TableCache cache(dir, "test 1");
  const Built b = build();
  const fs::path file = cache.path_of(b.key);
  auto damage = [&](auto edit) {
    cache.store(b.key, b.entry);
    std::string bytes;
    {
      std::ifstream in(file, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    edit(bytes);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
    Warnings w;
    EXPECT_FALSE(cache.load(b.key).has_value());
    EXPECT_FALSE(fs::exists(file));  // removed: the next run rebuilds and stores it again
    EXPECT_EQ(w.got.size(), 1u);
    return w.got.empty() ? std::string() : w.got[0];
  };
  const std::string flipped = damage([](std::string& s) { s[s.size() / 2] ^= 0x10; });
  EXPECT_NE(flipped.find("fails its checksum"), std::string::npos) << flipped;
  EXPECT_NE(flipped.find(file.string()), std::string::npos) << flipped;
  const std::string cut = damage([](std::string& s) { s.resize(s.size() / 3); });
  EXPECT_NE(cut.find("bytes of data, its header says"), std::string::npos) << cut;
  const std::string header = damage([](std::string& s) { s.resize(12); });
  EXPECT_NE(header.find("ends early"), std::string::npos) << header;
  const std::string other = damage([](std::string& s) { s[0] = 'X'; });
  EXPECT_NE(other.find("is not a wheelset table cache file"), std::string::npos) << other;
  fs::remove_all(dir);
}

TEST(TableCache, TheEnvironmentChoosesOrDisablesIt) {
  const char* keep = std::getenv("WHEELSET_CACHE_DIR");
  const std::string saved = keep ? keep : "";
  ::setenv("WHEELSET_CACHE_DIR", "/tmp/wheelset_cache_env_test", 1);
  EXPECT_EQ(TableCache::from_environment().dir(), fs::path("/tmp/wheelset_cache_env_test"));
  ::setenv("WHEELSET_CACHE", "off", 1);
  EXPECT_FALSE(TableCache::from_environment().enabled());
  ::unsetenv("WHEELSET_CACHE");
  if (keep) ::setenv("WHEELSET_CACHE_DIR", saved.c_str(), 1); else ::unsetenv("WHEELSET_CACHE_DIR");
  EXPECT_NE(build_identity().find(WHEELSET_VERSION), std::string::npos);
}

}  // namespace
}  // namespace wheelset::io
