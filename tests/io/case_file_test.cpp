// Bad case files give clear errors naming the file, line and key (issue 4).
#include "wheelset/io/case_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_util.hpp"
#include "wheelset/core/error.hpp"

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

TEST(CaseFile, AnImpulseFreeJumpNeedsSingleContact) {
  const std::string m = error_of(kGood, {"contact.two_point=true", "contact.jump_impact=false"});
  EXPECT_NE(m.find("contact.jump_impact"), std::string::npos) << m;
  EXPECT_NE(m.find("two_point = false"), std::string::npos) << m;
  EXPECT_EQ(error_of(kGood, {"contact.two_point=false", "contact.jump_impact=false"}), "");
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
