// `wheelset geometry`: outputs, the JSON summary keys, case files, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>

#include "test_util.hpp"

namespace wheelset::test {
namespace {

TEST(CliGeometry, WritesTheTableAndASummaryWithTheFlangeEvents) {
  const auto dir = temp_dir("cli_geometry");
  const auto r = run_cli("geometry --wheel cone-1in20 --rail knife-edge --rail-origin-y 0.75 --flange-back-spacing 1.36 "
                         "--inclination none --y-range 0.045 --step 1e-4 --no-yaw --json --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"flange_contact_y", "max_contact_angle", "max_contact_angle_y"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    ASSERT_TRUE(j[k]["left"].is_number() && j[k]["right"].is_number()) << k;
  }
  EXPECT_GT(j["flange_contact_y"]["left"].get<double>(), 0.0);
  EXPECT_LT(j["flange_contact_y"]["right"].get<double>(), 0.0);
  EXPECT_NEAR(j["max_contact_angle"]["left"].get<double>(), 70 * std::numbers::pi / 180, 1e-6);  // the cone's 70 deg flank
  // The table ends where the knife edge reaches the flange crown (the climb limit), inside the requested +-45 mm.
  EXPECT_LT(j["table_y_max"].get<double>(), 0.045);
  EXPECT_NEAR(j["table_y_max"].get<double>(), j["climb_limit_y"]["left"].get<double>(), 1e-12);
  EXPECT_NEAR(j["table_y_min"].get<double>(), j["climb_limit_y"]["right"].get<double>(), 1e-12);
  EXPECT_NEAR(j["equivalent_conicity"][3]["en15302"].get<double>(), 0.05, 1e-4);  // a 1:20 cone
  for (const char* f : {"contact_table.csv", "conicity.csv", "profiles.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
}

TEST(CliGeometry, TheEn15302ReferenceWheelsAreBuiltIn) {
  // They were unreachable (the name test expected 11 characters, "en15302-b" has 9).
  const auto dir = temp_dir("cli_geometry_en15302");
  for (const char* w : {"en15302-a", "en15302-b", "en15302-h", "en15302-i"}) {
    const auto r = run_cli(std::string("geometry --wheel ") + w + " --rail en15302-a --y-range 0.005 --step 5e-4 "
                           "--no-yaw --json --out '" + dir.string() + "'");
    EXPECT_EQ(r.code, 0) << w << ": " << r.err;
  }
  std::filesystem::remove_all(dir);
}

TEST(CliGeometry, FlangeClearanceSetsTheSpacing) {
  const auto dir = temp_dir("cli_geometry_clear");
  const auto r = run_cli("geometry --wheel cone-1in20 --rail knife-edge --rail-origin-y 0.75 --inclination none "
                         "--flange-clearance 0.008 --y-range 0.012 --no-yaw --json --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["flange_contact_y"]["left"].get<double>(), 0.008, 1e-7);
  EXPECT_NEAR(j["flange_contact_y"]["right"].get<double>(), -0.008, 1e-7);
  EXPECT_GT(j["flange_back_spacing"].get<double>(), 1.3);
  std::filesystem::remove_all(dir);
}

TEST(CliGeometry, CaseFileGeometrySectionIsUsed) {
  const auto dir = temp_dir("cli_geometry_case");
  const auto c = dir / "case.toml";
  std::ofstream(c) << "[geometry]\nwheel = \"cone-1in40\"\nrail = \"136re\"\nr0 = 0.46\nflange_back_spacing = 1.3462\n"
                      "gauge = 1.4351\ngauge_depth = 0.015875\ny_range = 0.01\n";
  const auto r = run_cli("geometry --case '" + c.string() + "' --no-yaw --json --out '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["flange_back_spacing"].get<double>(), 1.3462, 1e-12);
  EXPECT_NEAR(j["table_y_max"].get<double>(), 0.01, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(CliGeometry, BadProfileFileExitsWithCode2AndNamesTheLine) {
  const auto dir = temp_dir("cli_geometry_bad");
  const auto p = dir / "bad.txt";
  {
    std::ofstream out(p);
    out << "#@ kind = wheel\n";
    for (int k = 0; k < 20; ++k) out << -70 + 6 * k << " " << (k == 9 ? "x" : "0") << "\n";
  }
  const auto r = run_cli("geometry --wheel '" + p.string() + "' --out '" + dir.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.txt:11"), std::string::npos) << r.err;
  const auto r2 = run_cli("geometry --gauge 1.38 --out '" + dir.string() + "'");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("gauge"), std::string::npos) << r2.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wheelset::test
