// Sweeps over speed from the command line: a failed point is that point's result (stability), the classified
// limit-cycle runs and the bifurcation branches, and malformed numbers on each command exit 2 naming the flag.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.hpp"

namespace wheelset {
namespace {

using test::run_cli;

const std::string kCase = std::string("'") + WHEELSET_SOURCE_DIR + "/cases/haque1996/cg_load.toml'";
const std::string kSuspended = std::string("'") + WHEELSET_SOURCE_DIR + "/cases/examples/suspended_curve.toml'";

TEST(CliStability, ASpeedWithoutEquilibriumIsReportedAndTheOtherSpeedsAreKept) {
  // The suspended wheelset on a 300 m curve without cant: from 50 m/s the unbalanced lateral force leaves no
  // equilibrium on the tread (Newton fails), below it there is one. Before, the whole grid returned nothing.
  const auto r = run_cli("stability " + kSuspended +
                         " --set 'track.segment=[{kind=\"curve\", length=10000.0, radius=300.0, cant=0.0}]'"
                         " --speeds 5:60:12 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["hunting"].size(), 9u);  // 5 ... 45 m/s
  ASSERT_EQ(j["failed"].size(), 3u);   // 50, 55, 60 m/s
  EXPECT_EQ(j["failed"][0]["speed"].get<double>(), 50.0);
  EXPECT_NE(j["failed"][0]["message"].get<std::string>().find("equilibrium"), std::string::npos);
  EXPECT_NE(j["message"].get<std::string>().find("45 m/s"), std::string::npos) << j["message"];
}

TEST(CliStability, OneSpeedGivesItsModesAndAListIsTheGridSearched) {
  // One speed: its modes, the hunting mode's stability in the message, no search (it had been refused as "speed
  // range 2:2 m/s must increase").
  const auto one = run_cli("stability " + kSuspended + " --speeds 20 --json");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto j = nlohmann::json::parse(one.out);
  ASSERT_EQ(j["hunting"].size(), 1u);
  EXPECT_EQ(j["search"], "not_searched");
  EXPECT_TRUE(j["critical_speed"].is_null());
  EXPECT_NE(j["message"].get<std::string>().find("at 20 m/s is stable"), std::string::npos) << j["message"];
  // A list of unevenly spaced speeds is searched up to its last; speeds that do not increase are refused before
  // any work.
  const auto list = run_cli("stability " + kSuspended + " --speeds 5,10,12 --json");
  ASSERT_EQ(list.code, 0) << list.err;
  EXPECT_NE(nlohmann::json::parse(list.out)["message"].get<std::string>().find("up to 12 m/s"), std::string::npos)
      << list.out;
  const auto down = run_cli("stability " + kSuspended + " --speeds 30,10");
  EXPECT_EQ(down.code, 2);
  EXPECT_NE(down.err.find("must increase (10 m/s after 30 m/s)"), std::string::npos) << down.err;
}

TEST(CliLimitCycle, ClassifiesEachRunAndWritesItsCycles) {
  const auto dir = test::temp_dir("limit_cycle_cli");
  const auto r = run_cli("limit-cycle " + kCase + " --speeds 30 --initial-y 0.007 --distance 300 --out '" +
                         dir.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["outcome"], "limit_cycle");
  EXPECT_NEAR(j[0]["amplitude"].get<double>(), 0.008, 1e-6);
  EXPECT_FALSE(j[0].contains("cycles"));  // only in the file
  std::ifstream in(dir / "limit_cycles.json");
  const auto file = nlohmann::json::parse(in);
  EXPECT_GE(file[0]["cycles"].size(), 5u);  // a cycle that repeats 4 times
}

TEST(CliBifurcation, FollowsTheCycleDownAndUpAndReportsTheLowestSustainedSpeed) {
  const auto r = run_cli("bifurcation " + kCase + " --down 30,25 --up 30,32 --distance 200 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["down"].size(), 2u);
  ASSERT_EQ(j["up"].size(), 2u);
  for (const char* b : {"down", "up"})
    for (const auto& e : j[b]) EXPECT_EQ(e["outcome"], "limit_cycle") << b << " " << e["speed"];
  EXPECT_EQ(j["lowest_sustained_speed"].get<double>(), 25.0);
}

TEST(CliNumbers, AMalformedNumberOnEachCommandExitsTwoNamingTheFlagAndValue) {
  struct Case {
    std::string args, flag;
  };
  const std::vector<Case> cases = {
      {"geometry --wheel aar-1in20 --rail 136re --inclination x", "--inclination"},
      {"geometry --wheel aar-1in20 --rail 136re --inclination 1:y", "--inclination"},
      {"geometry --wheel cone:x --rail 136re", "cone:x"},
      {"limit-cycle " + kCase + " --speeds 30 --initial-y ,", "--initial-y"},
      {"limit-cycle " + kCase + " --speeds 1:40:1e10 --initial-y 0.007", "--speeds"},
      {"stability " + kCase + " --speeds 1:40:abc", "--speeds"},
      {"bifurcation " + kCase + " --down 30,x", "--down"},
      {"steady " + kCase + " --y-grid 0:0.001:1e10 --out /tmp/wheelset_never.csv", "--y-grid"},
      {"steady " + kCase + " --y x", "--y"},
      {"run " + kCase + " --set simulation.speed=x --out /tmp/wheelset_never", "simulation.speed"},
      {"geometry --r0 x", "--r0"},
      {"creep --xi x", "--xi"},
      {"hertz --load 1e4 --A x --B 1", "--A"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c.args << ": " << r.err;
  }
}

// wheelset sweep (docs/sweeps.md): the product of the varied keys, one row per point in index order; a rerun
// skips what is done; shards merge into the table of the whole sweep byte for byte, whatever the shards or the
// number of jobs; a point that cannot run is that point's row.
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The lines of a CSV file split at commas (the columns read here hold none).
std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST(CliSweep, ProductResumeShardsAndFailedPoints) {
  const auto dir = test::temp_dir("sweep");
  const std::string common = "sweep " + kCase +
                             " --vary simulation.speed=-5,20,30 --vary contact.mu_flange=0.3,0.5"
                             " --set simulation.end_time=0.3";
  const auto whole = run_cli(common + " --jobs 2 --out '" + (dir / "whole").string() + "'");
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_NE(whole.out.find("6 of 6 points present (4 end_time, 2 error)"), std::string::npos) << whole.out;
  // Standard error is a file here: no progress line (it had written one per point into the log).
  EXPECT_EQ(whole.err.find('\r'), std::string::npos) << whole.err;
  const auto rows = csv_rows(dir / "whole" / "sweep.csv");
  ASSERT_EQ(rows.size(), 7u);  // header and six points
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[1][1], "-5");  // the first key varies slowest
  EXPECT_EQ(rows[1][2], "0.3");
  EXPECT_EQ(rows[2][2], "0.5");
  EXPECT_EQ(rows[1][3], "error");
  EXPECT_EQ(rows[3][3], "end_time");
  nlohmann::json failed;
  std::ifstream(dir / "whole" / "points" / "000000.json") >> failed;
  EXPECT_NE(failed["message"].get<std::string>().find("simulation.speed"), std::string::npos) << failed;

  // A rerun runs nothing; with one point removed it runs that one.
  std::filesystem::remove(dir / "whole" / "points" / "000004.json");
  const auto again = run_cli(common + " --out '" + (dir / "whole").string() + "'");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("1 points to run (5 already done"), std::string::npos) << again.err;

  // Three shards, one job each, then a merge: the same table.
  for (const char* k : {"1/3", "2/3", "3/3"}) {
    const auto r = run_cli(common + " --jobs 1 --shard " + k + " --out '" + (dir / "sharded").string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const auto merged = run_cli(common + " --merge --out '" + (dir / "sharded").string() + "'");
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(slurp(dir / "sharded" / "sweep.csv"), slurp(dir / "whole" / "sweep.csv"));
  EXPECT_EQ(csv_rows(dir / "whole" / "times.csv").size(), 7u);  // the wall times, apart

  // Another sweep into the same folder, an unknown key and a malformed list are refused before anything runs.
  const auto other = run_cli("sweep " + kCase + " --vary simulation.speed=10,20 --out '" + (dir / "whole").string() + "'");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds another sweep"), std::string::npos) << other.err;
  const auto unknown = run_cli("sweep " + kCase + " --vary simulation.sped=10,20 --out '" + (dir / "x").string() + "'");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown key 'simulation.sped'"), std::string::npos) << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "points"));
  const auto shard = run_cli("sweep " + kCase + " --vary simulation.speed=10,20 --shard 4/3 --out '" + (dir / "z").string() + "'");
  EXPECT_EQ(shard.code, 2);
  EXPECT_NE(shard.err.find("--shard '4/3'"), std::string::npos) << shard.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "z"));
  const auto empty = run_cli("sweep " + kCase + " --vary simulation.speed=10:20:0 --out '" + (dir / "z").string() + "'");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("--vary simulation.speed"), std::string::npos) << empty.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "z"));
  const auto malformed = run_cli("sweep " + kCase + " --vary simulation.speed=10,,20 --out '" + (dir / "y").string() + "'");
  EXPECT_EQ(malformed.code, 2);
  EXPECT_NE(malformed.err.find("--vary simulation.speed"), std::string::npos) << malformed.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wheelset
