#include "wheelset/geometry/wheelset_track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::geometry {

double gauge_point_t(const profile::Curve& c, double depth, const std::string& rail_name) {
  const double t_top = c.argmax(c.t_min(), c.t_max());
  const double z_top = c.eval(t_top).f;
  const double level = z_top - depth;
  const auto ts = c.samples(1e-4);
  double prev = t_top;
  for (auto it = ts.rbegin(); it != ts.rend(); ++it) {
    if (*it >= t_top) continue;
    if (c.eval(*it).f <= level) {
      double a = *it, b = prev;  // z(a) <= level < z(b)
      for (int k = 0; k < 200 && b - a > 1e-14; ++k) {
        const double m = 0.5 * (a + b);
        (c.eval(m).f <= level ? a : b) = m;
      }
      return 0.5 * (a + b);
    }
    prev = *it;
  }
  throw InputError(fmt::format("rail profile '{}': its gauge side reaches only {} mm below the rail top, but the gauge "
                               "is measured {} mm below it (extend the profile or give a smaller gauge depth)",
                               rail_name, format_value((z_top - c.eval(c.t_min()).f) * 1e3),
                               format_value(depth * 1e3)));
}

WheelsetTrack::WheelsetTrack(SetupInput input) : in_(std::move(input)) {
  for (Side s : {Side::left, Side::right}) {
    const int i = index(s);
    const auto& w = in_.wheel[i];
    const auto& r = in_.rail[i];
    if (w.curve().empty() || w.kind() != profile::ProfileKind::wheel)
      throw InputError(fmt::format("the {} wheel profile is missing or is not a wheel profile", to_string(s)));
    if (r.curve().empty() || r.kind() != profile::ProfileKind::rail)
      throw InputError(fmt::format("the {} rail profile is missing or is not a rail profile", to_string(s)));
    if (!std::isfinite(w.flange_back()))
      throw InputError(fmt::format("{} wheel profile '{}': the flange back position is unknown", to_string(s), w.name()));
    require_positive(in_.r0[i], fmt::format("{} wheel nominal rolling radius", to_string(s)), "m");
  }
  require_positive(in_.flange_back_spacing, "flange-back spacing", "m");
  require_finite(in_.inclination, "rail inclination", "rad");
  if (std::abs(in_.inclination) > 0.2)
    throw InputError(fmt::format("rail inclination must be within +-0.2 rad, got {} rad", format_value(in_.inclination)));
  if (in_.placement.mode == RailPlacement::Mode::gauge) {
    require_positive(in_.placement.gauge, "track gauge", "m");
    require_positive(in_.placement.gauge_depth, "gauge measuring depth", "m");
    if (in_.placement.gauge <= in_.flange_back_spacing)
      throw InputError(fmt::format("track gauge {} m must exceed the flange-back spacing {} m",
                                   format_value(in_.placement.gauge), format_value(in_.flange_back_spacing)));
  } else {
    require_positive(in_.placement.origin_y, "rail origin distance from the centreline", "m");
  }
  for (Side s : {Side::left, Side::right}) {
    const int i = index(s);
    const double sg = side_sign(s);
    // Rails.
    profile::Curve c = in_.rail[i].curve().rotated(in_.inclination);
    const double t_top = c.argmax(c.t_min(), c.t_max());
    const double z_top = c.eval(t_top).f;
    double t_ref = 0;
    if (in_.placement.mode == RailPlacement::Mode::gauge) {
      t_ref = gauge_point_t(c, in_.placement.gauge_depth, in_.rail[i].name());
      rail_ref_[i] = 0.5 * in_.placement.gauge;
    } else {
      rail_ref_[i] = in_.placement.origin_y;
    }
    rail_curve_[i] = c.shifted(-t_ref, -z_top);
    const double a = rail_ref_[i] + rail_curve_[i].t_min(), b = rail_ref_[i] + rail_curve_[i].t_max();
    rail_u_[i] = sg > 0 ? std::array<double, 2>{a, b} : std::array<double, 2>{-b, -a};
    // Wheels.
    const auto& wc = in_.wheel[i].curve();
    const double ya = wheel_Y(s, wc.t_min()), yb = wheel_Y(s, wc.t_max());
    wheel_Y_[i] = {std::min(ya, yb), std::max(ya, yb)};
    // Flange crown (largest radius); a flangeless test wheel has none: its inner end stands in (never passed).
    try {
      crown_Y_[i] = wheel_Y(s, profile::wheel_features(in_.wheel[i], 0.0).flange_tip_t);
    } catch (const InputError&) {
      crown_Y_[i] = wheel_Y(s, wc.t_min());
    }
    // Scan samples.
    auto& ws = wheel_samples_[i];
    ws.clear();
    for (double t : wc.samples(5e-4)) ws.push_back(wheel_Y(s, t));
    std::sort(ws.begin(), ws.end());
    auto& wr = wheel_rho_[i];
    wr.clear();
    profile::CurveHint h;
    for (double Y : ws) wr.push_back(wheel(s, Y, h).rho);
    auto& rs = rail_samples_[i];
    rs.clear();
    for (double t : rail_curve_[i].samples(5e-4)) rs.push_back(sg * (rail_ref_[i] + t));
    std::sort(rs.begin(), rs.end());
    auto& re = rail_eta_[i];
    re.clear();
    profile::CurveHint rh;
    for (double u : rs) re.push_back(rail(s, u, rh).eta);
  }
}

double WheelsetTrack::wheel_t(Side s, double Y) const {
  const int i = index(s);
  return side_sign(s) * Y - 0.5 * in_.flange_back_spacing + in_.wheel[i].flange_back();
}

double WheelsetTrack::wheel_Y(Side s, double t) const {
  const int i = index(s);
  return side_sign(s) * (0.5 * in_.flange_back_spacing + t - in_.wheel[i].flange_back());
}

WheelEval WheelsetTrack::wheel(Side s, double Y, profile::CurveHint& hint) const {
  const int i = index(s);
  const auto e = in_.wheel[i].curve().eval(wheel_t(s, Y), hint);
  return {in_.r0[i] - e.f, -side_sign(s) * e.d1, -e.d2};
}

RailEval WheelsetTrack::rail(Side s, double u, profile::CurveHint& hint) const {
  const int i = index(s);
  const double sg = side_sign(s);
  const auto e = rail_curve_[i].eval(sg * u - rail_ref_[i], hint);
  return {e.f, sg * e.d1, e.d2};
}

double WheelsetTrack::rail_local(Side s, double u) const { return side_sign(s) * u - rail_ref_[index(s)]; }
double WheelsetTrack::rail_reference_y(Side s) const { return side_sign(s) * rail_ref_[index(s)]; }

double WheelsetTrack::measured_gauge(double depth) const {
  double g = 0;
  for (Side s : {Side::left, Side::right}) {
    const int i = index(s);
    g += rail_ref_[i] + gauge_point_t(rail_curve_[i], depth, in_.rail[i].name());
  }
  return g;
}

std::string WheelsetTrack::describe() const {
  std::string place = in_.placement.mode == RailPlacement::Mode::gauge
                          ? fmt::format("gauge {:.6g} mm at {:.6g} mm below the rail top", in_.placement.gauge * 1e3,
                                        in_.placement.gauge_depth * 1e3)
                          : fmt::format("rail origins at +-{:.6g} mm", in_.placement.origin_y * 1e3);
  const std::string incl = in_.inclination == 0 ? std::string("none")
                                                 : fmt::format("{:.6g} rad (1:{:.4g})", in_.inclination,
                                                               1 / std::tan(in_.inclination));
  return fmt::format("wheels {} / {} (left/right), r0 {:.6g} / {:.6g} mm, flange-back spacing {:.6g} mm; rails {} / {}, "
                     "added inclination {}, {}",
                     in_.wheel[0].name(), in_.wheel[1].name(), in_.r0[0] * 1e3, in_.r0[1] * 1e3,
                     in_.flange_back_spacing * 1e3, in_.rail[0].name(), in_.rail[1].name(), incl, place);
}

}  // namespace wheelset::geometry
