#include "wheelset/io/toml_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <tuple>

#include "test_util.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::io {
namespace {

std::filesystem::path write_case(const std::string& name, const std::string& text) {
  const auto dir = test::temp_dir("toml");
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlReader, ReadsTypedValuesWithDefaults) {
  const auto p = write_case("ok.toml", "[wheelset]\nmass = 1751\nname = \"free\"\n");
  const toml::table t = parse_toml_file(p);
  Section root(t, "", p.string());
  Section w = *root.table("wheelset");
  EXPECT_DOUBLE_EQ(w.positive("mass", "kg"), 1751.0);  // integers are numbers
  EXPECT_EQ(w.string("name"), "free");
  EXPECT_DOUBLE_EQ(w.number("spin_inertia", "kg m^2", 200.0), 200.0);
  EXPECT_NO_THROW(w.finish());
  EXPECT_NO_THROW(root.finish());
}

TEST(TomlReader, UnknownKeyNamesFileLineColumnAndKey) {
  const auto p = write_case("bad.toml", "[wheelset]\nmass = 1751\nmas = 3\n");
  const toml::table t = parse_toml_file(p);
  Section root(t, "", p.string());
  Section w = *root.table("wheelset");
  w.positive("mass", "kg");
  const std::string m = message_of([&] { w.finish(); });
  EXPECT_NE(m.find("bad.toml:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key 'wheelset.mas'"), std::string::npos) << m;
  EXPECT_NE(m.find("known here: mass"), std::string::npos) << m;
}

TEST(TomlReader, WrongTypeAndOutOfRangeNameValueAndUnit) {
  const auto p = write_case("types.toml", "mass = \"heavy\"\nload = -5.0\n");
  const toml::table t = parse_toml_file(p);
  Section root(t, "", p.string());
  std::string m = message_of([&] { root.positive("mass", "kg"); });
  EXPECT_NE(m.find("types.toml:1:8"), std::string::npos) << m;
  EXPECT_NE(m.find("\"heavy\""), std::string::npos) << m;
  EXPECT_NE(m.find("kg"), std::string::npos) << m;
  m = message_of([&] { root.positive("load", "N"); });
  EXPECT_NE(m.find("key 'load'"), std::string::npos) << m;
  EXPECT_NE(m.find("-5 N: must be > 0"), std::string::npos) << m;
  m = message_of([&] { root.positive("speed", "m/s"); });
  EXPECT_NE(m.find("'speed': is required"), std::string::npos) << m;
}

TEST(TomlReader, SyntaxErrorsNameThePosition) {
  const auto p = write_case("syntax.toml", "[a]\nx = = 3\n");
  const std::string m = message_of([&] { parse_toml_file(p); });
  EXPECT_NE(m.find("syntax.toml:2:"), std::string::npos) << m;
  EXPECT_THROW(parse_toml_file("/nonexistent/case.toml"), IoError);
}

TEST(TomlReader, OverridesSetAnyKeyAndAreNamedInErrors) {
  toml::table t = toml::parse("[simulation]\nspeed = 20.0\n");
  apply_override(t, "simulation.speed=30");
  apply_override(t, "contact.law=polach");
  apply_override(t, "initial.y=-0.004");
  Section root(t, "", "case.toml");
  Section s = *root.table("simulation");
  EXPECT_DOUBLE_EQ(s.number("speed", "m/s"), 30.0);
  EXPECT_EQ(root.table("contact")->string("law"), "polach");
  EXPECT_DOUBLE_EQ(root.table("initial")->number("y", "m"), -0.004);
  apply_override(t, "simulation.sped=3");
  Section s2 = *Section(t, "", "case.toml").table("simulation");
  s2.number("speed", "m/s");
  const std::string m = message_of([&] { s2.finish(); });
  EXPECT_NE(m.find("--set simulation.sped=3"), std::string::npos) << m;
  EXPECT_THROW(apply_override(t, "novalue"), InputError);
  EXPECT_THROW(apply_override(t, "simulation.speed.x=1"), InputError);
}

// Issue 16: a newline smuggled a second assignment, silently dropped; a bare word with a control character escaped
// as toml++'s own exception (the tool's "internal error"; found by fuzz_case, kept in fuzz/regressions/case).
TEST(TomlReader, AnOverrideIsOneValueOnOneLine) {
  toml::table t = toml::parse("[simulation]\nspeed = 20.0\n");
  std::string m = message_of([&] { apply_override(t, "simulation.speed=30\nsimulation.end_time=9"); });
  EXPECT_NE(m.find("--set 'simulation.speed': the value must be on one line"), std::string::npos) << m;
  m = message_of([&] { apply_override(t, std::string("case.title=a\x01b")); });
  EXPECT_NE(m.find("is neither a TOML value nor a bare word"), std::string::npos) << m;
  EXPECT_DOUBLE_EQ(Section(t, "", "case.toml").table("simulation")->number("speed", "m/s"), 20.0);
}

// Session 12: toml++ 3.3 meets undefined behaviour (its whitespace test's __builtin_unreachable) on most characters
// outside ASCII: outside a string, after a backslash, and on some error paths inside a string (found by fuzz_case
// once toml++ was compiled, instrumented, into the library, and by review; kept in fuzz/regressions/case). So
// toml++ reads the text in ASCII: a string's characters as escapes, a literal string as the basic one of the same
// value, a comment's as '?'; where TOML allows none, the text is refused with its position.
TEST(TomlReader, CharactersOutsideAsciiOnlyInStringsAndComments) {
  const std::string u = "\xc7\x9a";  // U+01DA, one of the code points that reached it
  const std::string q3 = "\"\"\"", l3 = "'''", bom = "\xEF\xBB\xBF";
  const auto ok = write_case("unicode_ok.toml", bom + "# " + u + " in a comment\n[case]\ntitle = \"caf" + u + "\" # " +
                                                    u + "\n\"" + u + "\" = 'lit " + u + "'\nm = " + q3 + "\n" + u +
                                                    " \"\" \"\"" + q3 + "\nn = " + l3 + u + l3 + "\nk = 1\n");
  const toml::table t = parse_toml_file(ok);
  EXPECT_EQ(t["case"]["title"].value_or(std::string()), "caf" + u);
  EXPECT_EQ(t["case"][u].value_or(std::string()), "lit " + u);
  EXPECT_EQ(t["case"]["m"].value_or(std::string()), u + " \"\" \"\"");
  EXPECT_EQ(t["case"]["n"].value_or(std::string()), u);
  EXPECT_EQ(t["case"]["k"].value_or(0), 1);
  // Literal strings keep their backslashes and quotes (and a closing run of quotes its first ones); a line-ending
  // backslash trims up to the character after it; an escape stays an escape.
  const auto lit = write_case("unicode_lit.toml", "a = 'x\\y\"" + u + "'\nb = " + l3 + "\n\\\"" + u + "\"''" + l3 +
                                                      "\nc = " + q3 + "caf\\  \n  " + u + q3 + "\nd = \"\\u00e9" + u +
                                                      "\"\n");
  const toml::table tl = parse_toml_file(lit);
  EXPECT_EQ(tl["a"].value_or(std::string()), "x\\y\"" + u);
  EXPECT_EQ(tl["b"].value_or(std::string()), "\\\"" + u + "\"''");
  EXPECT_EQ(tl["c"].value_or(std::string()), "caf" + u);
  EXPECT_EQ(tl["d"].value_or(std::string()), "\xc3\xa9" + u);
  for (const auto& [name, text, where] :
       {std::tuple{"value.toml", "[s]\natol = " + u + "-9\n", ":2:8:"},
        std::tuple{"after.toml", "[s]\nx = \"a\" " + u + "\n", ":2:9:"},
        std::tuple{"key.toml", "[s]\n" + u + " = 1\n", ":2:1:"},
        std::tuple{"escaped.toml", "[s]\nx = \"a\\\"\" " + u + "\n", ":2:11:"},
        std::tuple{"after_backslash.toml", "[s]\nx = " + q3 + "\\" + u + q3 + "\n", ":2:9:"},
        std::tuple{"one_line_backslash.toml", "[s]\nx =1=\"\\" + u + "\"\n", ":2:8:"},
        std::tuple{"not_utf8.toml", std::string("[s]\nx = \"a\xff\"\n"), ":2:7:"},
        std::tuple{"comment_not_utf8.toml", std::string("[s]\nx = 1 # \xc3(\n"), ":2:9:"}}) {
    const auto p = write_case(name, text);
    const std::string m = message_of([&] { parse_toml_file(p); });
    EXPECT_NE(m.find(std::string(name) + where + " a byte outside ASCII"), std::string::npos) << m;
  }
  toml::table o;
  apply_override(o, "case.title=caf" + u);  // a bare word: a string
  EXPECT_EQ(o["case"]["title"].value_or(std::string()), "caf" + u);
  apply_override(o, "case.title='" + u + "\\'");
  EXPECT_EQ(o["case"]["title"].value_or(std::string()), u + "\\");
  const std::string m = message_of([&] { apply_override(o, "case.title=a\"" + u); });
  EXPECT_NE(m.find("is neither a TOML value nor a bare word"), std::string::npos) << m;
}

}  // namespace
}  // namespace wheelset::io
