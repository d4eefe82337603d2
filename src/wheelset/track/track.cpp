#include "wheelset/track/track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::track {

Track::Track(std::vector<Segment> segments, double rail_centre_spacing)
    : segments_(std::move(segments)), rail_centre_spacing_(rail_centre_spacing) {
  require_positive(rail_centre_spacing_, "rail-centre spacing", "m");
  double s = 0, k = 0, c = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& g = segments_[i];
    const std::string where = fmt::format("track segment {}", i + 1);
    require_positive(g.length, where + " length", "m");
    require_non_negative(g.radius, where + " radius", "m");
    require_non_negative(g.cant, where + " cant", "rad");
    if (g.cant >= 0.3) throw InputError(fmt::format("{} cant {} rad is not a railway superelevation (must be < 0.3 rad)", where, g.cant));
    const double k_end = g.radius > 0 ? 1.0 / g.radius : 0.0;
    if (g.kind == Segment::Kind::tangent && (k_end != 0 || g.cant != 0))
      throw InputError(fmt::format("{} is a tangent: it takes no radius or cant", where));
    if (g.kind == Segment::Kind::curve && k_end == 0)
      throw InputError(fmt::format("{} is a curve: it needs a radius > 0 m", where));
    Piece p{s, s + g.length, k, k_end, c, g.cant};
    if (g.kind != Segment::Kind::transition) p.k0 = k_end, p.c0 = g.cant;
    pieces_.push_back(p);
    s += g.length;
    k = k_end;
    c = g.cant;
  }
  length_ = s;
}

TrackPoint Track::at(double s) const {
  TrackPoint t;
  if (pieces_.empty()) return t;
  if (s <= pieces_.front().s0) {
    t.curvature = pieces_.front().k0;
    t.cant = pieces_.front().c0;
    return t;
  }
  if (s >= pieces_.back().s1) {
    t.curvature = pieces_.back().k1;
    t.cant = pieces_.back().c1;
    return t;
  }
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.s1; });
  const Piece& p = *it;
  const double L = p.s1 - p.s0, u = (s - p.s0) / L;
  t.curvature = p.k0 + u * (p.k1 - p.k0);
  t.cant = p.c0 + u * (p.c1 - p.c0);
  t.dcurvature_ds = (p.k1 - p.k0) / L;
  t.dcant_ds = (p.c1 - p.c0) / L;
  return t;
}

Track::Roll Track::cross_level_roll(double s) const {
  if (irregularity_.empty()) return {};
  const RailOffset l = irregularity_.at(0, s), r = irregularity_.at(1, s);
  const double b = rail_centre_spacing_;
  return {(l.z - r.z) / b, (l.dz - r.dz) / b, (l.ddz - r.ddz) / b};
}

RailOffset Track::rail(int i, double s) const {
  if (irregularity_.empty()) return {};
  const RailOffset l = irregularity_.at(0, s), r = irregularity_.at(1, s);
  RailOffset o = i == 0 ? l : r;
  o.z = 0.5 * (l.z + r.z);
  o.dz = 0.5 * (l.dz + r.dz);
  o.ddz = 0.5 * (l.ddz + r.ddz);
  return o;
}

std::vector<double> Track::breakpoints() const {
  std::vector<double> b;
  for (const Piece& p : pieces_) {
    if (p.k0 != p.k1 || p.c0 != p.c1) {
      b.push_back(p.s0);
      b.push_back(p.s1);
    }
  }
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

double cant_angle(double cant_height, double rail_centre_spacing) {
  require_non_negative(cant_height, "cant height", "m");
  require_positive(rail_centre_spacing, "rail-centre spacing", "m");
  if (cant_height >= rail_centre_spacing)
    throw InputError(fmt::format("cant height {} m must be smaller than the rail-centre spacing {} m", cant_height,
                                 rail_centre_spacing));
  return std::asin(cant_height / rail_centre_spacing);
}

Segment::Kind segment_kind(const std::string& name) {
  if (name == "tangent") return Segment::Kind::tangent;
  if (name == "transition") return Segment::Kind::transition;
  if (name == "curve") return Segment::Kind::curve;
  throw InputError(fmt::format("unknown track segment kind '{}' (known: tangent, transition, curve)", name));
}

}  // namespace wheelset::track
