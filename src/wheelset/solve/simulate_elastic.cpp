#include "wheelset/solve/simulate_elastic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wheelset/core/error.hpp"
#include "wheelset/core/interrupt.hpp"
#include "wheelset/core/spline.hpp"
#include "wheelset/solve/method_choice.hpp"
#include "wheelset/solve/nonlinear.hpp"

namespace wheelset::solve {

using dynamics::ElasticEvaluation;
using dynamics::ElasticModel;
using dynamics::EventKind;

std::vector<double> elastic_rest_state(const ElasticModel& model, double y, double psi, double beta, bool solve_spin) {
  std::vector<double> x(static_cast<std::size_t>(model.state_size()), 0.0), dx(x.size());
  x[dynamics::eY] = require_finite(y, "initial lateral displacement", "m");
  x[dynamics::ePsi] = require_finite(psi, "initial yaw", "rad");
  x[dynamics::eBeta] = require_finite(beta, "initial spin perturbation", "rad/s");
  // The starting guess: both lowest gaps closed, then 0.1 mm deeper (each against its rail, irregularities at s = 0
  // included).
  const geometry::GapSearch& gaps = model.gaps();
  const track::RailOffset rl = model.track().rail(0, 0.0), rr = model.track().rail(1, 0.0);
  const geometry::WheelGap gl = gaps.find(core::Side::left, {y - rl.y, model.nominal_radius() - rl.z, 0, psi});
  const geometry::WheelGap gr = gaps.find(core::Side::right, {y - rr.y, model.nominal_radius() - rr.z, 0, psi});
  if (gl.count == 0 || gr.count == 0)
    throw InputError(fmt::format("the wheelset at y = {} m, psi = {} rad is off its rails' profiles", y, psi));
  const geometry::GapPoint &L = gl.point[0], &R = gr.point[0];
  const double phi0 = (R.gap - L.gap) / (L.Y - R.Y);
  const double W = model.axle_load(), m = model.config().inertia.mass, Ix = model.config().inertia.roll_inertia;
  const double Iy = model.config().inertia.spin_inertia, r0 = model.nominal_radius();
  const int n = solve_spin ? 3 : 2;
  Eigen::VectorXd u(n);
  u(0) = -0.5 * (L.gap + R.gap) - 1e-4;
  u(1) = phi0;
  if (solve_spin) u(2) = beta;
  ElasticEvaluation e;
  auto F = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r) {
    x[dynamics::eZ] = v(0);
    x[dynamics::ePhi] = v(1);
    if (solve_spin) x[dynamics::eBeta] = v(2);
    if (!model.evaluate(0.0, x.data(), dx.data(), e)) return false;
    r.resize(n);
    r(0) = m * e.zdd / W;
    r(1) = Ix * e.phidd / (W * 0.75);
    if (solve_spin) r(2) = Iy * e.betad / (W * r0);
    return true;
  };
  NewtonOptions o;
  o.step = Eigen::VectorXd::Constant(n, 1e-8);
  if (solve_spin) o.step(2) = 1e-6;
  o.tolerance = 1e-10;
  const SolverSummary s = solve_nonlinear(F, u, o);
  if (!s.converged())
    throw InputError(fmt::format("no rest state on the elastic contacts at y = {} m, psi = {} rad: {}", y, psi,
                                 s.message));
  F(u, o.step);  // x at the solution
  return x;
}

std::vector<double> elastic_initial_vector(const ElasticModel& model, const InitialState& s) {
  // The initial state is relative to the rails at s = 0: on irregular track the wheelset starts displaced, yawed
  // and moving with the rails' mean (alignment) there.
  const track::RailOffset rl = model.track().rail(0, 0.0), rr = model.track().rail(1, 0.0);
  const double a = 0.5 * (rl.y + rr.y), da = 0.5 * (rl.dy + rr.dy), V = model.inputs().speed;
  std::vector<double> x = elastic_rest_state(model, require_finite(s.y, "initial lateral displacement", "m") + a,
                                             require_finite(s.psi, "initial yaw", "rad") + da, s.beta);
  x[dynamics::eYd] = require_finite(s.yd, "initial lateral velocity", "m/s") + V * da;
  x[dynamics::ePsid] = require_finite(s.psid, "initial yaw rate", "rad/s");
  return x;
}

namespace {

// The witnesses, in this order: each wheel's lowest gap / 1 mm (rising: lift; falling: landing), its flange patch
// beyond the maximum flange angle (m; -1 mm without a flange patch), its flange crown above the rail-top plane (m).
constexpr int kWitnesses = 6;

class ElasticOde final : public OdeSystem {
 public:
  explicit ElasticOde(const ElasticModel& m) : model_(m), n_(m.state_size()), dx_(static_cast<std::size_t>(n_)) {}
  int size() const override { return n_; }
  bool rhs(double t, const double* x, double* dxdt) override {
    const bool ok = cached(t, x);
    std::copy(dx_.begin(), dx_.end(), dxdt);
    return ok;
  }
  int num_events() const override { return kWitnesses; }
  void events(double t, const double* x, double* g) override {
    // Where the model cannot be evaluated (the step fails and is retried), the last values stand: no false root.
    if (cached(t, x))
      for (int i = 0; i < 2; ++i) {
        last_g_[i] = e_.height[i] / 1e-3;
        last_g_[2 + i] = std::isnan(e_.flange_t[i]) ? -1e-3 : model_.max_angle_t(i) - e_.flange_t[i];
        last_g_[4 + i] = e_.tip_height[i];
      }
    std::copy(last_g_, last_g_ + kWitnesses, g);
  }
  bool accepted(double t, const double* x) override {
    if (!cached(t, x)) return true;
    if (const double h = t - prev_t_; h > 0)  // the largest |y| inside the step
      peak_abs_y = std::max(peak_abs_y, core::hermite3_interior_max_abs(prev_y_, h * prev_v_, x[dynamics::eY],
                                                                        h * dx_[dynamics::eY]));
    start_step(t, x, dx_.data());
    return observe(t, x, e_);
  }
  /// The start of the next step (the initial state, an accepted step's end, an event): its y and rate.
  void start_step(double t, const double* x, const double* dx) {
    prev_t_ = t;
    prev_y_ = x[dynamics::eY];
    prev_v_ = dx[dynamics::eY];
  }
  /// Sees every accepted step; returns false to stop.
  std::function<bool(double, const double*, const ElasticEvaluation&)> observe;
  long evaluations = 0;
  double peak_abs_y = 0;  // the largest |y| inside the accepted steps

 private:
  bool cached(double t, const double* x) {
    if (valid_ && t == t_ && std::equal(x, x + n_, x_.begin())) return ok_;
    ok_ = model_.evaluate(t, x, dx_.data(), e_);
    ++evaluations;
    valid_ = true;
    t_ = t;
    x_.assign(x, x + n_);
    return ok_;
  }
  const ElasticModel& model_;
  int n_;
  ElasticEvaluation e_;
  double last_g_[kWitnesses] = {-1, -1, -1e-3, -1e-3, -1, -1};
  std::vector<double> dx_, x_;
  double prev_t_ = 0, prev_y_ = 0, prev_v_ = 0;
  double t_ = 0;
  bool valid_ = false, ok_ = false;
};

}  // namespace

ElasticResult simulate_elastic(const ElasticModel& model, const std::vector<double>& x0,
                               const SimulationOptions& opt,
                               const std::function<void(const ElasticSample&)>& on_sample,
                               const ElasticMonitor& monitor) {
  require_positive(opt.end_time, "simulation end time", "s");
  require_positive(opt.output_interval, "output interval", "s");
  WHEELSET_ASSERT(static_cast<int>(x0.size()) == model.state_size());
  ElasticOde ode(model);
  std::vector<double> x = x0, dx(x.size());
  ElasticResult res;
  ElasticEvaluation aside;
  const IntegratorOptions integration = resolve_method(
      opt.integrator,
      [&](const double* xs, double* dxs) {
        ++ode.evaluations;
        return model.evaluate(0.0, xs, dxs, aside);
      },
      x, res.stiffness_ratio);
  res.method = integration.method;
  Integrator integ(ode, integration, 0.0, x);
  ElasticSample sample;
  bool flying[2] = {false, false};
  double lift_t[2] = {0, 0}, flight_max[2] = {0, 0};
  const double V = model.inputs().speed;

  auto record = [&](const double* xs, const ElasticEvaluation& e) {
    res.max_abs_y = std::max(res.max_abs_y, std::abs(xs[dynamics::eY]));
    for (int i = 0; i < 2; ++i) {
      res.max_LV[i] = std::max(res.max_LV[i], e.LV[i]);
      res.min_N[i] = std::min(res.min_N[i], e.N[i]);
      if (flying[i]) flight_max[i] = std::max(flight_max[i], e.height[i]);
    }
    for (int k = 0; k < e.patches; ++k)
      res.max_penetration = std::max(res.max_penetration, e.patch[static_cast<std::size_t>(k)].penetration);
    if (e.non_hertzian > 0) ++res.non_hertzian;
  };
  std::string stop_reason;  // set when the monitor or a stop request (SIGINT, SIGTERM) stops the run
  bool interrupted = false;
  ode.observe = [&](double t, const double* xs, const ElasticEvaluation& e) {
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
  auto emit = [&](double t) {
    sample.t = t;
    sample.x = x;
    ++ode.evaluations;
    if (!model.evaluate(t, x.data(), dx.data(), sample.e)) return false;
    record(x.data(), sample.e);
    on_sample(sample);
    return true;
  };
  auto finish = [&](Termination why, double t, std::string message) {
    res.termination = why;
    res.t_end = t;
    res.message = std::move(message);
    res.counts = integ.counts();
    res.evaluations = ode.evaluations;
    res.max_abs_y = std::max(res.max_abs_y, ode.peak_abs_y);
    for (int i = 0; i < 2; ++i) {
      if (flying[i]) res.flight_time[i] += t - lift_t[i];
      res.max_height[i] = std::max(res.max_height[i], flight_max[i]);
    }
    return res;
  };
  auto event = [&](double t, EventKind kind, int wheel) {
    res.events.push_back({t, kind, core::side_of(wheel)});
    return &res.events.back();
  };

  if (!emit(0.0)) throw InputError("the elastic model cannot be evaluated at the initial state");
  ode.start_step(0.0, x.data(), dx.data());
  for (int i = 0; i < 2; ++i) {
    flying[i] = sample.e.height[i] > 0;
    lift_t[i] = 0;
  }
  long k = 1;
  for (;;) {
    const double tout = std::min(static_cast<double>(k) * opt.output_interval, opt.end_time);
    const AdvanceResult r = integ.advance(tout, x);
    const double t = r.t;
    if (r.status == AdvanceStatus::failure) {
      emit(t);
      return finish(Termination::integrator_failure, t, r.message);
    }
    if (r.status == AdvanceStatus::stopped) {
      emit(t);
      return finish(interrupted ? Termination::interrupted : Termination::monitor, t, stop_reason);
    }
    if (r.status == AdvanceStatus::event) {
      ElasticEvaluation e;
      ++ode.evaluations;
      if (!model.evaluate(t, x.data(), dx.data(), e)) {
        return finish(Termination::model_failure, t, "the elastic model failed at an event");
      }
      record(x.data(), e);
      ode.start_step(t, x.data(), dx.data());
      for (int i = 0; i < 2; ++i) {
        const int lift = r.events[static_cast<std::size_t>(i)];
        if (lift > 0 && !flying[i]) {
          flying[i] = true;
          lift_t[i] = t;
          flight_max[i] = 0;
          event(t, EventKind::wheel_lift, i);
        } else if (lift < 0 && flying[i]) {
          flying[i] = false;
          dynamics::ContactEvent* ev = event(t, EventKind::wheel_land, i);
          ev->height = flight_max[i];
          ev->duration = t - lift_t[i];
          res.flight_time[i] += t - lift_t[i];
          res.max_height[i] = std::max(res.max_height[i], flight_max[i]);
        }
        if (r.events[static_cast<std::size_t>(2 + i)] > 0) event(t, EventKind::flange_climb, i);
      }
      for (int i = 0; i < 2; ++i)
        if (r.events[static_cast<std::size_t>(4 + i)] > 0) {
          event(t, EventKind::derailed, i);
          emit(t);
          return finish(
              Termination::derailed, t,
              fmt::format("the {} wheel's flange crown rose above the rail top at t = {:.6f} s, {:.3f} m travelled",
                          core::to_string(core::side_of(i)), t, V * t));
        }
      continue;  // nothing changes at these events: the integration goes on
    }
    if (!emit(t)) {
      return finish(Termination::model_failure, t, "the elastic model failed at an output time");
    }
    if (t >= opt.end_time) {
      return finish(Termination::end_time, t, "reached the end time");
    }
    ++k;
  }
}

}  // namespace wheelset::solve
