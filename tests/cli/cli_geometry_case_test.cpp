// `wheelset geometry --case`: the [geometry] section is read by the case-file reader the other commands use
// (io/case_geometry.hpp), with the command's own built-in profiles and options on top.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_util.hpp"

namespace wheelset::test {
namespace {

struct CaseRun {
  CliResult r;
  nlohmann::json j;
};

/// Runs `wheelset geometry --case` on a case file with this text (and extra flags), in a fresh directory.
CaseRun geometry_case(const std::string& name, const std::string& text, const std::string& flags = "") {
  const auto dir = temp_dir(name);
  const auto c = dir / "case.toml";
  std::ofstream(c) << text;
  CaseRun out;
  out.r = run_cli("geometry --case '" + c.string() + "' --no-yaw --json --out '" + (dir / "out").string() + "' " + flags);
  if (out.r.code == 0) out.j = nlohmann::json::parse(out.r.out);
  std::filesystem::remove_all(dir);
  return out;
}

const std::string kCone = "[geometry]\nwheel = \"cone-1in40\"\nrail = \"136re\"\nr0 = 0.46\ny_range = 0.01\n";

TEST(CliGeometryCase, DefaultsAndOverridesAreThoseOfTheCaseFileReader) {
  const auto a = geometry_case("cli_geometry_case_defaults", kCone, "--set geometry.r0_right=0.45");
  ASSERT_EQ(a.r.code, 0) << a.r.err;
  EXPECT_DOUBLE_EQ(a.j["flange_back_spacing"].get<double>(), 1.3462);  // docs/cases.md default
  EXPECT_DOUBLE_EQ(a.j["gauge"].get<double>(), 1.4351);
  EXPECT_DOUBLE_EQ(a.j["inclination"].get<double>(), std::atan(1.0 / 40));
  EXPECT_DOUBLE_EQ(a.j["r0"]["left"].get<double>(), 0.46);
  EXPECT_DOUBLE_EQ(a.j["r0"]["right"].get<double>(), 0.45);
  EXPECT_NEAR(a.j["table_y_max"].get<double>(), 0.01, 1e-12);
}

TEST(CliGeometryCase, ErrorsNameFileLineAndKey) {
  auto a = geometry_case("cli_geometry_case_bad", kCone + "gauge = -1.0\n");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("case.toml:6:"), std::string::npos) << a.r.err;
  EXPECT_NE(a.r.err.find("geometry.gauge"), std::string::npos) << a.r.err;
  a = geometry_case("cli_geometry_case_unknown", kCone + "gauge_dept = 0.014\n");  // as in `wheelset run`
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("unknown key 'geometry.gauge_dept'"), std::string::npos) << a.r.err;
  a = geometry_case("cli_geometry_case_wheel", "[geometry]\nwheel = \"no_such_wheel\"\n");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("case.toml:2:"), std::string::npos) << a.r.err;
  EXPECT_NE(a.r.err.find("geometry.wheel"), std::string::npos) << a.r.err;
  EXPECT_NE(a.r.err.find("en15302-a/b/h/i"), std::string::npos) << a.r.err;  // the command's built-ins are listed
  a = geometry_case("cli_geometry_case_both", kCone + "flange_clearance = 0.008\nflange_back_spacing = 1.36\n");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("give either flange_clearance or flange_back_spacing, not both"), std::string::npos)
      << a.r.err;
  a = geometry_case("cli_geometry_case_table", "[geometry]\ntable = \"t.csv\"\n");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("case.toml:2:"), std::string::npos) << a.r.err;
  EXPECT_NE(a.r.err.find("gives a table file"), std::string::npos) << a.r.err;
  a = geometry_case("cli_geometry_case_none", "[simulation]\nspeed = 1.0\n");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("no [geometry] section"), std::string::npos) << a.r.err;
}

TEST(CliGeometryCase, CommandBuiltInsAndPlacementFlagsStillApply) {
  const auto a = geometry_case("cli_geometry_case_knife",
                               "[geometry]\nwheel = \"cone:0.05\"\nrail = \"knife-edge\"\ninclination = 0.0\n"
                               "flange_back_spacing = 1.36\ny_range = 0.045\nstep = 1e-4\n",
                               "--rail-origin-y 0.75");
  ASSERT_EQ(a.r.code, 0) << a.r.err;
  EXPECT_FALSE(a.j.contains("gauge"));  // placed by origin, not by gauge
  EXPECT_NEAR(a.j["equivalent_conicity"][3]["en15302"].get<double>(), 0.05, 1e-4);
}

TEST(CliGeometryCase, CommandLineValuesApplyWhereTheSectionIsSilent) {
  auto a = geometry_case("cli_geometry_case_threshold", kCone, "--flange-angle-threshold 0.6 --flange-clearance 0.008");
  ASSERT_EQ(a.r.code, 0) << a.r.err;
  EXPECT_DOUBLE_EQ(a.j["flange_angle_threshold"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(a.j["flange_clearance_target"].get<double>(), 0.008);
  // Where the section gives the key, the flag would change nothing: refused (issue 16), not silently ignored.
  a = geometry_case("cli_geometry_case_threshold2", kCone + "flange_angle_threshold = 0.7\n",
                    "--flange-angle-threshold 0.6");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("--flange-angle-threshold 0.6: the case file sets geometry.flange_angle_threshold"),
            std::string::npos) << a.r.err;
  // The profile, radius, gauge and inclination flags: the case file describes those (its defaults where silent),
  // so they are refused too, with the --set that would do it.
  a = geometry_case("cli_geometry_case_gauge", kCone, "--gauge 1.5");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("--gauge: with --case the set-up comes from"), std::string::npos) << a.r.err;
  EXPECT_NE(a.r.err.find("--set geometry.gauge=VALUE"), std::string::npos) << a.r.err;
  a = geometry_case("cli_geometry_case_wheel", kCone, "--wheel-left s1002");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("--set geometry.wheel_left=VALUE"), std::string::npos) << a.r.err;
  a = geometry_case("cli_geometry_case_gauge_set", kCone, "--set geometry.gauge=1.44");
  ASSERT_EQ(a.r.code, 0) << a.r.err;
  EXPECT_DOUBLE_EQ(a.j["gauge"].get<double>(), 1.44);
  a = geometry_case("cli_geometry_case_mixed", kCone + "flange_clearance = 0.008\n", "--flange-back-spacing 1.36");
  EXPECT_EQ(a.r.code, 2);
  EXPECT_NE(a.r.err.find("give either --flange-clearance or --flange-back-spacing, not both"), std::string::npos)
      << a.r.err;
}

}  // namespace
}  // namespace wheelset::test
