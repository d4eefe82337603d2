// The flange-back spacing solved for a flange clearance (geometry::spacing_for_clearance): the spacing found gives
// the clearance, in a few contact-onset searches: from the starting spacing, a secant of slope -1/2 (each wheel
// moves by half the change of spacing) and Brent's method. Measured: 5 searches on the paper's set-up (8-9 from the
// fixed bracket before), 134 global contact solves in all (468 with a march from the centre every time and a
// bisection of the onset). Each search's contact solves continue from one another (one verifying scan each instead
// of a scan at every roll iterate): the onsets agree with the contact table's.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry_fixtures.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::geometry {
namespace {

void expect_clearance(const SetupInput& in, double clearance, int max_evaluations) {
  const ClearanceResult r = spacing_for_clearance(in, clearance);
  EXPECT_NEAR(0.5 * (r.clearance_left + r.clearance_right), clearance, 1e-8) << clearance;
  SetupInput solved = in;
  solved.flange_back_spacing = r.flange_back_spacing;
  const WheelsetTrack track(solved);
  const auto on = flange_onset(track, {}, 0.03);
  EXPECT_NEAR(0.5 * (on[0] - on[1]), clearance, 1e-8) << clearance;
  // The contact table finds the onsets by its own walk along y (and bisection at the jumps): the same places.
  SearchOptions o;
  o.y_min = -clearance - 0.002;
  o.y_max = clearance + 0.002;
  o.yaw_terms = false;
  const ContactTable table = build_contact_table(track, o);
  EXPECT_NEAR(table.events().side[0].flange_onset_y, on[0], 1e-8) << clearance;
  EXPECT_NEAR(table.events().side[1].flange_onset_y, on[1], 1e-8) << clearance;
  EXPECT_LE(r.evaluations, max_evaluations) << clearance;
}

// The paper's AAR 1:20 wheel on AREMA 136 RE rail: 8 mm (the paper's), and 4 and 12 mm.
TEST(FlangeClearance, ThePaperSetUpGetsItsClearanceInAFewSearches) {
  const io::CaseDescription d = io::read_case_description(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  for (double c : {0.008, 0.004, 0.012}) expect_clearance(d.geometry.setup, c, 6);
}

TEST(FlangeClearance, S1002OnUic60GetsItsClearance) { expect_clearance(test::s1002_on_uic60(), 0.007, 6); }

// The later searches march from 1 mm short of the last onset: a march started short of the onset finds the same
// one, and one started past it (the wheel on its flange there) starts again from the centre.
TEST(FlangeClearance, AMarchStartedShortOfOrPastTheOnsetFindsTheFirstOnset) {
  const io::CaseDescription d = io::read_case_description(WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml");
  SetupInput in = d.geometry.setup;
  in.flange_back_spacing = spacing_for_clearance(in, 0.008).flange_back_spacing;
  const WheelsetTrack track(in);
  const auto centre = flange_onset(track, {}, 0.03);
  ASSERT_TRUE(std::isfinite(centre[0]) && std::isfinite(centre[1]));
  for (double from : {0.0062, 0.02}) {
    const auto on = flange_onset(track, {}, 0.03, {from, from});
    EXPECT_NEAR(on[0], centre[0], 1e-10) << from;
    EXPECT_NEAR(on[1], centre[1], 1e-10) << from;
  }
}

}  // namespace
}  // namespace wheelset::geometry
