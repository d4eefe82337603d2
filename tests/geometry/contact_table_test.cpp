// ContactTable: interpolation against direct solves, derivative consistency, CSV round trip, events, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "geometry_fixtures.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/contact_table_file.hpp"

namespace wheelset::test {
namespace {

using geometry::Side;

const geometry::ContactTable& s1002_table() {
  static const geometry::ContactTable t = [] {
    geometry::SearchOptions o;
    o.y_min = -0.012;
    o.y_max = 0.012;
    return geometry::build_contact_table(geometry::WheelsetTrack(s1002_on_uic60()), o);
  }();
  return t;
}

TEST(ContactTable, InterpolationMatchesDirectSolvesBetweenGridPoints) {
  const geometry::WheelsetTrack t(s1002_on_uic60());
  const auto& table = s1002_table();
  for (double y : {-0.0103217, -0.0031234, 0.0012345, 0.0029876, 0.0091234}) {
    const auto direct = geometry::solve_contact(t, y);
    const auto s = table.at(y);
    EXPECT_NEAR(s.z, direct.z, 1e-9) << y;
    EXPECT_NEAR(s.phi, direct.phi, 2e-9) << y;
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s.wheel[i].contact[0].r, direct.wheel[i].contact[0].r, 1e-7) << y;
      EXPECT_NEAR(s.wheel[i].contact[0].delta, direct.wheel[i].contact[0].delta, 2e-4) << y;
    }
  }
}

TEST(ContactTable, HeightAndRollDerivativesAgreeWithFiniteDifferencesOfTheConstraint) {
  // docs/model.md §12.4, E3: check z'' and phi'' (feeding m z'' ydot^2, I_x phi'' ydot^2) against differences of z(y).
  const geometry::WheelsetTrack t(s1002_on_uic60());
  const auto& table = s1002_table();
  const double h = 2e-5;
  for (double y : {-0.0022, 0.0031, 0.0085}) {
    const double zm = geometry::solve_contact(t, y - h).z, z0 = geometry::solve_contact(t, y).z,
                 zp = geometry::solve_contact(t, y + h).z;
    const double pm = geometry::solve_contact(t, y - h).phi, p0 = geometry::solve_contact(t, y).phi,
                 pp = geometry::solve_contact(t, y + h).phi;
    const auto s = table.at(y);
    EXPECT_NEAR(s.z_y, (zp - zm) / (2 * h), 1e-6 + 1e-4 * std::abs(s.z_y)) << y;
    EXPECT_NEAR(s.z_yy, (zp - 2 * z0 + zm) / (h * h), 2e-3 * std::abs(s.z_yy) + 0.02) << y;
    EXPECT_NEAR(s.phi_y, (pp - pm) / (2 * h), 1e-6 + 1e-4 * std::abs(s.phi_y)) << y;
    EXPECT_NEAR(s.phi_yy, (pp - 2 * p0 + pm) / (h * h), 2e-3 * std::abs(s.phi_yy) + 0.02) << y;
  }
}

TEST(ContactTable, JumpIsATwoPointContactWithBothContactsTouching) {
  const auto& table = s1002_table();
  const auto& ev = table.events().side[0];
  ASSERT_FALSE(ev.jump_y.empty());
  for (double yj : ev.jump_y) {
    const auto s = table.at(yj);
    ASSERT_EQ(s.wheel[0].count, 2) << yj;
    EXPECT_LE(s.wheel[0].contact[1].gap, 1e-9) << yj;
    EXPECT_TRUE(s.wheel[0].two_point(table.info().two_point_tolerance));
    // The two contacts are far apart on the wheel.
    EXPECT_GT(std::abs(s.wheel[0].contact[0].wheel_local - s.wheel[0].contact[1].wheel_local), 1e-3);
  }
  // Height and roll are continuous across a jump (the two branches meet at the two-point contact), their slopes
  // are not.
  const auto& br = table.branches();
  for (std::size_t b = 1; b < br.size(); ++b) {
    const auto& a = br[b - 1].back();
    const auto& c = br[b].front();
    EXPECT_DOUBLE_EQ(a.y, c.y);
    EXPECT_NEAR(a.z.f, c.z.f, 1e-12);
    EXPECT_NEAR(a.phi.f, c.phi.f, 1e-12);
    EXPECT_GT(std::abs(a.z.d1 - c.z.d1) + std::abs(a.phi.d1 - c.phi.d1), 1e-4);
  }
}

TEST(ContactTable, FlangeEventsAreConsistentWithTheSamples) {
  const auto& table = s1002_table();
  for (Side s : {Side::left, Side::right}) {
    const auto& ev = table.events().side[geometry::index(s)];
    ASSERT_TRUE(std::isfinite(ev.flange_onset_y));
    const double sg = geometry::side_sign(s);
    EXPECT_GT(sg * ev.flange_onset_y, 0.0);
    const auto before = table.at(ev.flange_onset_y - sg * 1e-6), after = table.at(ev.flange_onset_y + sg * 1e-6);
    EXPECT_LT(before.wheel[geometry::index(s)].contact[0].delta, table.info().flange_angle_threshold);
    EXPECT_GE(after.wheel[geometry::index(s)].contact[0].delta, table.info().flange_angle_threshold);
    EXPECT_EQ(after.wheel[geometry::index(s)].contact[0].zone, geometry::Zone::flange);
    const auto at_max = table.at(ev.max_contact_angle_y);
    EXPECT_NEAR(at_max.wheel[geometry::index(s)].contact[0].delta, ev.max_contact_angle, 2e-4);
  }
}

TEST(ContactTable, CsvRoundTripReproducesTheTable) {
  const auto& table = s1002_table();
  const auto dir = temp_dir("contact_table_csv");
  const auto path = dir / "table.csv";
  io::write_contact_table(table, path);
  const auto back = io::read_contact_table(path);
  EXPECT_EQ(back.branch_count(), table.branch_count());
  EXPECT_EQ(back.size(), table.size());
  for (double y : {-0.0111, -0.0049, 0.0002, 0.0048481, 0.0077}) {
    const auto a = table.at(y), b = back.at(y);
    EXPECT_NEAR(a.z, b.z, 1e-12);
    EXPECT_NEAR(a.z_yy, b.z_yy, 1e-8 * (1 + std::abs(a.z_yy)));
    EXPECT_NEAR(a.phi_y, b.phi_y, 1e-9 * (1 + std::abs(a.phi_y)));
    EXPECT_NEAR(a.z_psipsi, b.z_psipsi, 1e-9);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(a.wheel[i].contact[0].r, b.wheel[i].contact[0].r, 1e-11);
      EXPECT_NEAR(a.wheel[i].contact[0].B, b.wheel[i].contact[0].B, 1e-7 * (1 + std::abs(a.wheel[i].contact[0].B)));
      EXPECT_EQ(a.wheel[i].count, b.wheel[i].count);
    }
  }
  EXPECT_NEAR(back.events().side[0].flange_onset_y, table.events().side[0].flange_onset_y, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(ContactTable, MinimalCsvFromElsewhereIsAccepted) {
  // A table computed elsewhere: only the required columns; derivatives are fitted.
  const auto dir = temp_dir("contact_table_min");
  const auto path = dir / "min.csv";
  {
    std::ofstream out(path);
    out << "# a cone on knife edges, linear\ny,z,phi,r_L,r_R,delta_L,delta_R,a_L,a_R\n";
    for (int k = -10; k <= 10; ++k) {
      const double y = k * 1e-3;
      out << y << "," << 0.07 * y * y << "," << 0.0688 * y << "," << 0.46 + 0.05 * y << "," << 0.46 - 0.05 * y
          << ",0.05,0.05," << 0.75 - y << "," << 0.75 + y << "\n";
    }
  }
  const auto t = io::read_contact_table(path);
  EXPECT_NEAR(t.at(0.0031).z_yy, 0.14, 1e-9);
  EXPECT_NEAR(t.at(0.0031).phi_y, 0.0688, 1e-9);
  EXPECT_NEAR(t.delta_r(0.004), 0.0004, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(ContactTable, BadCsvNamesFileLineAndColumn) {
  const auto dir = temp_dir("contact_table_bad");
  const auto path = dir / "bad.csv";
  {
    std::ofstream out(path);
    out << "y,z,phi,r_L,r_R,delta_L,delta_R,a_L\n0,0,0,0.46,0.46,0.05,0.05,0.75\n";
  }
  try {
    (void)io::read_contact_table(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a_R"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << "y,z,phi,r_L,r_R,delta_L,delta_R,a_L,a_R\n0,0,0,0.46,0.46,0.05,0.05,0.75,0.75\n0.001,x,0,0.46,0.46,0.05,"
           "0.05,0.75,0.75\n";
  }
  try {
    (void)io::read_contact_table(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'z'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ContactTable, ConstraintAtGivesAtsNumbersBitForBit) {
  // The dynamics' lean query against the full one, across the table (its jumps and both ends included), yawed and
  // beyond the ends.
  const auto& table = s1002_table();
  std::vector<double> ys;
  for (double y = table.y_min() - 1e-3; y <= table.y_max() + 1e-3; y += 7.3e-6) ys.push_back(y);
  for (double b : table.branch_boundaries()) ys.insert(ys.end(), {b, std::nextafter(b, -1.0), std::nextafter(b, 1.0)});
  for (double y : ys)
    for (double psi : {0.0, 4e-3, -9e-3}) {
      const geometry::TableSample s = table.at(y, psi);
      geometry::ConstraintSample c;
      table.constraint_at(y, psi, c);
      const double full[] = {s.y, s.psi, s.z, s.z_y, s.z_yy, s.z_psi, s.z_psipsi, s.z_ypsi,
                             s.phi, s.phi_y, s.phi_yy, s.phi_psi, s.phi_psipsi, s.phi_ypsi};
      const double lean[] = {c.y, c.psi, c.z, c.z_y, c.z_yy, c.z_psi, c.z_psipsi, c.z_ypsi,
                             c.phi, c.phi_y, c.phi_yy, c.phi_psi, c.phi_psipsi, c.phi_ypsi};
      for (int j = 0; j < 14; ++j) ASSERT_EQ(full[j], lean[j]) << "y " << y << " psi " << psi << " field " << j;
      for (int i = 0; i < 2; ++i) {
        const geometry::ContactPoint& a = s.wheel[i].contact[0];
        const geometry::ActiveContact& b = c.wheel[i];
        const double fa[] = {a.r, a.dr_dy, a.delta, a.ddelta_dy, a.a, a.da_dy, a.A, a.B};
        const double fb[] = {b.r, b.dr_dy, b.delta, b.ddelta_dy, b.a, b.da_dy, b.A, b.B};
        for (int j = 0; j < 8; ++j) ASSERT_EQ(fa[j], fb[j]) << "y " << y << " wheel " << i << " field " << j;
        ASSERT_EQ(a.zone, c.zone[i]) << y;
      }
    }
}

TEST(ContactTable, QueryOutsideTheTableIsClampedAndFlagged) {
  const auto& table = s1002_table();
  const auto s = table.at(table.y_max() + 0.01);
  EXPECT_FALSE(s.in_range);
  EXPECT_NEAR(s.z, table.at(table.y_max()).z, 1e-15);
  EXPECT_TRUE(table.at(0.001).in_range);
}

TEST(ImpossibleSetUps, GaugeTooNarrowIsAClearError) {
  auto in = s1002_on_uic60();
  in.placement.gauge = 1.400;  // the flanges cannot fit between the rails
  try {
    (void)geometry::build_contact_table(geometry::WheelsetTrack(in));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gauge"), std::string::npos) << e.what();
  }
}

TEST(ImpossibleSetUps, ProfilesThatNeverTouchAreAClearError) {
  auto in = cone_on_knife_edges(0.05);
  in.placement.origin_y = 1.2;  // knife edges far outside the wheels
  try {
    (void)geometry::build_contact_table(geometry::WheelsetTrack(in));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never touch"), std::string::npos) << e.what();
  }
}

TEST(ImpossibleSetUps, RailWithoutGaugeFaceAtTheGaugeDepth) {
  auto in = s1002_on_uic60();
  in.rail[0] = profile::circular_rail(0.3, 0.03);  // only 1.5 mm deep
  try {
    (void)geometry::WheelsetTrack(in);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gauge"), std::string::npos) << e.what();
  }
}

TEST(ImpossibleSetUps, BadSearchOptionsAreRejected) {
  const geometry::WheelsetTrack t(cone_on_knife_edges(0.05));
  geometry::SearchOptions o;
  o.step = 0;
  EXPECT_THROW((void)geometry::build_contact_table(t, o), InputError);
  o = {};
  o.y_min = 0.001;
  EXPECT_THROW((void)geometry::build_contact_table(t, o), InputError);
}

}  // namespace
}  // namespace wheelset::test
