// The same inputs give byte-identical outputs: run after run, and whatever the number of parallel jobs (issue 16).
// Only the wall times (summary.json's wall_time, a sweep's times.csv) may differ.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_util.hpp"

namespace wheelset {
namespace {

const std::string kCase = std::string("'") + WHEELSET_SOURCE_DIR + "/cases/haque1996/cg_load.toml'";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json without_wall_time(const std::filesystem::path& p) {
  nlohmann::json j = nlohmann::json::parse(slurp(p));
  j.erase("wall_time");
  return j;
}

TEST(CliDeterminism, ARunGivesTheSameBytesEveryTime) {
  const auto dir = test::temp_dir("determinism_run");
  for (const char* k : {"a", "b"}) {
    const auto r = test::run_cli("run " + kCase + " --out '" + (dir / k).string() +
                                 "' --npy --set simulation.end_time=1.0 --set 'contact.normal=\"elastic\"'");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  for (const char* f : {"timeseries.csv", "timeseries.npy", "criteria.csv"})
    EXPECT_EQ(slurp(dir / "a" / f), slurp(dir / "b" / f)) << f;
  EXPECT_EQ(without_wall_time(dir / "a" / "summary.json"), without_wall_time(dir / "b" / "summary.json"));
}

TEST(CliDeterminism, SweepsAndLimitCycleTablesDoNotDependOnTheJobs) {
  const auto dir = test::temp_dir("determinism_jobs");
  for (const char* jobs : {"1", "2"}) {
    const auto out = dir / (std::string("sweep") + jobs);
    auto r = test::run_cli("sweep " + kCase + " --out '" + out.string() + "' --jobs " + jobs +
                           " --vary simulation.speed=10:35:6 --vary loads.lateral_force=0,30000 "
                           "--set simulation.end_time=0.5");
    ASSERT_EQ(r.code, 0) << r.err;
    r = test::run_cli("limit-cycle " + kCase + " --speeds 10,20,30 --initial-y 0.002,0.006 --distance 30 --jobs " +
                      jobs + " --out '" + (dir / (std::string("cycles") + jobs)).string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(slurp(dir / "sweep1" / "sweep.csv"), slurp(dir / "sweep2" / "sweep.csv"));
  EXPECT_FALSE(slurp(dir / "sweep1" / "sweep.csv").empty());
  for (const char* f : {"limit_cycles.csv", "limit_cycles.json"})
    EXPECT_EQ(slurp(dir / "cycles1" / f), slurp(dir / "cycles2" / f)) << f;
}

}  // namespace
}  // namespace wheelset
