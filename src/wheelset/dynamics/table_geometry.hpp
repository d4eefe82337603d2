#pragma once
// The dynamics' view of a geometry::ContactTable (rigid rails): the constraint and the active contact of each
// wheel, with the Hertz ellipse per N^(1/3) from the table's gap coefficients A, B.
// Non-Hertzian (conformal) points, B <= 0 or A <= 0 (a wheel throat wrapping a gauge corner), are given the
// ellipse of B = 1e-3 A: Hertz's theory does not apply there and the creep forces are an approximation
// (docs/model.md, departures).

#include <memory>

#include "wheelset/contact/elastic.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/dynamics/geometry_source.hpp"
#include "wheelset/geometry/contact_table.hpp"

namespace wheelset::dynamics {

class TableGeometry final : public GeometrySource {
 public:
  TableGeometry(std::shared_ptr<const geometry::ContactTable> table, const contact::Elastic& elastic);
  void at(double y, double psi, ConstraintGeometry& out) const override;
  void shape_at(double y, double psi, ConstraintGeometry& out) const override;
  core::Eval3 roll_at(double y, double psi) const override { return table_->roll_at(y, psi); }
  GeometryLimits limits() const override { return limits_; }
  double centred_half_spacing() const override { return half_spacing_; }
  double nominal_radius() const override { return table_->info().r0; }
  const std::vector<double>& jumps(int side) const override { return jumps_[side]; }
  const geometry::ContactTable& table() const { return *table_; }

 private:
  std::shared_ptr<const geometry::ContactTable> table_;
  const contact::HertzCoefficientTable* hertz_ = &contact::HertzCoefficientTable::shared();
  double E_star_ = 0;
  GeometryLimits limits_;
  double half_spacing_ = 0;
  std::vector<double> jumps_[2];  // ascending
  // Both sides of every jump (y_j -/+ kJumpSide), where a locked contact holds y: prepared once (ContactTable::
  // prepare), half of a flanging run's queries.
  std::vector<geometry::ContactTable::Prepared> prepared_;
};

}  // namespace wheelset::dynamics
