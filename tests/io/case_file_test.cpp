// Bad case files give clear errors naming the file, line and key (issue 4).
#include "wheelset/io/case_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_util.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/profile/parametric.hpp"

namespace wheelset::io {
namespace {

const char* kGood = R"([wheelset]
mass = 1751.0
[geometry]
wheel = "aar-1in20"
rail = "136re"
r0 = 0.42
flange_back_spacing = 1.3462
[contact]
law = "mvj"
[simulation]
speed = 30.0
end_time = 1.0
)";

std::string error_of(const std::string& text, std::vector<std::string> overrides = {}) {
  const auto dir = test::temp_dir("case");
  const auto p = dir / "case.toml";
  std::ofstream(p) << text;
  try {
    read_case(p, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(CaseFile, NegativeMassNamesFileLineKeyValueAndUnit) {
  const std::string m = error_of(replace(kGood, "mass = 1751.0", "mass = -5.0"));
  EXPECT_NE(m.find("case.toml:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("wheelset.mass"), std::string::npos) << m;
  EXPECT_NE(m.find("-5 kg"), std::string::npos) << m;
}

TEST(CaseFile, UnknownCreepLawListsTheKnownOnes) {
  const std::string m = error_of(replace(kGood, "law = \"mvj\"", "law = \"magic\""));
  EXPECT_NE(m.find("contact.law"), std::string::npos) << m;
  EXPECT_NE(m.find("magic"), std::string::npos) << m;
  EXPECT_NE(m.find("mvj"), std::string::npos) << m;
}

TEST(CaseFile, MissingGeometryFileIsNamed) {
  const std::string m = error_of(replace(kGood, "wheel = \"aar-1in20\"", "wheel = \"no_such_wheel.txt\""));
  EXPECT_NE(m.find("geometry.wheel"), std::string::npos) << m;
  EXPECT_NE(m.find("no_such_wheel.txt"), std::string::npos) << m;
}

TEST(CaseFile, UnknownKeyAndWrongTypeAreErrors) {
  std::string m = error_of(replace(kGood, "mass = 1751.0", "mass = 1751.0\nmasss = 3"));
  EXPECT_NE(m.find("unknown key 'wheelset.masss'"), std::string::npos) << m;
  m = error_of(replace(kGood, "mass = 1751.0", "mass = \"heavy\""));
  EXPECT_NE(m.find("must be a number in kg"), std::string::npos) << m;
}

// Issue 16: a count beyond int became another number (9999999999 -> 1410065407 iterations); a sample count beyond
// memory ended in std::bad_alloc after the table build.
TEST(CaseFile, CountsAreCheckedAgainstTheirRangeBeforeUse) {
  std::string m = error_of(kGood, {"contact.max_iterations=9999999999"});
  EXPECT_NE(m.find("contact.max_iterations': = 9999999999: must be between 1 and 10000"), std::string::npos) << m;
  m = error_of(kGood, {"simulation.output_interval=1e-12"});
  EXPECT_NE(m.find("simulation.output_interval': = 1e-12 s with end_time = 1 s gives 1e+12 samples, more than "
                   "max_samples = 1000000"), std::string::npos) << m;
  EXPECT_EQ(error_of(kGood, {"simulation.output_interval=1e-6"}), "");  // exactly 10^6 samples: allowed
  EXPECT_NE(error_of(kGood, {"simulation.output_interval=1e-7"}).find("more than max_samples"), std::string::npos);
  EXPECT_EQ(error_of(kGood, {"simulation.output_interval=1e-7", "simulation.max_samples=10000000"}), "");
  EXPECT_NE(error_of(kGood, {"simulation.max_samples=0"}).find("must be between 1 and 100000000"), std::string::npos);
}

TEST(CaseFile, AnImpulseFreeJumpNeedsSingleContact) {
  const std::string m = error_of(kGood, {"contact.two_point=true", "contact.jump_impact=false"});
  EXPECT_NE(m.find("contact.jump_impact"), std::string::npos) << m;
  EXPECT_NE(m.find("two_point = false"), std::string::npos) << m;
  EXPECT_EQ(error_of(kGood, {"contact.two_point=false", "contact.jump_impact=false"}), "");
}

TEST(CaseFile, StrikeRestitutionAndHopToleranceAreChecked) {
  std::string m = error_of(kGood, {"contact.restitution=-0.1"});
  EXPECT_NE(m.find("contact.restitution"), std::string::npos) << m;
  m = error_of(kGood, {"contact.restitution=1.5"});
  EXPECT_NE(m.find("contact.restitution"), std::string::npos) << m;
  m = error_of(kGood, {"contact.hop_tolerance=-1e-6"});
  EXPECT_NE(m.find("contact.hop_tolerance"), std::string::npos) << m;
  m = error_of(kGood, {"contact.strike=\"lock\""});  // the lock (a neglect) is gone
  EXPECT_NE(m.find("contact.strike"), std::string::npos) << m;
  EXPECT_EQ(error_of(kGood, {"contact.restitution=0.5", "contact.hop_tolerance=0.0"}), "");
}

TEST(CaseFile, ElasticContactKeysAreChecked) {
  const std::string el = "contact.normal=\"elastic\"";
  std::string m = error_of(kGood, {"contact.normal=\"springy\""});
  EXPECT_NE(m.find("contact.normal"), std::string::npos) << m;
  EXPECT_NE(m.find("elastic"), std::string::npos) << m;
  m = error_of(kGood, {el, "contact.restitution=-0.2"});
  EXPECT_NE(m.find("contact.restitution"), std::string::npos) << m;
  m = error_of(kGood, {el, "contact.restitution=0.0"});
  EXPECT_NE(m.find("contact.restitution"), std::string::npos) << m;
  m = error_of(kGood, {el, "contact.stiffness_scale=inf"});
  EXPECT_NE(m.find("contact.stiffness_scale"), std::string::npos) << m;
  m = error_of(kGood, {el, "contact.stiffness_scale=nan"});
  EXPECT_NE(m.find("contact.stiffness_scale"), std::string::npos) << m;
  m = error_of(kGood, {el, "contact.impact_velocity=-1.0"});
  EXPECT_NE(m.find("contact.impact_velocity"), std::string::npos) << m;
  m = error_of(kGood, {"contact.stiffness_scale=2.0"});  // an elastic key without the elastic contact
  EXPECT_NE(m.find("contact.stiffness_scale"), std::string::npos) << m;
  EXPECT_EQ(error_of(kGood, {el, "contact.restitution=0.8", "contact.stiffness_scale=10.0"}), "");
}

TEST(CaseFile, MissingSpeedIsRequiredAndOverridesApply) {
  const std::string m = error_of(replace(kGood, "speed = 30.0\n", ""));
  EXPECT_NE(m.find("simulation.speed"), std::string::npos) << m;
  EXPECT_NE(m.find("required"), std::string::npos) << m;
  const auto dir = test::temp_dir("case_ok");
  const auto p = dir / "case.toml";
  std::ofstream(p) << kGood;
  const Case c = read_case(p, {"simulation.speed=35", "initial.y=0.004"});
  EXPECT_DOUBLE_EQ(c.model.speed, 35.0);
  EXPECT_DOUBLE_EQ(c.initial.y, 0.004);
  ASSERT_NE(c.geometry, nullptr);
}

}  // namespace
}  // namespace wheelset::io

namespace wheelset::io {
namespace {

TEST(CaseFile, TheReaderDescribesAndBuildCaseBuildsTheGeometry) {
  // read_case_description reads every key (profiles included) but builds no table; build_case builds the one
  // geometry the description gives, with the flange-back spacing solved for the flange clearance.
  const auto dir = test::temp_dir("case_description");
  const auto p = dir / "case.toml";
  std::ofstream(p) << replace(kGood, "flange_back_spacing = 1.3462", "flange_clearance = 0.008");
  const CaseDescription d = read_case_description(p);
  ASSERT_TRUE(d.geometry.flange_clearance.has_value());
  EXPECT_EQ(*d.geometry.flange_clearance, 0.008);
  EXPECT_EQ(d.geometry.wheel_names[0], "aar-1in20");
  EXPECT_EQ(d.geometry.setup.r0[0], 0.42);
  EXPECT_EQ(d.model.speed, 30.0);
  const Case c = build_case(d);
  ASSERT_NE(c.geometry, nullptr);
  // The built table: each wheel's contact jumps to its flange at the 8 mm clearance (the spacing's solve tolerance
  // is far below 1 um).
  const dynamics::GeometryLimits lim = c.geometry->limits();
  EXPECT_NEAR(lim.flange_onset_left, 0.008, 1e-6);
  EXPECT_NEAR(lim.flange_onset_right, -0.008, 1e-6);
  EXPECT_EQ(c.model.speed, d.model.speed);
}

// Cases whose geometry is described alike share one built geometry (a sweep builds the contact table once); any
// difference in what the geometry is built from (a [geometry] key, a profile changed in the description, the
// elastic constants) builds another.
TEST(CaseFile, EqualGeometriesAreBuiltOnce) {
  const std::string paper = WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml";
  const Case a = read_case(paper), b = read_case(paper, {"simulation.speed=12.5", "loads.cg_vertical=50000.0"});
  EXPECT_EQ(a.geometry.get(), b.geometry.get());
  EXPECT_EQ(a.profiles.get(), b.profiles.get());
  EXPECT_NE(read_case(paper, {"geometry.flange_clearance=0.007"}).geometry.get(), a.geometry.get());
  EXPECT_NE(read_case(paper, {"contact.poisson_ratio=0.3"}).geometry.get(), a.geometry.get());
  CaseDescription d = read_case_description(paper);
  profile::FlangedWheelDims dims = profile::aar_1in20_dims();
  dims.tip_radius *= 0.5;
  d.geometry.setup.wheel = {profile::aar_1in20_wheel(dims), profile::aar_1in20_wheel(dims)};
  EXPECT_NE(build_case(std::move(d)).geometry.get(), a.geometry.get());
}

}  // namespace
}  // namespace wheelset::io
