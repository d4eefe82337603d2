// Sweeps over speed from the command line: a failed point is that point's result (stability), the classified
// limit-cycle runs and the bifurcation branches, and malformed numbers on each command exit 2 naming the flag.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

}  // namespace
}  // namespace wheelset
