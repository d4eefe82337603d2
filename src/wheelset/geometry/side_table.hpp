#pragma once
// One wheel on one rail (docs/model.md §12.5 option b), for rails that move independently (flexible rails) and for
// analyses that ignore the roll coupling of the two wheels.
//
// SideTable of side i: the wheelset at lateral displacement u RELATIVE TO RAIL i (u_i = y - y_rail_i), held at zero
// roll; h_i(u) is the height of the wheelset centre (above the rail-top plane) at which wheel i touches rail i, with
// its contact data. solve_flexible() combines the two sides into the wheelset height and roll with the first-order
// roll correction: rolling the wheelset by phi lifts wheel i by s_i a_i phi and moves its contact region laterally
// by r_i phi, so the two contact conditions read
//     h_c = h_L(u_L + r_L phi) - a_L phi = h_R(u_R + r_R phi) + a_R phi,
// (r_i, a_i of the contacts at the shifted positions), solved for (h_c, phi) by Newton, with the partial derivatives
// with respect to u_L and u_R (first and second) by implicit differentiation holding r_i, a_i at their solution
// values (a relative error of order phi dr/du, ~0.3% on the flange). For u_L = u_R = y it reproduces the rigid ContactTable to O(phi^2) (tests/geometry).

#include <array>
#include <vector>

#include "wheelset/geometry/contact_search.hpp"

namespace wheelset::geometry {

/// One tabulated point of a side table.
struct SidePoint {
  double u = 0;                 ///< lateral displacement of the wheelset relative to the rail [m]
  core::Eval3 h{};              ///< centre height at contact [m], dh/du [-], d2h/du2 [1/m]
  WheelContacts contacts{};     ///< contact[0] active (with d/du in the *_dy fields), contact[1] second candidate
};

struct SideSample {
  double u = 0;
  double h = 0, h_u = 0, h_uu = 0;  ///< [m], [-], [1/m]
  ContactPoint contact{};            ///< active contact (r, delta, a, curvatures, ...)
  bool in_range = true;
};

class SideTable {
 public:
  SideTable() = default;
  SideTable(Side side, std::vector<std::vector<SidePoint>> branches);
  Side side() const { return side_; }
  SideSample at(double u) const noexcept;
  double u_min() const { return branches_.front().front().u; }
  double u_max() const { return branches_.back().back().u; }
  const std::vector<std::vector<SidePoint>>& branches() const { return branches_; }

 private:
  Side side_ = Side::left;
  std::vector<std::vector<SidePoint>> branches_;
};

/// Builds the side table of `side` over [options.y_min, options.y_max] (the same step and jump handling as the
/// wheelset table; the range ends early at the flange crown or a profile end).
SideTable build_side_table(const WheelsetTrack& track, Side side, const SearchOptions& options = {});

/// Wheelset height and roll from the two side tables at relative displacements (u_L, u_R).
struct FlexibleSample {
  double z = 0;     ///< centre height above the rail-top plane minus r0 [m]
  double phi = 0;   ///< roll [rad]
  std::array<double, 2> z_u{}, phi_u{};                     ///< d/du_L, d/du_R
  std::array<std::array<double, 2>, 2> z_uu{}, phi_uu{};    ///< second partials [i][j] = d2/(du_i du_j)
  std::array<ContactPoint, 2> contact{};                    ///< active contacts at the shifted positions
  bool converged = false;
};
FlexibleSample solve_flexible(const SideTable& left, const SideTable& right, double u_left, double u_right,
                              double r0);

}  // namespace wheelset::geometry
