#include "wheelset/solve/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"

namespace wheelset::solve {

using dynamics::Evaluation;
using dynamics::WheelsetModel;

std::string_view termination_name(Termination t) {
  switch (t) {
    case Termination::end_time: return "end_time";
    case Termination::wheel_lift: return "wheel_lift";
    case Termination::wheel_climb: return "wheel_climb";
    case Termination::integrator_failure: return "integrator_failure";
    case Termination::model_failure: return "model_failure";
    case Termination::monitor: return "monitor";
  }
  return "?";
}

std::vector<double> initial_vector(const WheelsetModel& model, const InitialState& s) {
  std::vector<double> x(static_cast<std::size_t>(model.state_size()), 0.0);
  x[dynamics::kY] = require_finite(s.y, "initial lateral displacement", "m");
  x[dynamics::kYd] = require_finite(s.yd, "initial lateral velocity", "m/s");
  x[dynamics::kPsi] = require_finite(s.psi, "initial yaw", "rad");
  x[dynamics::kPsid] = require_finite(s.psid, "initial yaw rate", "rad/s");
  x[dynamics::kBeta] = require_finite(s.beta, "initial spin perturbation", "rad/s");
  return x;
}

namespace {

using dynamics::ContactMode;

/// The normal force of wheel w (0 left, 1 right): its tread and, in two-point contact, its flange [N].
double wheel_normal_force(const Evaluation& e, int w) {
  double N = 0;
  for (int c = 0; c < e.contacts; ++c)
    if (e.contact[c].wheel == w) N += e.contact[c].N;
  return N;
}

// Event functions. 0, 1: normal force of contact 0 / 1 (left / right wheel; falling through 0: wheel lift, or in
// two-point contact on that wheel the flange leaving); 2, 3 (single contact): the left / right wheel's contact
// position (WheelsetModel::contact_position) crosses its jump (tread <-> flange); 4, 5: it crosses the climb limit; 6 (two-point contact): the tread normal
// force of the two-point wheel (falling: the tread lifts, flange-only contact); 7...: (single contact) a wheel's
// contact crosses one of its other jumps (GeometryLimits::other_jumps, left then right).
constexpr int kEvents = 7;

class WheelsetOde final : public OdeSystem {
 public:
  WheelsetOde(const WheelsetModel& m, const SimulationOptions& o) : model_(m), opt_(o), dx_(9) {
    const double W = m.axle_load();
    memory_.N[0] = memory_.N[1] = 0.5 * W;
    memory_.N[2] = 0;
    lim_ = m.geometry().limits();
  }
  int size() const override { return model_.state_size(); }
  bool rhs(double t, const double* x, double* dxdt) override {
    const bool ok = cached_eval(t, x);
    std::copy(dx_.begin(), dx_.begin() + size(), dxdt);
    return ok;
  }
  int num_events() const override {
    return kEvents + static_cast<int>(lim_.other_jumps[0].size() + lim_.other_jumps[1].size());
  }
  void events(double t, const double* x, double* g) override {
    const bool ok = cached_eval(t, x);
    const double W = model_.axle_load();
    const bool single = mode == ContactMode::single;
    for (int c = 0; c < 2; ++c) g[c] = (ok ? scratch_.contact[c].N : memory_.N[c]) / W;
    if (!opt_.stop_on_wheel_lift && single) g[0] = g[1] = 1.0;
    // Where each wheel's contact is on the contact geometry (flexible rails: see WheelsetModel::contact_position).
    const double pL = ok ? scratch_.g.sample_y[0] : model_.contact_position(0, x);
    const double pR = ok ? scratch_.g.sample_y[1] : model_.contact_position(1, x);
    g[2] = single ? pL - lim_.flange_onset_left : 1.0;
    g[3] = single ? lim_.flange_onset_right - pR : 1.0;
    g[4] = opt_.stop_on_climb ? pL - lim_.climb_left : -1.0;
    g[5] = opt_.stop_on_climb ? lim_.climb_right - pR : -1.0;
    g[6] = single ? 1.0 : (ok ? scratch_.contact[2].N : memory_.N[2]) / W;
    int i = kEvents;
    for (int w = 0; w < 2; ++w)
      for (double yj : lim_.other_jumps[w]) g[i++] = single ? (w == 0 ? pL : pR) - yj : 1.0;
  }
  /// After every accepted step: its midpoint, on the cubic Hermite interpolant of the states and derivatives at
  /// the step's ends (one evaluation, with a copy of the normal-force memory so that the integration does not see
  /// it), then its end, whose evaluation is the one the event functions just used.
  bool accepted(double t, const double* x) override {
    if (!cached_eval(t, x)) return true;  // (not reached: the step's end was evaluated for the events)
    const int n = size();
    bool go_on = true;
    if (t > prev_t_) {
      const double h = t - prev_t_, tm = prev_t_ + 0.5 * h;
      for (int i = 0; i < n; ++i) mid_x_[i] = 0.5 * (prev_x_[i] + x[i]) + 0.125 * h * (prev_dx_[i] - dx_[i]);
      dynamics::NormalForceMemory memory = memory_;
      ++evaluations;
      // A midpoint whose contact lies on another branch of the geometry than the step's end (beyond a jump that
      // the step's ends do not cross) is an artefact of the interpolant: left out.
      if (model_.evaluate(tm, mid_x_.data(), mid_dx_.data(), mid_, memory, mode) &&
          mid_.contact[0].geometry.flange == scratch_.contact[0].geometry.flange &&
          mid_.contact[1].geometry.flange == scratch_.contact[1].geometry.flange)
        go_on = observe(tm, mid_x_.data(), mid_);
    }
    start_step(t, x, dx_.data());
    return observe(t, x, scratch_) && go_on;
  }
  /// The start of the next step (after an accepted step, and after an event's change of state).
  void start_step(double t, const double* x, const double* dx) {
    prev_t_ = t;
    prev_x_.assign(x, x + size());
    prev_dx_.assign(dx, dx + size());
  }
  /// Sees every accepted step's end (set by simulate); returns false to stop.
  std::function<bool(double, const double*, const Evaluation&)> observe;
  bool eval(double t, const double* x, double* dxdt, Evaluation& e) {
    ++evaluations;
    const bool ok = model_.evaluate(t, x, dxdt, e, memory_, mode);
    iterations += e.iterations;
    return ok;
  }
  /// ARKODE evaluates the events and the right-hand side at the same (t, x) after each step (the root check and
  /// the next step's first stage or the dense output): one evaluation serves both.
  bool cached_eval(double t, const double* x) {
    const int n = size();
    if (cache_valid_ && mode == cache_mode_ && t == cache_t_ && std::equal(x, x + n, cache_x_.begin()))
      return cache_ok_;
    cache_ok_ = eval(t, x, dx_.data(), scratch_);
    cache_valid_ = true;
    cache_mode_ = mode;
    cache_t_ = t;
    cache_x_.assign(x, x + n);
    return cache_ok_;
  }
  /// Starting guess for the normal forces after a change of mode.
  void guess(double Nl, double Nr, double Nextra) {
    memory_.N[0] = Nl;
    memory_.N[1] = Nr;
    memory_.N[2] = Nextra;
    memory_.contacts = 0;
  }
  ContactMode mode = ContactMode::single;
  long evaluations = 0, iterations = 0;

 private:
  const WheelsetModel& model_;
  const SimulationOptions& opt_;
  dynamics::GeometryLimits lim_;
  dynamics::NormalForceMemory memory_;
  Evaluation scratch_;
  std::vector<double> dx_;
  bool cache_valid_ = false, cache_ok_ = false;
  ContactMode cache_mode_ = ContactMode::single;
  double cache_t_ = 0;
  std::vector<double> cache_x_;
  double prev_t_ = 0;
  std::vector<double> prev_x_, prev_dx_, mid_x_ = std::vector<double>(9), mid_dx_ = std::vector<double>(9);
  Evaluation mid_;
};

}  // namespace

SimulationResult simulate(const WheelsetModel& model, const InitialState& initial, const SimulationOptions& opt,
                          const std::function<void(const Sample&)>& on_sample, const Monitor& monitor) {
  require_positive(opt.end_time, "simulation end time", "s");
  require_positive(opt.output_interval, "output interval", "s");
  const dynamics::GeometryLimits lim = model.geometry().limits();
  if (initial.y >= lim.climb_left || initial.y <= lim.climb_right)
    throw InputError(fmt::format("initial lateral displacement {} m is beyond the climb limits [{}, {}] m of the "
                                 "contact geometry", initial.y, lim.climb_right, lim.climb_left));

  WheelsetOde ode(model, opt);
  std::vector<double> x = initial_vector(model, initial);
  SimulationResult res;
  Sample sample;
  std::vector<double> dx(x.size());

  // The extrema of the summary, over every point of the solution the model is evaluated at.
  auto record = [&](const double* xs, const Evaluation& e) {
    res.max_abs_y = std::max(res.max_abs_y, std::abs(xs[dynamics::kY]));
    for (int i = 0; i < 2; ++i) {
      res.max_LV[i] = std::max(res.max_LV[i], e.LV[i]);
      res.min_N[i] = std::min(res.min_N[i], wheel_normal_force(e, i));
    }
  };
  std::string stop_reason;  // set when the monitor stops the run
  ode.observe = [&](double t, const double* xs, const Evaluation& e) {
    record(xs, e);
    if (!monitor) return true;
    std::optional<std::string> why = monitor(t, xs, e);
    if (why) stop_reason = std::move(*why);
    return !why;
  };
  // An output sample interpolated in a step that holds an event is written but not taken into the extrema
  // (in_extrema false): that step's interpolant spans the contact change (docs/outputs.md).
  auto emit = [&](double t, bool in_extrema = true) {
    sample.t = t;
    sample.x = x;
    if (!ode.eval(t, x.data(), dx.data(), sample.e)) return false;
    if (in_extrema) record(x.data(), sample.e);
    on_sample(sample);
    return true;
  };
  auto finish = [&](Termination why, double t, std::string message) {
    res.termination = why;
    res.t_end = t;
    res.message = std::move(message);
    res.evaluations = ode.evaluations;
    res.normal_iterations = ode.iterations;
    return res;
  };
  // Places wheel k's contact exactly at (or just beside) its jump at yf: side +1 the flange side (larger s y),
  // -1 the tread side, 0 on it.
  auto place_at = [&](int k, double yf, double side) {
    const double s = k == 0 ? 1.0 : -1.0;
    const double target = yf + side * s * 1e-9;
    for (int it = 0; it < 20; ++it) {
      const double miss = target - model.contact_position(k, x.data());
      x[dynamics::kY] += miss;
      if (std::abs(miss) < 1e-13) break;
    }
  };
  auto flange_onset = [&](int k) { return k == 0 ? lim.flange_onset_left : lim.flange_onset_right; };
  // The state at an event before its change, recorded and shown to the monitor. The root is located just past the
  // crossing, so at a contact jump (a wheel's contact within 1 um of one of its jumps, single contact) that state
  // already has the other side's contact without the impact: then only the state after the impact is seen.
  Evaluation at_event;
  auto observe_before_event = [&](double t) {
    if (!ode.eval(t, x.data(), dx.data(), at_event)) return true;
    if (ode.mode == ContactMode::single)
      for (int w : {0, 1}) {
        const double p = at_event.g.sample_y[w];
        if (std::abs(p - flange_onset(w)) < 1e-6) return true;
        for (double yj : lim.other_jumps[w])
          if (std::abs(p - yj) < 1e-6) return true;
      }
    return ode.observe(t, x.data(), at_event);
  };
  auto place = [&](int k, double side) { place_at(k, flange_onset(k), side); };
  // Wheel k moving outwards relative to its rail (towards its flange).
  auto outward = [&](int k) {
    const double s = k == 0 ? 1.0 : -1.0;
    const double yrd = model.config().rails.flexible ? x[k == 0 ? dynamics::kRailLd : dynamics::kRailRd] : 0.0;
    return s * (x[dynamics::kYd] - yrd) > 0;
  };
  // Crossing a jump without impulse: the contact moves to the side it is heading for, the velocities stay; the
  // kinetic energy changes with the constraint velocities (counted in impact_energy, negative when gained).
  auto cross_without_impulse = [&](int k, double yj, double t) {
    Evaluation before, after;
    place_at(k, yj, outward(k) ? -1.0 : +1.0);
    const bool ok_before = ode.eval(t, x.data(), dx.data(), before);
    place_at(k, yj, outward(k) ? +1.0 : -1.0);
    const bool ok_after = ode.eval(t, x.data(), dx.data(), after);
    if (ok_before && ok_after) res.impact_energy += before.energy - after.energy;
  };
  // The contact of wheel k jumps (tread <-> flange): plastic impact, then two-point contact if it holds.
  Evaluation probe;
  auto jump = [&](int k, double t) {
    const char* wheel = k == 0 ? "left" : "right";
    if (!model.config().contact.jump_impact) {  // (the caller records flange_contact_begin)
      if (!outward(k)) res.events.push_back({t, "flange_contact_end", wheel});
      cross_without_impulse(k, flange_onset(k), t);
      return;
    }
    place(k, 0.0);
    const dynamics::WheelsetModel::JumpImpact imp = model.jump_impact(k, x.data());
    res.impact_energy += imp.energy_lost;
    if (imp.tread_impulse_negative && imp.result == dynamics::WheelsetModel::JumpImpact::Result::two_point)
      ++res.hop_strikes;
    using R = dynamics::WheelsetModel::JumpImpact::Result;
    if (imp.result == R::tread) {
      ode.mode = ContactMode::single;
      place(k, -1.0);
      res.events.push_back({t, "flange_contact_end", wheel});
      return;
    }
    if (imp.result == R::flange) {
      ode.mode = ContactMode::single;
      place(k, +1.0);
      res.events.push_back({t, "tread_lift", wheel});
      return;
    }
    ode.mode = k == 0 ? ContactMode::two_point_left : ContactMode::two_point_right;
    ode.guess(0.5 * model.axle_load(), 0.5 * model.axle_load(), 0.25 * model.axle_load());
    res.events.push_back({t, "two_point_contact_begin", wheel});
    if (!ode.eval(t, x.data(), dx.data(), probe)) return;
    if (probe.contact[k].N <= 0) {  // the flange does not hold the wheelset: back on the tread
      ode.mode = ContactMode::single;
      place(k, -1.0);
      res.events.push_back({t, "flange_contact_end", wheel});
    } else if (probe.contact[2].N <= 0) {  // the tread lifts: flange-only contact, the wheel starts to climb
      ode.mode = ContactMode::single;
      place(k, +1.0);
      res.events.push_back({t, "tread_lift", wheel});
    }
  };

  if (!emit(0.0))
    throw InputError(fmt::format("the normal forces cannot be solved at the initial state (y = {} m, psi = {} rad)",
                                 initial.y, initial.psi));
  ode.start_step(0.0, x.data(), dx.data());
  Integrator integ(ode, opt.integrator, 0.0, x);
  long k = 1;
  double t = 0;
  for (;;) {
    const double tout = std::min(static_cast<double>(k) * opt.output_interval, opt.end_time);
    AdvanceResult r = integ.advance(tout, x);
    t = r.t;
    res.counts = integ.counts();
    if (r.status == AdvanceStatus::failure) {
      emit(t);
      return finish(Termination::integrator_failure, t, r.message);
    }
    if (r.status == AdvanceStatus::stopped) {
      emit(t);
      return finish(Termination::monitor, t, stop_reason);
    }
    if (r.status == AdvanceStatus::event) {
      const bool go_on = observe_before_event(t);
      auto fired = [&](int i) { return r.events[static_cast<std::size_t>(i)]; };
      for (int i : {4, 5}) {
        if (fired(i) <= 0) continue;
        const char* wheel = i == 4 ? "left" : "right";
        res.events.push_back({t, "wheel_climb", wheel});
        emit(t);
        return finish(Termination::wheel_climb, t,
                      fmt::format("the {} wheel's contact reached its flange crown (end of the contact table) at "
                                  "t = {:.6f} s", wheel, t));
      }
      if (ode.mode == ContactMode::single) {
        bool jumped = false;
        // A normal force jumps with the contact at y_f, so its root may be found a hair before u reaches y_f: a
        // root of N next to a jump is the jump.
        for (int w : {0, 1}) {
          const double yf = w == 0 ? lim.flange_onset_left : lim.flange_onset_right;
          const bool near_jump =
              (fired(0) != 0 || fired(1) != 0) && std::abs(model.contact_position(w, x.data()) - yf) < 1e-6;
          if (fired(2 + w) == 0 && !near_jump) continue;
          jumped = true;
          if (fired(2 + w) > 0) res.events.push_back({t, "flange_contact_begin", w == 0 ? "left" : "right"});
          jump(w, t);
        }
        // Other jumps (within the tread): plastic impact onto the contact on the other side, no two-point contact.
        int i_event = kEvents;
        for (int w : {0, 1})
          for (double yj : lim.other_jumps[w]) {
            if (ode.mode != ContactMode::single) break;
            const bool near_jump = fired(w) != 0 && std::abs(model.contact_position(w, x.data()) - yj) < 1e-6;
            if (fired(i_event++) == 0 && !near_jump) continue;
            jumped = true;
            ++res.tread_jumps;
            if (!model.config().contact.jump_impact) {
              cross_without_impulse(w, yj, t);
              continue;
            }
            place_at(w, yj, 0.0);
            const dynamics::WheelsetModel::JumpImpact imp = model.jump_impact(w, x.data(), yj, false);
            res.impact_energy += imp.energy_lost;
            place_at(w, yj, imp.result == dynamics::WheelsetModel::JumpImpact::Result::flange ? +1.0 : -1.0);
          }
        if (!jumped) {
          for (int i : {0, 1}) {
            if (fired(i) >= 0 || !opt.stop_on_wheel_lift) continue;
            const char* wheel = i == 0 ? "left" : "right";
            res.events.push_back({t, "wheel_lift", wheel});
            emit(t);
            return finish(Termination::wheel_lift, t,
                          fmt::format("the {} wheel's normal force reached zero at t = {:.6f} s", wheel, t));
          }
        }
      } else {
        const int kw = ode.mode == ContactMode::two_point_left ? 0 : 1;
        const char* wheel = kw == 0 ? "left" : "right";
        if (fired(1 - kw) < 0 && opt.stop_on_wheel_lift) {
          res.events.push_back({t, "wheel_lift", kw == 0 ? "right" : "left"});
          emit(t);
          return finish(Termination::wheel_lift, t,
                        fmt::format("the {} wheel's normal force reached zero at t = {:.6f} s", kw == 0 ? "right" : "left", t));
        }
        if (fired(kw) < 0) {  // flange force zero: back to tread contact
          res.events.push_back({t, "flange_contact_end", wheel});
          ode.mode = ContactMode::single;
          place(kw, -1.0);
        } else if (fired(6) < 0) {  // tread force zero: flange-only contact
          res.events.push_back({t, "tread_lift", wheel});
          ode.mode = ContactMode::single;
          place(kw, +1.0);
        }
      }
      // The state after the event. A normal force that the change of contact leaves negative is a lift now: its
      // root will not be seen (the event function starts below zero).
      if (!ode.eval(t, x.data(), dx.data(), at_event)) return finish(Termination::model_failure, t,
          fmt::format("the normal-force iteration failed after the contact change at t = {:.6f} s", t));
      if (opt.stop_on_wheel_lift) {
        const int first = ode.mode == ContactMode::two_point_right ? 0 : (ode.mode == ContactMode::two_point_left ? 1 : 0);
        const int last = ode.mode == ContactMode::single ? 1 : first;
        for (int w = first; w <= last; ++w) {
          const double Nw = wheel_normal_force(at_event, w);
          if (Nw >= 0) continue;
          const char* wheel = w == 0 ? "left" : "right";
          res.events.push_back({t, "wheel_lift", wheel});
          emit(t, false);  // (the force the contact would need: in the time series, not in the extrema)
          return finish(Termination::wheel_lift, t,
                        fmt::format("the {} wheel's normal force would be {:.1f} kN after the contact change at "
                                    "t = {:.6f} s: the wheel lifts", wheel, Nw / 1e3, t));
        }
      }
      if (!ode.observe(t, x.data(), at_event) || !go_on) {
        emit(t);
        return finish(Termination::monitor, t, stop_reason);
      }
      ode.start_step(t, x.data(), dx.data());
      integ.reset(t, x);
      continue;
    }
    if (!emit(t, !r.before_root))
      return finish(Termination::model_failure, t, "the normal-force iteration failed at an output time");
    if (t >= opt.end_time) return finish(Termination::end_time, t, "reached the end time");
    ++k;
  }
}

}  // namespace wheelset::solve
