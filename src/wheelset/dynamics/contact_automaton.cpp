#include "wheelset/dynamics/contact_automaton.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace wheelset::dynamics {

std::string_view to_string(EventKind k) {
  switch (k) {
    case EventKind::flange_contact_begin: return "flange_contact_begin";
    case EventKind::two_point_contact_begin: return "two_point_contact_begin";
    case EventKind::flange_contact_end: return "flange_contact_end";
    case EventKind::tread_lift: return "tread_lift";
    case EventKind::wheel_lift: return "wheel_lift";
    case EventKind::wheel_climb: return "wheel_climb";
    case EventKind::wheel_land: return "wheel_land";
    case EventKind::flange_climb: return "flange_climb";
    case EventKind::derailed: return "derailed";
  }
  return "?";
}

double wheel_normal_force(const Evaluation& e, int w) {
  double N = 0;
  for (int c = 0; c < e.contacts; ++c)
    if (e.contact[c].wheel == w) N += e.contact[c].N;
  return N;
}

namespace {
constexpr int index(Witness w) { return static_cast<int>(w); }
const char* wheel_name(int k) { return core::to_string(core::side_of(k)); }
}  // namespace

ContactAutomaton::ContactAutomaton(const WheelsetModel& model, Options options)
    : model_(model), opt_(options), lim_(model.geometry().limits()), dx_(9) {
  const double W = model.axle_load();
  memory_.N[0] = memory_.N[1] = 0.5 * W;
  memory_.N[2] = 0;
}

void ContactAutomaton::hold(double t, const double* x) {
  const double p[2] = {model_.contact_position(0, t, x), model_.contact_position(1, t, x)};
  held_ = model_.geometry().branches_at(p);
}

bool ContactAutomaton::evaluate(double t, const double* x, double* dxdt, Evaluation& e) {
  ++evaluations_;
  const bool ok = model_.evaluate(t, x, dxdt, e, memory_, mode_, held());
  iterations_ += e.iterations;
  return ok;
}

bool ContactAutomaton::evaluate_aside(double t, const double* x, double* dxdt, Evaluation& e) const {
  NormalForceMemory memory = memory_;
  return model_.evaluate(t, x, dxdt, e, memory, mode_, held());
}

int ContactAutomaton::num_witnesses() const {
  return index(Witness::other_jumps) + static_cast<int>(lim_.other_jumps[0].size() + lim_.other_jumps[1].size());
}

void ContactAutomaton::witnesses(double t, const double* x, bool ok, const Evaluation& e, double* g) const {
  const double W = model_.axle_load();
  const bool single = mode_ == ContactMode::single;
  for (int c = 0; c < 2; ++c) g[c] = (ok ? e.contact[c].N : memory_.N[c]) / W;
  if (!opt_.stop_on_wheel_lift && single) g[0] = g[1] = 1.0;
  // Where each wheel's contact is on the contact geometry (flexible rails: see WheelsetModel::contact_position).
  const double pL = ok ? e.g.sample_y[0] : model_.contact_position(0, t, x);
  const double pR = ok ? e.g.sample_y[1] : model_.contact_position(1, t, x);
  // (A wheel without a tread-to-flange jump never reaches one: -1, kept finite for the root search.)
  const bool jumps[2] = {std::isfinite(lim_.flange_onset_left), std::isfinite(lim_.flange_onset_right)};
  g[index(Witness::jump_left)] = !single ? 1.0 : jumps[0] ? pL - lim_.flange_onset_left : -1.0;
  g[index(Witness::jump_right)] = !single ? 1.0 : jumps[1] ? lim_.flange_onset_right - pR : -1.0;
  g[index(Witness::climb_left)] = opt_.stop_on_climb ? pL - lim_.climb_left : -1.0;
  g[index(Witness::climb_right)] = opt_.stop_on_climb ? lim_.climb_right - pR : -1.0;
  g[index(Witness::tread_two_point)] = single ? 1.0 : (ok ? e.contact[2].N : memory_.N[2]) / W;
  g[index(Witness::flange_climb_left)] = std::isfinite(lim_.flange_climb_left) ? pL - lim_.flange_climb_left : -1.0;
  g[index(Witness::flange_climb_right)] =
      std::isfinite(lim_.flange_climb_right) ? lim_.flange_climb_right - pR : -1.0;
  int i = index(Witness::other_jumps);
  for (int w = 0; w < 2; ++w)
    for (double yj : lim_.other_jumps[w]) g[i++] = single ? (w == 0 ? pL : pR) - yj : 1.0;
}

// Places wheel k's contact exactly at (or just beside) its jump at y_jump, and holds the contacts on the branches
// they are then on: side +1 the flange side (larger s y), -1 the tread side, 0 on it (held on the flange side).
void ContactAutomaton::place_at(double t, std::vector<double>& x, int k, double y_jump, double side) {
  const double target = y_jump + side * core::side_sign(core::side_of(k)) * 1e-9;
  for (int it = 0; it < 20; ++it) {
    const double miss = target - model_.contact_position(k, t, x.data());
    x[kY] += miss;
    if (std::abs(miss) < 1e-13) break;
  }
  hold(t, x.data());
}

// Wheel k moving outwards relative to its rail (towards its flange).
bool ContactAutomaton::outward(double t, const std::vector<double>& x, int k) const {
  const double yrd = model_.rail_shift(t).ad + (model_.config().rails.flexible ? x[k == 0 ? kRailLd : kRailRd] : 0.0);
  return core::side_sign(core::side_of(k)) * (x[kYd] - yrd) > 0;
}

// Crossing a jump without impulse: the contact moves to the side it is heading for, the velocities stay; the
// kinetic energy changes with the constraint velocities (counted in impact_energy, negative when gained).
void ContactAutomaton::cross_without_impulse(double t, std::vector<double>& x, int k, double y_jump) {
  Evaluation before, after;
  place_at(t, x, k, y_jump, outward(t, x, k) ? -1.0 : +1.0);
  const bool ok_before = evaluate(t, x.data(), dx_.data(), before);
  place_at(t, x, k, y_jump, outward(t, x, k) ? +1.0 : -1.0);
  const bool ok_after = evaluate(t, x.data(), dx_.data(), after);
  if (ok_before && ok_after) impact_energy_ += before.energy - after.energy;
}

// The contact of wheel k jumps (tread <-> flange): the unilateral impact, then two-point contact if it holds.
ContactAutomaton::Reset ContactAutomaton::strike(double t, std::vector<double>& x, int k) {
  const double yf = flange_onset(k);
  if (!model_.config().contact.jump_impact) {  // (the caller records flange_contact_begin)
    if (!outward(t, x, k)) record(t, EventKind::flange_contact_end, k);
    cross_without_impulse(t, x, k, yf);
    return {};
  }
  place_at(t, x, k, yf, 0.0);
  using R = WheelsetModel::JumpImpact::Result;
  const WheelsetModel::JumpImpact imp = model_.jump_impact(k, t, x.data());
  impact_energy_ += imp.energy_lost;
  if (imp.zeno) {
    ++zeno_strikes_;
    max_hop_ = std::max(max_hop_, imp.hop);
  }
  if (imp.result == R::lift) {  // the impact throws a wheel off every contact: the rigid model ends here
    const int w = imp.lifting_wheel;
    record(t, EventKind::wheel_lift, w);
    // The size of the hop, a ballistic flight of the lifting wheel's contact under the axle load (acceleration W/m
    // back onto the rail): what the elastic contact would have to follow.
    const double a = model_.axle_load() / model_.config().inertia.mass, v = std::sqrt(2 * a * imp.hop);
    return {Reset::Stop::wheel_lift,
            fmt::format("the {} wheel lifts at the {} wheel's flange strike at t = {:.6f} s: the impact (restitution "
                        "{:g}) leaves it no contact (impulses: tread {:.4g}, flange {:.4g}, other wheel {:.4g} N s; "
                        "separation velocities {:.3g}, {:.3g}, {:.3g} mm/s; as a ballistic hop under the axle load "
                        "it would rise about {:.3g} um, above contact.hop_tolerance {:.3g} um, and land after about {:.3g} ms)",
                        wheel_name(w), wheel_name(k), t, model_.config().contact.restitution, imp.impulse[0],
                        imp.impulse[1], imp.impulse[2], 1e3 * imp.separation[0], 1e3 * imp.separation[1], 1e3 * imp.separation[2],
                        1e6 * imp.hop, 1e6 * model_.hop_tolerance(), 1e3 * 2 * v / a)};
  }
  if (imp.result == R::tread) {
    mode_ = ContactMode::single;
    place_at(t, x, k, yf, -1.0);
    record(t, EventKind::flange_contact_end, k);
    return {};
  }
  if (imp.result == R::flange) {
    mode_ = ContactMode::single;
    place_at(t, x, k, yf, +1.0);
    record(t, EventKind::tread_lift, k);
    return {};
  }
  mode_ = k == 0 ? ContactMode::two_point_left : ContactMode::two_point_right;
  const double W = model_.axle_load();  // the starting guess in the new mode
  memory_.N[0] = memory_.N[1] = 0.5 * W;
  memory_.N[2] = 0.25 * W;
  memory_.contacts = 0;
  record(t, EventKind::two_point_contact_begin, k);
  if (!evaluate(t, x.data(), dx_.data(), probe_)) return {};
  if (probe_.contact[k].N <= 0) {  // the flange does not hold the wheelset: back on the tread
    mode_ = ContactMode::single;
    place_at(t, x, k, yf, -1.0);
    record(t, EventKind::flange_contact_end, k);
  } else if (probe_.contact[2].N <= 0) {  // the tread lifts: flange-only contact, the wheel starts to climb
    mode_ = ContactMode::single;
    place_at(t, x, k, yf, +1.0);
    record(t, EventKind::tread_lift, k);
  }
  return {};
}

ContactAutomaton::Reset ContactAutomaton::on_event(double t, std::vector<double>& x, const std::vector<int>& fired) {
  for (Witness w : {Witness::climb_left, Witness::climb_right}) {
    if (fired[static_cast<std::size_t>(index(w))] <= 0) continue;
    const int k = w == Witness::climb_left ? 0 : 1;
    record(t, EventKind::wheel_climb, k);
    return {Reset::Stop::wheel_climb,
            fmt::format("the {} wheel's contact reached its flange crown (end of the contact table) at t = {:.6f} s",
                        wheel_name(k), t)};
  }
  for (Witness w : {Witness::flange_climb_left, Witness::flange_climb_right})  // an event, no change of state
    if (fired[static_cast<std::size_t>(index(w))] > 0) record(t, EventKind::flange_climb, w == Witness::flange_climb_left ? 0 : 1);
  return mode_ == ContactMode::single ? on_event_single(t, x, fired) : on_event_two_point(t, x, fired);
}

ContactAutomaton::Reset ContactAutomaton::on_event_single(double t, std::vector<double>& x,
                                                          const std::vector<int>& fired) {
  auto f = [&](int i) { return fired[static_cast<std::size_t>(i)]; };
  bool jumped = false;
  for (int w : {0, 1}) {
    const int jump = index(w == 0 ? Witness::jump_left : Witness::jump_right);
    if (f(jump) == 0) continue;
    jumped = true;
    if (f(jump) > 0) record(t, EventKind::flange_contact_begin, w);
    if (Reset r = strike(t, x, w); r.stop != Reset::Stop::none) return r;
  }
  // Other jumps (within the tread): plastic impact onto the contact on the other side, no two-point contact.
  int i = index(Witness::other_jumps);
  for (int w : {0, 1})
    for (double yj : lim_.other_jumps[w]) {
      if (mode_ != ContactMode::single) break;
      if (f(i++) == 0) continue;
      jumped = true;
      ++tread_jumps_;
      if (!model_.config().contact.jump_impact) {
        cross_without_impulse(t, x, w, yj);
        continue;
      }
      place_at(t, x, w, yj, 0.0);
      const WheelsetModel::JumpImpact imp = model_.jump_impact(w, t, x.data(), yj, false);
      impact_energy_ += imp.energy_lost;
      place_at(t, x, w, yj, imp.result == WheelsetModel::JumpImpact::Result::flange ? +1.0 : -1.0);
    }
  if (jumped || !opt_.stop_on_wheel_lift) return {};
  for (int w : {0, 1}) {
    if (f(w) >= 0) continue;
    record(t, EventKind::wheel_lift, w);
    return {Reset::Stop::wheel_lift,
            fmt::format("the {} wheel's normal force reached zero at t = {:.6f} s", wheel_name(w), t)};
  }
  return {};
}

ContactAutomaton::Reset ContactAutomaton::on_event_two_point(double t, std::vector<double>& x,
                                                             const std::vector<int>& fired) {
  auto f = [&](int i) { return fired[static_cast<std::size_t>(i)]; };
  const int kw = mode_ == ContactMode::two_point_left ? 0 : 1;
  if (f(1 - kw) < 0 && opt_.stop_on_wheel_lift) {
    record(t, EventKind::wheel_lift, 1 - kw);
    return {Reset::Stop::wheel_lift,
            fmt::format("the {} wheel's normal force reached zero at t = {:.6f} s", wheel_name(1 - kw), t)};
  }
  if (f(kw) < 0) {  // flange force zero: back to tread contact
    record(t, EventKind::flange_contact_end, kw);
    mode_ = ContactMode::single;
    place_at(t, x, kw, flange_onset(kw), -1.0);
  } else if (f(index(Witness::tread_two_point)) < 0) {  // tread force zero: flange-only contact
    record(t, EventKind::tread_lift, kw);
    mode_ = ContactMode::single;
    place_at(t, x, kw, flange_onset(kw), +1.0);
  }
  return {};
}

ContactAutomaton::Reset ContactAutomaton::after_reset(double t, const Evaluation& e) {
  if (!opt_.stop_on_wheel_lift) return {};
  // In two-point contact on wheel k only the other wheel can lift here (the strike's probe checked wheel k).
  const int first = mode_ == ContactMode::two_point_left ? 1 : 0;
  const int last = mode_ == ContactMode::single ? 1 : first;
  for (int w = first; w <= last; ++w) {
    const double Nw = wheel_normal_force(e, w);
    if (Nw >= 0) continue;
    record(t, EventKind::wheel_lift, w);
    return {Reset::Stop::wheel_lift,
            fmt::format("the {} wheel's normal force would be {:.1f} kN after the contact change at t = {:.6f} s: "
                        "the wheel lifts", wheel_name(w), Nw / 1e3, t)};
  }
  return {};
}

}  // namespace wheelset::dynamics
