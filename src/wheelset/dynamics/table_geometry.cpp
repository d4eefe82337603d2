#include "wheelset/dynamics/table_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::dynamics {

TableGeometry::TableGeometry(std::shared_ptr<const geometry::ContactTable> table, const contact::Elastic& elastic)
    : table_(std::move(table)), E_star_(elastic.contact_modulus()) {
  WHEELSET_ASSERT(table_ != nullptr);
  const geometry::TableEvents& ev = table_->events();
  auto or_default = [](double v, double d) { return std::isnan(v) ? d : v; };
  const geometry::SideEvents& L = ev.side[0];
  const geometry::SideEvents& R = ev.side[1];
  // The jump events of the dynamics are the tread -> flange jumps (two-point contact positions). Where the contact
  // reaches the flange continuously (through the throat, e.g. S1002 on UIC60) there is no impact and no event.
  // The other jumps (within the tread) are crossed with a plastic impact onto the new contact (other_jumps).
  auto tread_to_flange_jump = [&](int side, double none) {
    const geometry::SideEvents& e = ev.side[static_cast<std::size_t>(side)];
    const double s = side == 0 ? 1.0 : -1.0;
    double best = none;
    for (double yj : e.jump_y) {
      const auto before = table_->at(yj - s * 1e-9).wheel[static_cast<std::size_t>(side)].contact[0].zone;
      const auto after = table_->at(yj + s * 1e-9).wheel[static_cast<std::size_t>(side)].contact[0].zone;
      if (before == geometry::Zone::tread && after == geometry::Zone::flange && s * yj < s * best) best = yj;
    }
    return best;
  };
  limits_.flange_onset_left = tread_to_flange_jump(0, GeometryLimits::none);
  limits_.flange_onset_right = tread_to_flange_jump(1, -GeometryLimits::none);
  for (int side = 0; side < 2; ++side) {
    const double onset = side == 0 ? limits_.flange_onset_left : limits_.flange_onset_right;
    for (double yj : ev.side[static_cast<std::size_t>(side)].jump_y)
      if (yj != onset) limits_.other_jumps[side].push_back(yj);
  }
  limits_.climb_left = or_default(L.climb_limit_y, table_->y_max());
  limits_.climb_right = or_default(R.climb_limit_y, table_->y_min());
  limits_.max_flange_angle_left = or_default(L.max_contact_angle, 0.0);
  limits_.max_flange_angle_right = or_default(R.max_contact_angle, 0.0);
  // Where the contact leaves the maximum flange angle towards the tip: from the first y at the maximum, outwards in
  // 1 um steps while the contact angle stays within 1e-4 rad of it.
  for (int side = 0; side < 2; ++side) {
    const geometry::SideEvents& e = ev.side[static_cast<std::size_t>(side)];
    if (std::isnan(e.max_contact_angle_y)) continue;
    const double s = side == 0 ? 1.0 : -1.0, limit = side == 0 ? limits_.climb_left : limits_.climb_right;
    const double step = s * 1e-6;
    double y = e.max_contact_angle_y;
    while (s * (y + step) < s * limit &&
           table_->at(y + step).wheel[static_cast<std::size_t>(side)].contact[0].delta >= e.max_contact_angle - 1e-4)
      y += step;
    (side == 0 ? limits_.flange_climb_left : limits_.flange_climb_right) = y;
  }
  for (int side = 0; side < 2; ++side) {
    jumps_[side] = ev.side[static_cast<std::size_t>(side)].jump_y;
    std::sort(jumps_[side].begin(), jumps_[side].end());
  }
  for (int side = 0; side < 2; ++side)
    for (double yj : jumps_[side])
      for (double d : {-kJumpSide, kJumpSide}) prepared_.push_back(table_->prepare(yj + d));
  const geometry::TableSample c = table_->at(0.0);
  half_spacing_ = 0.5 * (c.wheel[0].contact[0].a + c.wheel[1].contact[0].a);
}

namespace {

void copy_shape(const geometry::TableShape& s, ConstraintGeometry& g) {
  g.z = s.z;
  g.z_y = s.z_y;
  g.z_yy = s.z_yy;
  g.z_psi = s.z_psi;
  g.z_ypsi = s.z_ypsi;
  g.z_psipsi = s.z_psipsi;
  g.phi = s.phi;
  g.phi_y = s.phi_y;
  g.phi_yy = s.phi_yy;
  g.phi_psi = s.phi_psi;
  g.phi_ypsi = s.phi_ypsi;
  g.phi_psipsi = s.phi_psipsi;
}

}  // namespace

void TableGeometry::shape_at(double y, double psi, ConstraintGeometry& g) const {
  geometry::TableShape s;
  core::Eval3 axial[2];
  table_->shape_at(y, psi, s, axial);
  copy_shape(s, g);
  for (int i = 0; i < 2; ++i) {
    g.wheel[i].axial = axial[i].f;
    g.wheel[i].axial_y = axial[i].d1;
  }
}

void TableGeometry::at(double y, double psi, ConstraintGeometry& g) const {
  geometry::ConstraintSample s;
  const auto p = std::find_if(prepared_.begin(), prepared_.end(), [y](const auto& q) { return q.y == y; });
  if (p != prepared_.end()) table_->constraint_at(*p, psi, s);
  else table_->constraint_at(y, psi, s);
  copy_shape(s, g);
  for (int i = 0; i < 2; ++i) {
    const geometry::ActiveContact& c = s.wheel[static_cast<std::size_t>(i)];
    WheelContact& w = g.wheel[i];
    w.r = c.r;
    w.delta = c.delta;
    w.axial = c.a;
    w.axial_y = c.da_dy;
    w.r_y = c.dr_dy;
    w.delta_y = c.ddelta_dy;
    w.flange = s.zone[static_cast<std::size_t>(i)] == geometry::Zone::flange;
    const double A = std::max(c.A, 1e-6), B = std::max(c.B, 1e-3 * A);
    const contact::HertzCoefficients k = hertz_->at(std::max(A, B) / std::min(A, B));
    const double cc = std::cbrt(3.0 / (4.0 * E_star_ * (A + B)));
    w.ka = (A <= B ? k.m : k.n) * cc;
    w.kb = (A <= B ? k.n : k.m) * cc;
  }
}

}  // namespace wheelset::dynamics
