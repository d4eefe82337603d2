#pragma once
// Shared set-ups for the geometry tests.

#include <cmath>

#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/io/profile_file.hpp"
#include "test_util.hpp"

namespace wheelset::test {

/// A 1:(1/taper) cone with flange on knife-edge rails at +-a (contact circles at +-a at y = 0), no inclination.
inline geometry::SetupInput cone_on_knife_edges(double taper = 0.05, double a = 0.75, double r0 = 0.46) {
  geometry::SetupInput in;
  for (int i = 0; i < 2; ++i) {
    in.wheel[i] = profile::cone_wheel(taper, -0.070);
    in.rail[i] = profile::knife_edge_rail();
  }
  in.r0 = {r0, r0};
  in.flange_back_spacing = 2 * (a - 0.070);  // taping line (70 mm from the flange back) over the knife edge
  in.inclination = 0;
  in.placement.mode = geometry::RailPlacement::Mode::origin;
  in.placement.origin_y = a;
  return in;
}

/// S1002 on UIC60 1:40 (the Manchester-benchmark rail, already inclined), gauge 1435 mm (14 mm below the top),
/// flange-back spacing 1360 mm, r0 = 0.46 m.
inline geometry::SetupInput s1002_on_uic60() {
  geometry::SetupInput in;
  const auto rail = io::read_profile(data_path("profiles/rail_UIC60_MBench_v3_canted_1in40.txt"));
  for (int i = 0; i < 2; ++i) {
    in.wheel[i] = profile::s1002_wheel();
    in.rail[i] = rail;
  }
  in.r0 = {0.46, 0.46};
  in.flange_back_spacing = 1.360;
  in.inclination = 0;  // the file is inclined 1:40
  in.placement.gauge = 1.435;
  in.placement.gauge_depth = 0.014;
  return in;
}

}  // namespace wheelset::test
