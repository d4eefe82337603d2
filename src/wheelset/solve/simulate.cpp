#include "wheelset/solve/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"
#include "wheelset/core/interrupt.hpp"
#include "wheelset/core/spline.hpp"
#include "wheelset/solve/method_choice.hpp"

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
    case Termination::derailed: return "derailed";
    case Termination::interrupted: return "interrupted";
  }
  return "?";
}

std::vector<double> initial_vector(const WheelsetModel& model, const InitialState& s) {
  std::vector<double> x(static_cast<std::size_t>(model.state_size()), 0.0);
  // The initial state is relative to the rails at s = 0: on irregular track the wheelset starts displaced, yawed
  // and moving with the alignment there (as on the elastic contact, elastic_initial_vector).
  const dynamics::RailShift sh = model.rail_shift(0.0);
  const double slope = sh.ad / model.inputs().speed;
  x[dynamics::kY] = require_finite(s.y, "initial lateral displacement", "m") + sh.a;
  x[dynamics::kYd] = require_finite(s.yd, "initial lateral velocity", "m/s") + sh.ad;
  x[dynamics::kPsi] = require_finite(s.psi, "initial yaw", "rad") + slope;
  x[dynamics::kPsid] = require_finite(s.psid, "initial yaw rate", "rad/s");
  x[dynamics::kBeta] = require_finite(s.beta, "initial spin perturbation", "rad/s");
  return x;
}

namespace {

using dynamics::ContactAutomaton;
using dynamics::wheel_normal_force;

// The wheelset's contact automaton as an ODE system with witnesses: the right-hand side in the current contact
// mode, the witnesses as event functions, and a look at every accepted step for the extrema and the monitor.
class WheelsetOde final : public OdeSystem {
 public:
  WheelsetOde(const WheelsetModel& model, ContactAutomaton& a)
      : model_(model), a_(a), n_(model.state_size()), dx_(9), mid_x_(9), mid_dx_(9) {}
  int size() const override { return n_; }
  bool rhs(double t, const double* x, double* dxdt) override {
    const bool ok = cached_eval(t, x);
    std::copy(dx_.begin(), dx_.begin() + n_, dxdt);
    return ok;
  }
  int num_events() const override { return a_.num_witnesses(); }
  void events(double t, const double* x, double* g) override {
    const bool ok = cached_eval(t, x);
    a_.witnesses(t, x, ok, scratch_, g);
  }
  /// After every accepted step: its midpoint, on the cubic Hermite interpolant of the states and derivatives at
  /// the step's ends (evaluated aside, so that the integration does not see it), then its end, whose evaluation is
  /// the one the event functions just used.
  bool accepted(double t, const double* x) override {
    if (!cached_eval(t, x)) return true;  // (not reached: the step's end was evaluated for the events)
    bool go_on = true;
    if (t > prev_t_) {
      const double h = t - prev_t_, tm = prev_t_ + 0.5 * h;
      // The largest |y| inside the step (no evaluation): with long steps (an implicit method at low speed) the ends
      // and the midpoint missed the peak by up to 0.16 um.
      const int y = dynamics::kY;
      peak_abs_y =
          std::max(peak_abs_y, core::hermite3_interior_max_abs(prev_x_[y], h * prev_dx_[y], x[y], h * dx_[y]));
      for (int i = 0; i < n_; ++i) mid_x_[i] = 0.5 * (prev_x_[i] + x[i]) + 0.125 * h * (prev_dx_[i] - dx_[i]);
      ++aside_evaluations;
      if (a_.evaluate_aside(tm, mid_x_.data(), mid_dx_.data(), mid_)) go_on = observe(tm, mid_x_.data(), mid_);
    }
    start_step(t, x, dx_.data(), scratch_);
    return observe(t, x, scratch_) && go_on;
  }
  /// A step whose ends lie on the held branches (single contact) but whose contact positions, on the cubic Hermite
  /// of their values and rates at the ends, leave a branch inside it has stepped over a contact jump and back (a
  /// grazing strike; the event functions see no sign change): taken back and tried again ending where the
  /// position lies furthest beyond the jump, so that its event is located. The rates are those of u_k = y - a -
  /// y_rk (on flexible rails the contact position's own rate differs by the roll's share: a screen, not exact).
  double retry_step(double t, const double* x) override {
    const dynamics::HeldBranches* held = a_.held();
    if (held == nullptr || !(t > prev_t_) || !cached_eval(t, x)) return 0;
    const double h = t - prev_t_;
    double s_retry = 1;
    for (int k = 0; k < 2; ++k) {
      const double lo = held->lo[k], hi = held->hi[k];
      const double p0 = prev_p_[k], p1 = scratch_.g.sample_y[k];
      if (!(p0 > lo && p0 < hi && p1 > lo && p1 < hi)) continue;
      const double v0 = h * position_rate(k, prev_t_, prev_x_.data()), v1 = h * position_rate(k, t, x);
      // p(s) on s in [0, 1] (core::hermite3 with slopes v0, v1) and its extremes.
      auto p = [&](double s) { return core::hermite3(s, 0, 1, p0, v0, p1, v1).f; };
      double roots[2];
      const int n = core::hermite3_stationary(p0, v0, p1, v1, roots);
      for (int i = 0; i < n; ++i)
        if (roots[i] < s_retry && (p(roots[i]) <= lo || p(roots[i]) >= hi)) s_retry = roots[i];
    }
    return s_retry < 1 ? s_retry * h : 0.0;
  }
  /// On irregular track, no step spans a dip of the rails the normal forces follow unseen (a wheel lift of a few
  /// milliseconds between two step ends): WheelsetModel::track_step.
  double max_step(double t, const double* /*x*/) override { return model_.track_step(t); }
  /// The start of the next step (after an accepted step, and after an event's change of state), evaluated in e.
  void start_step(double t, const double* x, const double* dx, const Evaluation& e) {
    prev_t_ = t;
    prev_x_.assign(x, x + n_);
    prev_dx_.assign(dx, dx + n_);
    prev_p_[0] = e.g.sample_y[0];
    prev_p_[1] = e.g.sample_y[1];
  }
  /// Sees every accepted step (set by simulate); returns false to stop.
  std::function<bool(double, const double*, const Evaluation&)> observe;
  long aside_evaluations = 0;
  double peak_abs_y = 0;  // the largest |y| inside the accepted steps (accepted())

 private:
  /// ARKODE evaluates the events and the right-hand side at the same (t, x) after each step (the root check and
  /// the next step's first stage or the dense output): one evaluation serves both.
  bool cached_eval(double t, const double* x) {
    if (cache_valid_ && a_.mode() == cache_mode_ && t == cache_t_ && std::equal(x, x + n_, cache_x_.begin()))
      return cache_ok_;
    cache_ok_ = a_.evaluate(t, x, dx_.data(), scratch_);
    cache_valid_ = true;
    cache_mode_ = a_.mode();
    cache_t_ = t;
    cache_x_.assign(x, x + n_);
    return cache_ok_;
  }
  // The rate of wheel k's contact position, that of u_k = y - a - y_rk.
  double position_rate(int k, double t, const double* x) const {
    const double rail = model_.config().rails.flexible ? x[k == 0 ? dynamics::kRailLd : dynamics::kRailRd] : 0.0;
    return x[dynamics::kYd] - model_.rail_shift(t).ad - rail;
  }
  const WheelsetModel& model_;
  ContactAutomaton& a_;
  int n_;
  Evaluation scratch_, mid_;
  std::vector<double> dx_, mid_x_, mid_dx_, prev_x_, prev_dx_, cache_x_;
  double prev_t_ = 0, cache_t_ = 0, prev_p_[2] = {0, 0};
  bool cache_valid_ = false, cache_ok_ = false;
  dynamics::ContactMode cache_mode_ = dynamics::ContactMode::single;
};

Termination termination_of(ContactAutomaton::Reset::Stop s) {
  return s == ContactAutomaton::Reset::Stop::wheel_climb ? Termination::wheel_climb : Termination::wheel_lift;
}

}  // namespace

SimulationResult simulate(const WheelsetModel& model, const InitialState& initial, const SimulationOptions& opt,
                          const std::function<void(const Sample&)>& on_sample, const Monitor& monitor) {
  require_positive(opt.end_time, "simulation end time", "s");
  require_positive(opt.output_interval, "output interval", "s");
  const dynamics::GeometryLimits lim = model.geometry().limits();
  if (initial.y >= lim.climb_left || initial.y <= lim.climb_right)
    throw InputError(fmt::format("initial lateral displacement {} m is beyond the climb limits [{}, {}] m of the "
                                 "contact geometry", initial.y, lim.climb_right, lim.climb_left));

  ContactAutomaton automaton(model, {opt.stop_on_wheel_lift, opt.stop_on_climb});
  WheelsetOde ode(model, automaton);
  std::vector<double> x = initial_vector(model, initial);
  automaton.hold(0.0, x.data());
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
  std::string stop_reason;  // set when the monitor or a stop request (SIGINT, SIGTERM) stops the run
  bool interrupted = false;
  ode.observe = [&](double t, const double* xs, const Evaluation& e) {
    record(xs, e);
    if (core::stop_signal() != 0) {
      interrupted = true;
      stop_reason = core::stop_message();
      return false;
    }
    if (!monitor) return true;
    std::optional<std::string> why = monitor(t, xs, e);
    if (why) stop_reason = std::move(*why);
    return !why;
  };
  // in_extrema false: a sample written but not taken into the extrema (a wheel lift's, docs/outputs.md).
  auto emit = [&](double t, bool in_extrema = true) {
    sample.t = t;
    sample.x = x;
    if (!automaton.evaluate(t, x.data(), dx.data(), sample.e)) return false;
    if (in_extrema) record(x.data(), sample.e);
    on_sample(sample);
    return true;
  };
  auto finish = [&](Termination why, double t, std::string message) {
    res.termination = why;
    res.t_end = t;
    res.message = std::move(message);
    res.events = automaton.events();
    res.impact_energy = automaton.impact_energy();
    res.tread_jumps = automaton.tread_jumps();
    res.zeno_strikes = automaton.zeno_strikes();
    res.max_hop = automaton.max_hop();
    res.evaluations = automaton.evaluations() + ode.aside_evaluations;
    res.max_abs_y = std::max(res.max_abs_y, ode.peak_abs_y);
    res.normal_iterations = automaton.iterations();
    return res;
  };
  // The state at an event before its change (at a contact jump on the branch held before it), recorded and shown
  // to the monitor.
  Evaluation at_event;
  auto observe_before_event = [&](double t) {
    if (!automaton.evaluate(t, x.data(), dx.data(), at_event)) return true;
    return ode.observe(t, x.data(), at_event);
  };

  if (!emit(0.0))
    throw InputError(fmt::format("the normal forces cannot be solved at the initial state (y = {} m, psi = {} rad)",
                                 initial.y, initial.psi));
  ode.start_step(0.0, x.data(), dx.data(), sample.e);
  Evaluation aside;  // "auto": the stiffness at the initial state, evaluated aside (the normal-force memory untouched)
  const IntegratorOptions integration = resolve_method(
      opt.integrator,
      [&](const double* xs, double* dxs) {
        ++ode.aside_evaluations;
        return automaton.evaluate_aside(0.0, xs, dxs, aside);
      },
      x, res.stiffness_ratio);
  res.method = integration.method;
  Integrator integ(ode, integration, 0.0, x);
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
      return finish(interrupted ? Termination::interrupted : Termination::monitor, t, stop_reason);
    }
    if (r.status == AdvanceStatus::event) {
      const bool go_on = observe_before_event(t);
      const ContactAutomaton::Reset reset = automaton.on_event(t, x, r.events);
      if (reset.stop != ContactAutomaton::Reset::Stop::none) {
        // A strike that lifts a wheel leaves velocities the rigid constraint cannot carry: the sample is written,
        // its forces are not taken into the extrema.
        emit(t, reset.stop != ContactAutomaton::Reset::Stop::wheel_lift);
        return finish(termination_of(reset.stop), t, reset.message);
      }
      // The state after the event, in its new contact mode.
      if (!automaton.evaluate(t, x.data(), dx.data(), at_event))
        return finish(Termination::model_failure, t,
                      fmt::format("the normal-force iteration failed after the contact change at t = {:.6f} s", t));
      const ContactAutomaton::Reset after = automaton.after_reset(t, at_event);
      if (after.stop != ContactAutomaton::Reset::Stop::none) {
        emit(t, false);  // (the force the contact would need: in the time series, not in the extrema)
        return finish(termination_of(after.stop), t, after.message);
      }
      if (!ode.observe(t, x.data(), at_event) || !go_on) {
        emit(t);
        return finish(interrupted ? Termination::interrupted : Termination::monitor, t, stop_reason);
      }
      ode.start_step(t, x.data(), dx.data(), at_event);
      integ.reset(t, x);
      continue;
    }
    if (!emit(t))
      return finish(Termination::model_failure, t, "the normal-force iteration failed at an output time");
    if (t >= opt.end_time) return finish(Termination::end_time, t, "reached the end time");
    ++k;
  }
}

}  // namespace wheelset::solve
