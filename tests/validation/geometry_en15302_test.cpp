// Validation: EN 15302 Annex E benchmark, cases E1-E9 (reference profiles A, B, H, I on rail A; reference
// rolling-radius differences and equivalent conicities with their tolerance bands, Annex F).
//
// Set-up (EN 15302 Annex E as documented in the data headers and the criogenox repositories): rail A is given in track
// position (inclined, its origin under the taping line of a centred wheelset), so it is placed with its origin at
// +-750 mm and no further inclination; flange-back spacing 1360 mm; wheel diameters 920 mm (E5-E8: left 918 mm);
// e = 1500 mm, r0 = 460 mm for the conicity. The reference data use y positive to the RIGHT and dr = r_R - r_L: in
// this project's convention (y left, dr = r_L - r_R) dr_ours(y) = -dr_ref(-y).
//
// The reference dr functions are those of wheels resting on their rails WITHOUT wheelset roll (a wheelset rolled
// by phi moves its contact regions laterally by r0 phi): our roll-free dr (SideTable) matches them, the dr of the
// rolled rigid wheelset (ContactTable) reaches the flange up to 0.4 mm earlier (docs/geometry.md).
//
// Criteria. Conicity: inside the narrow band of the reference file (columns 3-4, +-min(0.05, 0.5 tan(gamma_e)),
// Annex F), except at amplitudes whose turning point lies within one reference grid step (0.1 mm) of a contact jump
// of the reference dr, where the reference itself only resolves the jump position to 0.1 mm; those are checked
// against the wide band (columns 5-6). dr: no tolerance band for dr was available. On the tread and throat (our
// contact angles < 1 rad) the reference point must lie within 0.05 mm of our dr allowing a lateral shift of up to
// one reference grid step (0.1 mm); on the flange, where dr rises ~20 mm per mm, our dr must take the reference
// value within 0.25 mm laterally.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "wheelset/geometry/conicity.hpp"
#include "wheelset/geometry/side_table.hpp"
#include "wheelset/io/profile_file.hpp"

namespace wheelset::test {
namespace {

using geometry::Side;

std::filesystem::path ref_dir() { return std::filesystem::path(__FILE__).parent_path() / "geometry_data"; }
std::filesystem::path profile_dir() { return std::filesystem::path(WHEELSET_DATA_DIR) / "profiles"; }

std::map<std::string, std::vector<std::vector<double>>> load(const std::string& name) {
  std::ifstream in(ref_dir() / name);
  EXPECT_TRUE(in.good()) << name;
  std::map<std::string, std::vector<std::vector<double>>> m;
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] == '#') continue;
    std::istringstream ss(l);
    std::string c;
    ss >> c;
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    m[c].push_back(v);
  }
  return m;
}

struct Case {
  const char* name;
  const char* left;   // wheel profile letter
  const char* right;
  double r0_left;     // m
};

const Case kCases[] = {{"E1", "A", "A", 0.46},  {"E2", "B", "B", 0.46},  {"E3", "H", "H", 0.46},
                       {"E4", "I", "I", 0.46},  {"E5", "A", "A", 0.459}, {"E6", "B", "B", 0.459},
                       {"E7", "H", "H", 0.459}, {"E8", "I", "I", 0.459}, {"E9", "B", "A", 0.46}};

struct Sides {
  geometry::SideTable left, right;
  double dr(double y) const { return left.at(y).contact.r - right.at(y).contact.r; }
};

Sides side_tables(const Case& c) {
  geometry::SetupInput in;
  const auto rail = io::read_profile(profile_dir() / "rail_EN15302_refA.txt");
  in.wheel[0] = io::read_profile(profile_dir() / fmt::format("wheel_EN15302_ref{}.txt", c.left));
  in.wheel[1] = io::read_profile(profile_dir() / fmt::format("wheel_EN15302_ref{}.txt", c.right));
  in.rail = {rail, rail};
  in.r0 = {c.r0_left, 0.46};
  in.flange_back_spacing = 1.360;
  in.inclination = 0;
  in.placement.mode = geometry::RailPlacement::Mode::origin;
  in.placement.origin_y = 0.75;
  const geometry::WheelsetTrack t(in);
  geometry::SearchOptions o;
  o.y_min = -0.0105;
  o.y_max = 0.0105;
  o.yaw_terms = false;
  return {geometry::build_side_table(t, Side::left, o), geometry::build_side_table(t, Side::right, o)};
}

/// Reference dr in this project's convention, on the reference grid.
geometry::DeltaR reference_dr(const std::vector<std::vector<double>>& rows) {
  geometry::DeltaR d;
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    d.y.push_back(-(*it)[0] * 1e-3);
    d.dr.push_back(-(*it)[1] * 1e-3);
  }
  return d;
}

/// y positions (ours) of contact jumps of the reference dr (a step > 0.5 mm between neighbouring points).
std::vector<double> reference_jumps(const geometry::DeltaR& d) {
  std::vector<double> j;
  for (std::size_t k = 1; k < d.y.size(); ++k)
    if (std::abs(d.dr[k] - d.dr[k - 1]) > 0.5e-3) j.push_back(0.5 * (d.y[k] + d.y[k - 1]));
  return j;
}

class En15302 : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() {
    dr_ = new auto(load("EN15302_benchmark_delta_r_E1-E9_mm.txt"));
    con_ = new auto(load("EN15302_benchmark_conicity_E1-E9.txt"));
  }
  static void TearDownTestSuite() {
    delete dr_;
    delete con_;
  }
  static std::map<std::string, std::vector<std::vector<double>>>* dr_;
  static std::map<std::string, std::vector<std::vector<double>>>* con_;
};
std::map<std::string, std::vector<std::vector<double>>>* En15302::dr_ = nullptr;
std::map<std::string, std::vector<std::vector<double>>>* En15302::con_ = nullptr;

TEST_P(En15302, ConicityOfTheReferenceDeltaRIsInsideTheNarrowBand) {
  const Case& c = GetParam();
  const auto d = reference_dr(dr_->at(c.name));
  const auto& rows = con_->at(c.name);
  std::vector<double> amps;
  for (const auto& r : rows) amps.push_back(r[0] * 1e-3);
  const auto res = geometry::equivalent_conicity(d, amps);
  int checked = 0;
  double worst = 0;
  for (std::size_t k = 0; k < res.size(); ++k) {
    if (!res[k].valid) continue;  // the reference dr does not reach that far
    ++checked;
    worst = std::max(worst, std::abs(res[k].conicity - rows[k][1]));
    EXPECT_LE(res[k].conicity, rows[k][2] + 1e-9) << c.name << " amplitude " << rows[k][0] << " mm";
    EXPECT_GE(res[k].conicity, rows[k][3] - 1e-9) << c.name << " amplitude " << rows[k][0] << " mm";
  }
  EXPECT_GE(checked, 40) << c.name;
  RecordProperty("max_abs_deviation_from_reference_conicity", std::to_string(worst));
  std::cout << c.name << " conicity of the reference dr: " << checked << " amplitudes, max |deviation| " << worst
            << "\n";
}

TEST_P(En15302, RollFreeDeltaRFromTheProfilesMatchesTheReference) {
  const Case& c = GetParam();
  const Sides s = side_tables(c);
  const auto ref = reference_dr(dr_->at(c.name));
  double worst_plain = 0, worst_shifted = 0, worst_flange_shift = 0;
  for (std::size_t k = 0; k < ref.y.size(); ++k) {
    const double y = ref.y[k];
    worst_plain = std::max(worst_plain, std::abs(s.dr(y) - ref.dr[k]));
    const bool flange = std::max(s.left.at(y).contact.delta, s.right.at(y).contact.delta) >= 1.0;
    if (!flange) {
      double best = 1e9;
      for (int j = -20; j <= 20; ++j) best = std::min(best, std::abs(s.dr(y + j * 5e-6) - ref.dr[k]));
      worst_shifted = std::max(worst_shifted, best);
      EXPECT_LE(best, 0.05e-3) << c.name << " y_ref = " << -y * 1e3 << " mm: ours " << s.dr(y) * 1e3
                                << " mm, reference " << ref.dr[k] * 1e3 << " mm";
    } else {
      // On the flange (contact angle >= 1 rad) dr rises ~20 mm per mm: compare the lateral position at which our
      // dr takes the reference value.
      double shift = 1e9;
      for (int j = -100; j <= 100; ++j) {
        const double a = s.dr(y + j * 5e-6) - ref.dr[k], b = s.dr(y + (j + 1) * 5e-6) - ref.dr[k];
        if ((a <= 0) != (b <= 0)) shift = std::min(shift, std::abs(j + 0.5) * 5e-6);
      }
      worst_flange_shift = std::max(worst_flange_shift, shift);
      EXPECT_LE(shift, 0.25e-3) << c.name << " y_ref = " << -y * 1e3 << " mm (flange): ours " << s.dr(y) * 1e3
                                << " mm, reference " << ref.dr[k] * 1e3 << " mm";
    }
  }
  std::cout << c.name << " dr: max |ours - reference| " << worst_plain * 1e3 << " mm; tread/throat with a lateral "
            << "tolerance of 0.1 mm " << worst_shifted * 1e3 << " mm; flange: lateral offset <= "
            << worst_flange_shift * 1e3 << " mm\n";
}

TEST_P(En15302, ConicityOfTheProfilesIsInsideTheToleranceBands) {
  const Case& c = GetParam();
  const Sides s = side_tables(c);
  geometry::DeltaR d;
  for (double y = -0.0105; y <= 0.0105 + 1e-12; y += 1e-5) {
    d.y.push_back(y);
    d.dr.push_back(s.dr(y));
  }
  const auto jumps = reference_jumps(reference_dr(dr_->at(c.name)));
  const auto& rows = con_->at(c.name);
  std::vector<double> amps;
  for (const auto& r : rows) amps.push_back(r[0] * 1e-3);
  const auto res = geometry::equivalent_conicity(d, amps);
  double worst = 0, worst_excess = -1;
  int near_jump = 0;
  for (std::size_t k = 0; k < res.size(); ++k) {
    ASSERT_TRUE(res[k].valid) << c.name << " " << rows[k][0];
    const double v = res[k].conicity;
    worst = std::max(worst, std::abs(v - rows[k][1]));
    worst_excess = std::max(worst_excess, std::max(v - rows[k][2], rows[k][3] - v));
    bool at_jump = false;
    for (double yj : jumps)
      if (std::abs(res[k].y1 - yj) < 0.1e-3 || std::abs(res[k].y2 - yj) < 0.1e-3) at_jump = true;
    if (at_jump) {
      ++near_jump;
      EXPECT_LE(v, rows[k][4] + 1e-9) << c.name << " amplitude " << rows[k][0] << " mm (wide band)";
      EXPECT_GE(v, rows[k][5] - 1e-9) << c.name << " amplitude " << rows[k][0] << " mm (wide band)";
    } else {
      EXPECT_LE(v, rows[k][2] + 1e-9) << c.name << " amplitude " << rows[k][0] << " mm: " << v;
      EXPECT_GE(v, rows[k][3] - 1e-9) << c.name << " amplitude " << rows[k][0] << " mm: " << v;
    }
  }
  RecordProperty("max_abs_deviation", std::to_string(worst));
  std::cout << c.name << " conicity from the profiles: max |deviation| " << worst
            << ", largest excess over the narrow band " << worst_excess << " (negative = inside), " << near_jump
            << " amplitude(s) at a reference jump checked against the wide band\n";
}

INSTANTIATE_TEST_SUITE_P(AnnexE, En15302, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace wheelset::test
