// Profiles: parametric shapes against their defining dimensions, file readers, checks of bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "test_util.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/io/profile_file.hpp"

namespace wheelset::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kInch = 0.0254;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(S1002, ParametricCurveMatchesThePublishedFormula) {
  const auto w = profile::s1002_wheel();
  for (double S = -69.5; S <= 60.0; S += 0.37) {
    // z = -F/1000; section C carries the documented continuity correction (<= 1.2e-4 mm).
    EXPECT_NEAR(-w.curve().eval(S * 1e-3).f * 1e3, profile::s1002_formula_mm(S), 1.3e-4) << "S = " << S;
  }
  EXPECT_NEAR(w.curve().eval(0).f, 0.0, 1e-12);
}

TEST(S1002, FileReadAsItIsMatchesTheParametricCurve) {
  // The shipped file (evaluated every 0.1 mm from the formula, z down, flange at -y) read with its header.
  const auto f = io::read_profile(data_path("profiles/wheel_S1002.txt"));
  const auto w = profile::s1002_wheel();
  EXPECT_EQ(f.kind(), profile::ProfileKind::wheel);
  EXPECT_NEAR(f.flange_back(), -0.070, 1e-12);
  for (double t = -0.0690; t <= 0.0595; t += 0.00013)
    // A cubic spline through points 0.1 mm apart misses the curvature jumps of the definition (arc R13 / line / arc
    // R20 within 1.3 mm near S = -39) by up to ~0.5 um there; elsewhere by < 0.01 um.
    EXPECT_NEAR(f.curve().eval(t).f, w.curve().eval(t).f, 1e-6) << "t = " << t;
}

TEST(S1002, DefiningDimensionsAreReproduced) {
  const auto w = profile::s1002_wheel();
  const auto f = profile::wheel_features(w);
  EXPECT_NEAR(f.flange_height, 0.028, 1e-9);       // flange height 28 mm
  EXPECT_NEAR(f.flange_tip_t, -0.055, 1e-6);       // crown at S = -55
  EXPECT_NEAR(f.max_flange_angle, 70 * kDeg, 2e-4);  // 70 degrees
  EXPECT_NEAR(profile::flange_thickness(w, 0.010), 0.0325, 1e-6);  // 32.5 mm at 10 mm
}

TEST(Aar1in20, ReconstructionHasItsDefiningDimensions) {
  const auto d = profile::aar_1in20_dims();
  const auto w = profile::aar_1in20_wheel(d);
  const auto& c = w.curve();
  EXPECT_NEAR(c.eval(0.010).d1, 0.05, 1e-12);   // 1:20 tread
  EXPECT_NEAR(c.eval(-0.005).d1, 0.05, 1e-12);
  const auto f = profile::wheel_features(w);
  EXPECT_NEAR(f.max_flange_angle, 70 * kDeg, 1e-9);
  EXPECT_NEAR(f.flange_height, 1.0 * kInch, 1e-9);
  EXPECT_NEAR(profile::flange_thickness(w, 0.375 * kInch), 1.3125 * kInch, 1e-9);
  // The throat is a single 0.75 in radius: the wheel curvature (convex > 0) is -1/R there.
  bool throat_found = false;
  for (double t = f.max_flange_angle_t; t < 0; t += 1e-4)
    if (std::abs(w.curvature(t) + 1 / (0.75 * kInch)) < 1e-6) throat_found = true;
  EXPECT_TRUE(throat_found);
  EXPECT_NEAR(w.flange_back(), -2.75 * kInch, 1e-12);
  EXPECT_FALSE(w.notes().empty());  // says which dimensions are approximate
}

TEST(AremaRails, HeadsHaveTheirWidthAndRadii) {
  for (const auto& [p, width] : {std::pair{profile::arema_136re_rail(), 2.9375 * kInch},
                                 std::pair{profile::arema_132re_rail(), 3.0 * kInch}}) {
    const auto& c = p.curve();
    EXPECT_NEAR(c.eval(0).f, 0.0, 1e-12);
    EXPECT_NEAR(p.curvature(0.0), 1 / (10 * kInch), 1e-9);            // crown 10 in
    EXPECT_NEAR(p.curvature(0.5 * kInch + 0.001), 1 / (1.25 * kInch), 1e-9) << p.name();  // intermediate
    // Width over the head sides where the steep sides start (the corner arc ends at the side angle).
    double side_t = 0;
    for (double t = 0; t > c.t_min(); t -= 1e-5)
      if (std::abs(p.curvature(t)) < 1e-9 && std::abs(c.eval(t).d1) > 10) {
        side_t = t;
        break;
      }
    EXPECT_NEAR(-2 * side_t, width, 2e-5) << p.name();
    // Gauge corner 7/16 in radius somewhere on the gauge side.
    bool corner = false;
    for (double t = side_t; t < 0; t += 1e-5)
      if (std::abs(p.curvature(t) - 1 / (0.4375 * kInch)) < 1e-6) corner = true;
    EXPECT_TRUE(corner) << p.name();
  }
}

TEST(TestShapes, ConeKnifeEdgeAndCirclesHaveTheirGeometry) {
  const auto cone = profile::cone_wheel(0.0333);
  EXPECT_NEAR(cone.curve().eval(0.02).d1, 0.0333, 1e-12);
  EXPECT_NEAR(profile::wheel_features(cone).max_flange_angle, 70 * kDeg, 1e-9);
  EXPECT_NEAR(profile::flange_thickness(cone, 0.010), 0.0325, 1e-9);
  const auto knife = profile::knife_edge_rail(1e-5);
  EXPECT_NEAR(knife.curvature(0.0), 1e5, 1e-3);
  const auto rail = profile::circular_rail(0.3, 0.035);
  EXPECT_NEAR(rail.curvature(0.01), 1 / 0.3, 1e-9);
  const auto wheel = profile::circular_wheel(0.35, 0.04);
  EXPECT_NEAR(std::atan(wheel.curve().eval(0).d1), 0.04, 1e-12);
  EXPECT_NEAR(wheel.curvature(0.0), -1 / 0.35, 1e-9);  // laterally concave
  EXPECT_THROW((void)profile::cone_wheel(-0.01), InputError);
}

TEST(Curve, RotationKeepsArcsExact) {
  const auto rail = profile::circular_rail(0.3, 0.035);
  const auto r = rail.curve().rotated(std::atan(1.0 / 40));
  // A rotated circle is the same circle: the highest point moves to t = R sin(a) on the field side.
  const double tt = r.argmax(r.t_min(), r.t_max());
  EXPECT_NEAR(tt, 0.3 * std::sin(std::atan(1.0 / 40)), 2e-8);  // a flat maximum is located to ~sqrt(eps R)
  const auto e = r.eval(0.01);
  EXPECT_NEAR(e.d2 / std::pow(1 + e.d1 * e.d1, 1.5), -1 / 0.3, 1e-9);
}

TEST(Readers, ReadsTheSharedDataFilesWithOptions) {
  // Files without a header (point files from other sources) are read with options; here a temporary file.
  const auto dir = temp_dir("profile_opts");
  const auto path = dir / "rail.txt";
  {
    std::ofstream out(path);
    out << "# a circular rail head in mm, z down, gauge side +y\n";
    for (int k = -30; k <= 30; ++k) {
      const double y = k;  // mm
      out << y << " " << 300.0 - std::sqrt(300.0 * 300.0 - y * y) << "\n";
    }
  }
  io::ProfileReadOptions o;
  o.kind = profile::ProfileKind::rail;
  o.z_up = false;
  o.inside = +1;
  const auto p = io::read_profile(path, o);
  EXPECT_NEAR(p.curve().eval(0).f, 0.0, 1e-9);
  EXPECT_NEAR(p.curvature(0.0), 1 / 0.3, 2e-3);
  EXPECT_NEAR(p.curve().t_min(), -0.030, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(Readers, SimpackWheelFileGivesTheSameProfileAsTheTextFile) {
  const auto dir = temp_dir("profile_prw");
  const auto path = dir / "s1002.prw";
  {
    // SIMPACK point list in mm with mirror.y = 1 (as the Manchester benchmark file): y_file = -S, z = F (down).
    std::ofstream out(path);
    out << "header.begin\n  version = 1\n  type = 1 ! wheel\nheader.end\nspline.begin\n  units.len.f = 1000.\n"
           "  mirror.y = 1\n  mirror.z = 0\n  point.begin\n";
    for (double S = 60; S >= -69.9; S -= 0.2) out << -S << " " << profile::s1002_formula_mm(S) << "\n";
    out << "  point.end\nspline.end\n";
  }
  io::ProfileReadOptions o;
  o.flange_back = -70;  // not stored in SIMPACK files (file units, after mirroring)
  const auto p = io::read_profile(path, o);
  const auto w = profile::s1002_wheel();
  EXPECT_EQ(p.kind(), profile::ProfileKind::wheel);
  // Points 0.2 mm apart: the spline error at the curvature jumps grows as h^2 (4 x the 0.1 mm case).
  for (double t = -0.065; t <= 0.059; t += 0.0011) EXPECT_NEAR(p.curve().eval(t).f, w.curve().eval(t).f, 4e-6) << t;
  std::filesystem::remove_all(dir);
}

TEST(Readers, MiniProfNeedsAnExplicitOrientation) {
  const auto dir = temp_dir("profile_ban");
  const auto path = dir / "rail.ban";
  {
    std::ofstream out(path);
    out << "Filename=rail.ban\nXYPoints=61\nColumnDef=X,Y\n\n";
    for (int k = -30; k <= 30; ++k) out << (k == 0 ? "\"" : " ") << -k << "\t" << 300.0 - std::sqrt(90000.0 - k * k) << "\n";
  }
  EXPECT_NE(error_of([&] { (void)io::read_profile(path); }).find("MiniProf"), std::string::npos);
  io::ProfileReadOptions o;
  o.z_up = false;
  o.inside = +1;
  const auto p = io::read_profile(path, o);
  EXPECT_EQ(p.kind(), profile::ProfileKind::rail);
  EXPECT_NEAR(p.curvature(0.0), 1 / 0.3, 2e-3);
  std::filesystem::remove_all(dir);
}

TEST(Readers, WrittenProfileReadsBack) {
  const auto dir = temp_dir("profile_write");
  const auto w = profile::aar_1in20_wheel();
  io::write_profile(dir / "aar.txt", w, {"AAR 1:20 reconstruction", "licence: MIT"}, 5e-5);
  const auto back = io::read_profile(dir / "aar.txt");
  EXPECT_EQ(back.kind(), profile::ProfileKind::wheel);
  EXPECT_NEAR(back.flange_back(), w.flange_back(), 1e-9);
  for (double t = -0.065; t < 0.07; t += 0.0007) EXPECT_NEAR(back.curve().eval(t).f, w.curve().eval(t).f, 2e-6) << t;
  std::filesystem::remove_all(dir);
}

class BadProfileFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = temp_dir("bad_profiles"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  static std::string rail_points(int n = 20) {
    std::string s = "#@ kind = rail\n";
    for (int k = 0; k < n; ++k) s += std::to_string(-30 + 60.0 * k / (n - 1)) + " 0\n";
    return s;
  }
  std::filesystem::path dir_;
};

TEST_F(BadProfileFile, TooFewPoints) {
  const auto p = write("few.txt", rail_points(5));
  const auto e = error_of([&] { (void)io::read_profile(p); });
  EXPECT_NE(e.find("few.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 10 points"), std::string::npos) << e;
}

TEST_F(BadProfileFile, NonNumericLineNamesFileAndLine) {
  const auto p = write("text.txt", rail_points() + "12 abc\n");
  const auto e = error_of([&] { (void)io::read_profile(p); });
  EXPECT_NE(e.find("text.txt:22"), std::string::npos) << e;
  EXPECT_NE(e.find("12 abc"), std::string::npos) << e;
}

TEST_F(BadProfileFile, DuplicatePoint) {
  std::string s = rail_points();
  s += "30 0\n";  // same as the last point
  const auto e = error_of([&] { (void)io::read_profile(write("dup.txt", s)); });
  EXPECT_NE(e.find("dup.txt:22"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
}

TEST_F(BadProfileFile, PointsOutOfOrder) {
  std::string s = "#@ kind = rail\n";
  for (int k = 0; k < 20; ++k) s += std::to_string(k == 7 ? 100.0 : -30 + 3.0 * k) + " 0\n";  // a stray point
  const auto e = error_of([&] { (void)io::read_profile(write("order.txt", s)); });
  EXPECT_NE(e.find("order.txt:"), std::string::npos) << e;
  EXPECT_NE(e.find("not in order"), std::string::npos) << e;
}

TEST_F(BadProfileFile, SelfIntersection) {
  // A zig-zag whose last segments cross the first ones.
  std::string s = "#@ kind = rail\n";
  const double pts[][2] = {{0, 0}, {10, 0}, {20, 0}, {30, 0}, {40, 0}, {50, 0}, {50, 10}, {25, 10}, {25, -10},
                           {15, -10}, {5, -10}};
  for (const auto& q : pts) s += std::to_string(q[0]) + " " + std::to_string(q[1]) + "\n";
  const auto e = error_of([&] { (void)io::read_profile(write("cross.txt", s)); });
  EXPECT_NE(e.find("intersects itself"), std::string::npos) << e;
  EXPECT_NE(e.find("cross.txt:"), std::string::npos) << e;
}

TEST_F(BadProfileFile, WrongUnitsAreCaughtByTheWidth) {
  std::string s = "#@ kind = rail\n#@ units = mm\n";
  for (int k = 0; k < 20; ++k) s += std::to_string(-0.03 + 0.06 * k / 19) + " 0\n";  // metres written as mm
  const auto e = error_of([&] { (void)io::read_profile(write("units.txt", s)); });
  EXPECT_NE(e.find("wide"), std::string::npos) << e;
  EXPECT_NE(e.find("units"), std::string::npos) << e;
}

TEST_F(BadProfileFile, WheelWithoutFlange) {
  std::string s = "#@ kind = wheel\n#@ flange_back = -70\n#@ taping_line = 0\n";
  for (int k = 0; k <= 26; ++k) s += std::to_string(-70 + 5.0 * k) + " " + std::to_string(0.05 * (-70 + 5.0 * k)) + "\n";
  const auto e = error_of([&] { (void)io::read_profile(write("noflange.txt", s)); });
  EXPECT_NE(e.find("noflange.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("no flange"), std::string::npos) << e;
  // ... which is fine when declared flangeless.
  s.insert(0, "#@ flange = none\n");
  EXPECT_NO_THROW((void)io::read_profile(write("cone.txt", s)));
}

TEST_F(BadProfileFile, BadHeaderValueNamesTheKey) {
  const auto e = error_of([&] { (void)io::read_profile(write("hdr.txt", "#@ z = sideways\n" + rail_points())); });
  EXPECT_NE(e.find("hdr.txt:1"), std::string::npos) << e;
  EXPECT_NE(e.find("'z'"), std::string::npos) << e;
}

TEST_F(BadProfileFile, UnknownKindIsAsked) {
  std::string s;
  for (int k = 0; k < 20; ++k) s += std::to_string(-30 + 3.0 * k) + " 0\n";
  const auto e = error_of([&] { (void)io::read_profile(write("kind.txt", s)); });
  EXPECT_NE(e.find("wheel or a rail"), std::string::npos) << e;
}

}  // namespace
}  // namespace wheelset::test
