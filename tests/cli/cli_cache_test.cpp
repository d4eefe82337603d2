// The contact-table cache as a user meets it: the second run of a case loads the table the first one stored and
// writes the same bytes; WHEELSET_CACHE=off stores nothing; a damaged file is reported, rebuilt and the run's
// results do not change; `wheelset cache clear` empties it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_util.hpp"

namespace wheelset::test {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".wstable";
  return n;
}

// Sets an environment variable for the life of the object.
struct Env {
  std::string name, saved;
  bool had;
  Env(const std::string& n, const std::string& v) : name(n) {
    const char* old = std::getenv(n.c_str());
    had = old != nullptr;
    if (had) saved = old;
    ::setenv(n.c_str(), v.c_str(), 1);
  }
  ~Env() { had ? ::setenv(name.c_str(), saved.c_str(), 1) : ::unsetenv(name.c_str()); }
};

TEST(CliCache, TheSecondRunLoadsTheTableAndWritesTheSameBytes) {
  const fs::path dir = temp_dir("cli_cache"), cache = dir / "cache";
  const Env e("WHEELSET_CACHE_DIR", cache.string());
  const std::string run =
      "run '" WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml' --set simulation.end_time=1 --out ";
  const CliResult cold = run_cli(run + "'" + (dir / "cold").string() + "'");
  ASSERT_EQ(cold.code, 0) << cold.err;
  EXPECT_EQ(entries(cache), 1u);
  const CliResult warm = run_cli(run + "'" + (dir / "warm").string() + "'");
  ASSERT_EQ(warm.code, 0) << warm.err;
  EXPECT_EQ(warm.err.find("warning"), std::string::npos) << warm.err;
  for (const char* f : {"timeseries.csv", "criteria.csv"})
    EXPECT_EQ(slurp(dir / "cold" / f), slurp(dir / "warm" / f)) << f;
  {
    const Env off("WHEELSET_CACHE", "off");
    const CliResult clear = run_cli("cache clear");
    EXPECT_EQ(clear.code, 0);
    EXPECT_EQ(entries(cache), 1u);  // disabled: not even cleared
    fs::remove_all(cache);
    const CliResult r = run_cli(run + "'" + (dir / "off").string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(entries(cache), 0u);
  }
  ASSERT_EQ(run_cli(run + "'" + (dir / "again").string() + "'").code, 0);
  ASSERT_EQ(entries(cache), 1u);
  const fs::path file = fs::directory_iterator(cache)->path();
  fs::resize_file(file, fs::file_size(file) / 2);
  const CliResult damaged = run_cli(run + "'" + (dir / "damaged").string() + "'");
  ASSERT_EQ(damaged.code, 0) << damaged.err;
  EXPECT_NE(damaged.err.find("wheelset: warning: contact-table cache file"), std::string::npos) << damaged.err;
  EXPECT_EQ(slurp(dir / "cold" / "timeseries.csv"), slurp(dir / "damaged" / "timeseries.csv"));
  EXPECT_EQ(entries(cache), 1u);  // stored again
  const CliResult path = run_cli("cache path");
  EXPECT_EQ(path.out, cache.string() + "\n");
  const CliResult clear = run_cli("cache clear");
  EXPECT_EQ(clear.code, 0);
  EXPECT_NE(clear.out.find("removed 1 file"), std::string::npos) << clear.out;
  EXPECT_EQ(entries(cache), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wheelset::test
