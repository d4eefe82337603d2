// The steady command with two-point contact (tread + flange on one wheel, rigid and flexible rails): JSON, grid CSV,
// errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_util.hpp"

namespace wheelset {
namespace {

using test::run_cli;

const std::string kCase = std::string("'") + WHEELSET_SOURCE_DIR + "/cases/haque1996/cg_load.toml'";

TEST(CliSteadyTwoPoint, PrintsTreadFlangeAndOtherWheelAsJson) {
  const auto r = run_cli("steady " + kCase + " --two-point left --lateral-force 30000 --yaw 0.005 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>()) << j["message"];
  EXPECT_EQ(j["two_point"], "compressive");
  EXPECT_EQ(j["required_lateral_force"].get<double>(), 30000.0);
  ASSERT_EQ(j["contacts"].size(), 3u);
  EXPECT_TRUE(j["contacts"][0]["flange"].get<bool>());   // left flange
  EXPECT_FALSE(j["contacts"][2]["flange"].get<bool>());  // left tread
  EXPECT_EQ(j["contacts"][2]["wheel"], "left");
  for (int c = 0; c < 3; ++c) EXPECT_GT(j["contacts"][c]["N"].get<double>(), 0.0);
  EXPECT_NEAR(j["y"].get<double>(), 0.008, 1e-6);  // the flange jump of the 8 mm clearance
  ASSERT_EQ(j["two_point_range"].size(), 2u);
  EXPECT_LT(j["two_point_range"][0].get<double>(), 30000.0);
}

TEST(CliSteadyTwoPoint, LateralForceGridWritesTheSteadyCsvWithTheTreadForceInNSecond) {
  const auto dir = test::temp_dir("steady_two_point");
  const auto file = dir / "tp.csv";
  const auto r = run_cli("steady " + kCase + " --two-point right --lateral-force-grid -70000:-40000:4 --yaw-grid "
                         "-0.005,0.005 --out '" + file.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // comment
  std::getline(in, line);  // header
  EXPECT_NE(line.find("N_second [N]"), std::string::npos);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 17u) << line;
    EXPECT_NEAR(v[1], -0.008, 1e-6);  // y at the right flange jump
    EXPECT_EQ(v[3], 1.0) << line;     // converged: all inside the two-point range
    EXPECT_GT(v[10], 0.0);            // N_second: the right tread
    EXPECT_EQ(v[15], 0.0);            // flange_left
    EXPECT_EQ(v[16], 1.0);            // flange_right
  }
  EXPECT_EQ(rows, 8);
  std::filesystem::remove_all(dir);
}

TEST(CliSteadyTwoPoint, OutsideTheRangeTheJsonSaysWhichContactLetsGo) {
  const auto r = run_cli("steady " + kCase + " --two-point left --lateral-force 100000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["two_point"], "tread_lifts");
  EXPECT_NE(j["message"].get<std::string>().find("climbs"), std::string::npos);
}

const std::string kFlexible = " --set rails.flexible=true --set rails.mass=200 --set rails.stiffness=2e7 "
                              "--set rails.damping=2e5";

TEST(CliSteadyTwoPointFlexible, TakesYAndPrintsTheRequiredLateralForceAndRailDeflections) {
  // y = the left jump (8 mm) + 1 mm: the left rail deflects by about 1 mm and carries about k_r * 1 mm = 20 kN.
  const auto r = run_cli("steady " + kCase + kFlexible + " --two-point left --y 0.009 --yaw 0.005 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>()) << j["message"];
  EXPECT_EQ(j["two_point"], "compressive");
  EXPECT_EQ(j["y"].get<double>(), 0.009);
  ASSERT_EQ(j["contacts"].size(), 3u);
  EXPECT_TRUE(j["contacts"][0]["flange"].get<bool>());
  EXPECT_FALSE(j["contacts"][2]["flange"].get<bool>());
  for (int c = 0; c < 3; ++c) EXPECT_GT(j["contacts"][c]["N"].get<double>(), 0.0);
  EXPECT_NEAR(j["rail_deflection"]["left"].get<double>(), 1e-3, 3e-5);
  EXPECT_GT(j["required_lateral_force"].get<double>(), 0.0);
  ASSERT_EQ(j["two_point_y_range"].size(), 2u);
  EXPECT_LT(j["two_point_y_range"][0].get<double>(), 0.009);
  EXPECT_GT(j["two_point_y_range"][1].get<double>(), 0.009);
}

TEST(CliSteadyTwoPointFlexible, AYGridWritesTheSteadyCsv) {
  const auto dir = test::temp_dir("steady_two_point_flexible");
  const auto file = dir / "tp.csv";
  const auto r = run_cli("steady " + kCase + kFlexible + " --two-point right --y-grid -0.0095:-0.0085:3 --out '" +
                         file.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // comment
  std::getline(in, line);  // header
  int rows = 0;
  double last_Q = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 17u) << line;
    EXPECT_NEAR(v[1], -0.0095 + 0.0005 * rows, 1e-12);  // y as given
    EXPECT_EQ(v[3], 1.0) << line;
    EXPECT_LT(v[6], 0.0);                                 // the required Q pushes towards the right flange
    if (rows > 0) {
      EXPECT_GT(v[6], last_Q) << line;  // less rail deflection, less force
    }
    last_Q = v[6];
    EXPECT_GT(v[10], 0.0);  // N_second: the right tread
    EXPECT_EQ(v[16], 1.0);  // flange_right
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  std::filesystem::remove_all(dir);
}

struct BadSteady {
  std::string args, must_mention;
};
void PrintTo(const BadSteady& b, std::ostream* os) { *os << "wheelset steady CASE " << b.args; }
class CliSteadyBadInput : public ::testing::TestWithParam<BadSteady> {};

TEST_P(CliSteadyBadInput, ExitsWithCode2AndSaysWhy) {
  const auto r = run_cli("steady " + kCase + " " + GetParam().args);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    TwoPoint, CliSteadyBadInput,
    ::testing::Values(BadSteady{"--two-point left", "--lateral-force"},
                      BadSteady{"--two-point up --lateral-force 1000", "up"},
                      BadSteady{"--lateral-force 1000", "--two-point"},
                      BadSteady{"--two-point left --lateral-force 1000 --y 0.002", "--y"},
                      BadSteady{"--two-point left --lateral-force-grid 0:1000:3", "--out"},
                      BadSteady{"--two-point left --lateral-force 1000 --set rails.flexible=true "
                                "--set rails.mass=100 --set rails.stiffness=1e8", "output"},
                      BadSteady{"--two-point left --set rails.flexible=true --set rails.mass=100 "
                                "--set rails.stiffness=1e8", "--y"}));

}  // namespace
}  // namespace wheelset
