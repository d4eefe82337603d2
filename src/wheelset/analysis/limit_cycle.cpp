#include "wheelset/analysis/limit_cycle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace wheelset::analysis {

std::string_view outcome_name(CycleOutcome o) {
  switch (o) {
    case CycleOutcome::limit_cycle: return "limit_cycle";
    case CycleOutcome::decay: return "decay";
    case CycleOutcome::growth: return "growth";
    case CycleOutcome::irregular: return "irregular";
    case CycleOutcome::wheel_lift: return "wheel_lift";
    case CycleOutcome::wheel_climb: return "wheel_climb";
    case CycleOutcome::derailed: return "derailed";
    case CycleOutcome::not_settled: return "not_settled";
    case CycleOutcome::failure: return "failure";
    case CycleOutcome::interrupted: return "interrupted";
  }
  return "?";
}

bool sustained(CycleOutcome o) {
  return o == CycleOutcome::limit_cycle || o == CycleOutcome::growth || o == CycleOutcome::irregular ||
         o == CycleOutcome::not_settled;
}

namespace {

// The cubic Hermite interpolant through (0, y0, h d0) and (1, y1, h d1) at s in [0, 1], and its derivative.
struct Hermite {
  double y0, y1, m0, m1;  // m = h y'
  double value(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * m1;
  }
  double slope(double s) const {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * (y0 - y1) + (3 * s2 - 4 * s + 1) * m0 + (3 * s2 - 2 * s) * m1;
  }
};

// A root of f on [0, 1] where f(0) and f(1) differ in sign (bisection: called once per peak or crossing).
template <class F>
double bisect(F f) {
  double a = 0, b = 1;
  const bool fa_negative = f(0.0) < 0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) < 0) == fa_negative ? a : b) = m;
  }
  return 0.5 * (a + b);
}

double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

}  // namespace

bool CycleDetector::add(double t, double y, double yd) {
  recent_abs_ = std::max(recent_abs_, std::abs(y));
  if (n_++ == 0 || t <= t0_) {  // the first point, or the same time again (after an event's change of state)
    if (n_ == 1) {
      seek_max_ = yd >= 0;
      cand_ = y;
    } else if (seek_max_ ? y > cand_ : y < cand_) {
      cand_ = y;
    }
    t0_ = t, y0_ = y, d0_ = yd;
    return false;
  }
  const double h = t - t0_;
  const Hermite c{y0_, y, h * d0_, h * yd};
  // The extreme value of this interval on the current swing: its end, or a turning point inside it.
  double ext = y;
  if (seek_max_ ? (d0_ > 0 && yd <= 0) : (d0_ < 0 && yd >= 0)) {
    const double v = c.value(bisect([&](double u) { return c.slope(u); }));
    if (seek_max_ ? v > ext : v < ext) ext = v;
  }
  if (seek_max_ ? ext > cand_ : ext < cand_) cand_ = ext;
  // A swing ends when the motion has turned back by the hysteresis (absolute, and relative to the last swing).
  const double back = std::max(opt_.hysteresis,
                               have_max_ && have_min_ ? opt_.relative_hysteresis * 0.5 * (last_max_ - last_min_) : 0.0);
  if (seek_max_ && y < cand_ - back) {
    last_max_ = cand_;
    have_max_ = true;
    seek_max_ = false;
    cand_ = y;
  } else if (!seek_max_ && y > cand_ + back) {
    last_min_ = cand_;
    have_min_ = true;
    seek_max_ = true;
    cand_ = y;
    if (have_max_) {
      midline_ = 0.5 * (last_max_ + last_min_);
      armed_ = true;
    }
  }
  bool completed = false;
  if (armed_ && y0_ < midline_ && y >= midline_) {
    const double s = bisect([&](double u) { return c.value(u) - midline_; });
    const double tc = t0_ + s * h;
    armed_ = false;
    if (last_cross_ >= 0) {
      cycles_.push_back({tc, 0.5 * (last_max_ - last_min_), midline_, tc - last_cross_});
      completed = true;
      recent_abs_ = std::abs(y);
    }
    last_cross_ = tc;
  }
  t0_ = t, y0_ = y, d0_ = yd;
  if (completed && !decided_) check();
  return completed;
}

// The limit cycle that closes after p oscillations, if the last cycles show one (outcome not_settled otherwise):
// for each of its p phases, the last `repeats` + 1 cycles of that phase agree in amplitude, period and offset to
// the tolerance (relative to the largest amplitude and period).
CycleVerdict CycleDetector::repeating(int p) const {
  CycleVerdict v;
  const auto n = static_cast<int>(cycles_.size());
  const int need = p * (opt_.repeats + 1);
  if (n < need || cycles_.back().t < opt_.min_time) return v;
  double a_max = 0, t_max = 0, a_sum = 0, t_sum = 0, a_lo = 1e300, a_hi = 0;
  for (int k = n - need; k < n; ++k) {
    a_max = std::max(a_max, cycles_[static_cast<std::size_t>(k)].amplitude);
    t_max = std::max(t_max, cycles_[static_cast<std::size_t>(k)].period);
  }
  if (a_max < opt_.decay_amplitude) return v;
  for (int r = 0; r < p; ++r) {
    std::vector<double> a, T, c;
    for (int i = 0; i <= opt_.repeats; ++i) {
      const Cycle& cy = cycles_[static_cast<std::size_t>(n - 1 - r - p * i)];
      a.push_back(cy.amplitude);
      T.push_back(cy.period);
      c.push_back(cy.offset);
    }
    if (spread(a) > opt_.tolerance * a_max || spread(T) > opt_.tolerance * t_max ||
        spread(c) > opt_.tolerance * a_max)
      return v;
  }
  for (int k = n - p; k < n; ++k) {
    const Cycle& cy = cycles_[static_cast<std::size_t>(k)];
    a_sum += cy.amplitude;
    t_sum += cy.period;
    a_lo = std::min(a_lo, cy.amplitude);
    a_hi = std::max(a_hi, cy.amplitude);
  }
  v.outcome = CycleOutcome::limit_cycle;
  v.amplitude = a_sum / p;
  v.amplitude_min = a_lo;
  v.amplitude_max = a_hi;
  v.frequency = p / t_sum;
  v.period_cycles = p;
  v.message = fmt::format("{} repeats {} times: amplitude, period and offset agree within {:g} %",
                          p == 1 ? std::string("the cycle") : fmt::format("a {}-oscillation cycle", p), opt_.repeats,
                          100 * opt_.tolerance);
  return v;
}

void CycleDetector::check() {
  for (int p = 1; p <= opt_.max_period_cycles; ++p) {
    CycleVerdict v = repeating(p);
    if (v.outcome == CycleOutcome::limit_cycle) {
      verdict_ = std::move(v);
      decided_ = true;
      return;
    }
  }
  // Decay: the amplitude fell in each of the last `repeats` cycles and is now below the threshold.
  const Cycle& last = cycles_.back();
  if (last.t < opt_.min_time || last.amplitude >= opt_.decay_amplitude || !monotone(-1)) return;
  verdict_.outcome = CycleOutcome::decay;
  verdict_.amplitude = last.amplitude;
  verdict_.frequency = 1.0 / last.period;
  verdict_.message = fmt::format("the amplitude fell in each of the last {} cycles to {:.3g} m, below {:g} m",
                                 opt_.repeats, last.amplitude, opt_.decay_amplitude);
  decided_ = true;
}

// Whether the amplitude rose (sign +1) or fell (-1) in each of the last `repeats` cycles.
bool CycleDetector::monotone(int sign) const {
  const auto n = static_cast<int>(cycles_.size());
  if (n < opt_.repeats + 1) return false;
  for (int k = n - opt_.repeats; k < n; ++k)
    if (sign * (cycles_[static_cast<std::size_t>(k)].amplitude - cycles_[static_cast<std::size_t>(k - 1)].amplitude) <= 0)
      return false;
  return true;
}

// How often the amplitude or the period of the last irregular_cycles cycles turns from rising to falling or back
// (changes within the tolerance do not count): a transient that settles onto a cycle turns at most once.
int CycleDetector::turns() const {
  const auto n = static_cast<int>(cycles_.size());
  const int first = std::max(1, n - opt_.irregular_cycles);
  int turns = 0;
  for (auto get : {+[](const Cycle& c) { return c.amplitude; }, +[](const Cycle& c) { return c.period; }}) {
    double scale = 0;
    for (int k = first - 1; k < n; ++k) scale = std::max(scale, get(cycles_[static_cast<std::size_t>(k)]));
    int last_sign = 0, count = 0;
    for (int k = first; k < n; ++k) {
      const double d = get(cycles_[static_cast<std::size_t>(k)]) - get(cycles_[static_cast<std::size_t>(k - 1)]);
      if (std::abs(d) <= opt_.tolerance * scale) continue;
      const int sign = d > 0 ? 1 : -1;
      if (last_sign != 0 && sign != last_sign) ++count;
      last_sign = sign;
    }
    turns = std::max(turns, count);
  }
  return turns;
}

CycleVerdict CycleDetector::verdict() const {
  if (decided_) return verdict_;
  CycleVerdict v;
  std::vector<const Cycle*> late;  // the cycles that end after min_time
  for (const Cycle& c : cycles_)
    if (c.t >= opt_.min_time) late.push_back(&c);
  if (cycles_.empty()) {
    if (n_ > 0 && t0_ >= opt_.min_time && recent_abs_ < opt_.decay_amplitude) {
      v.outcome = CycleOutcome::decay;
      v.message = fmt::format("no oscillation, and |y| stayed below {:g} m for {:g} s", opt_.decay_amplitude, t0_);
    } else {
      v.message = "no complete oscillation";
    }
    return v;
  }
  const Cycle& last = cycles_.back();
  v.amplitude = last.amplitude;
  v.frequency = 1.0 / last.period;
  v.amplitude_min = 1e300;
  for (const Cycle* c : late) {
    v.amplitude_min = std::min(v.amplitude_min, c->amplitude);
    v.amplitude_max = std::max(v.amplitude_max, c->amplitude);
  }
  if (late.empty()) v.amplitude_min = v.amplitude_max = last.amplitude;
  if (monotone(+1)) {
    v.outcome = CycleOutcome::growth;
    v.message = fmt::format("the amplitude rose in each of the last {} cycles, to {:.4g} m", opt_.repeats, last.amplitude);
  } else if (monotone(-1)) {
    v.message = fmt::format("still decaying: the amplitude fell in each of the last {} cycles, to {:.4g} m (decay "
                            "below {:g} m)", opt_.repeats, last.amplitude, opt_.decay_amplitude);
  } else if (static_cast<int>(late.size()) >= opt_.irregular_cycles && turns() >= 2) {
    v.outcome = CycleOutcome::irregular;
    v.message = fmt::format("{} cycles after {:g} s neither repeat (within {:g} %, up to {} oscillations) nor rise "
                            "or fall steadily (their amplitude or period turns back and forth): amplitudes {:.4g} to "
                            "{:.4g} m", late.size(), opt_.min_time,
                            100 * opt_.tolerance, opt_.max_period_cycles, v.amplitude_min, v.amplitude_max);
  } else if (static_cast<int>(late.size()) >= opt_.irregular_cycles) {
    v.message = fmt::format("settling: the last cycles do not repeat within {:g} % yet, and their amplitude and period "
                            "turn back and forth less than twice", 100 * opt_.tolerance);
  } else {
    v.message = fmt::format("{} cycles after {:g} s: too few to classify (irregular needs {})", late.size(),
                            opt_.min_time, opt_.irregular_cycles);
  }
  return v;
}

namespace {

// What the classification needs from the end of a run, of either model.
struct RunEnd {
  solve::Termination termination = solve::Termination::end_time;
  double t_end = 0, max_abs_y = 0, max_LV = 0;
  int flange_strikes = 0;
  std::string message;
};

void classify(LimitCycleResult& r, const CycleDetector& det, const RunEnd& end) {
  r.time = end.t_end;
  r.max_abs_y = end.max_abs_y;
  r.max_LV = end.max_LV;
  r.flange_strikes = end.flange_strikes;
  r.message = end.message;
  r.cycles = det.cycles();
  r.verdict = det.verdict();
  switch (end.termination) {
    case solve::Termination::wheel_lift: r.verdict.outcome = CycleOutcome::wheel_lift; break;
    case solve::Termination::wheel_climb: r.verdict.outcome = CycleOutcome::wheel_climb; break;
    case solve::Termination::derailed: r.verdict.outcome = CycleOutcome::derailed; break;
    case solve::Termination::integrator_failure:
    case solve::Termination::model_failure: r.verdict.outcome = CycleOutcome::failure; break;
    case solve::Termination::interrupted: r.verdict.outcome = CycleOutcome::interrupted; break;
    case solve::Termination::end_time:
    case solve::Termination::monitor: break;
  }
  if (!sustained(r.verdict.outcome) && r.verdict.outcome != CycleOutcome::decay) r.verdict.message = end.message;
}

template <class Model>
std::vector<LimitCycleResult> follow(const std::function<Model(double)>& model_at, const std::vector<double>& speeds,
                                     const solve::InitialState& initial,
                                     const std::function<solve::SimulationOptions(double)>& simulation_at,
                                     const LimitCycleOptions& options) {
  std::vector<LimitCycleResult> branch;
  solve::InitialState start = initial;
  for (double v : speeds) {
    const Model model = model_at(v);
    branch.push_back(limit_cycle(model, start, simulation_at(v), options));
    const LimitCycleResult& r = branch.back();
    if (!sustained(r.verdict.outcome) || !r.has_section) break;
    start = r.section;
  }
  return branch;
}

}  // namespace

LimitCycleResult limit_cycle(const dynamics::WheelsetModel& model, const solve::InitialState& initial,
                             const solve::SimulationOptions& simulation, const LimitCycleOptions& options) {
  LimitCycleResult r;
  r.speed = model.config().speed;
  r.initial_y = initial.y;
  CycleDetector det(options);
  const solve::SimulationResult sim = solve::simulate(
      model, initial, simulation, [](const solve::Sample&) {},
      [&](double t, const double* x, const dynamics::Evaluation& e) -> std::optional<std::string> {
        if (det.add(t, x[dynamics::kY], x[dynamics::kYd]) && e.mode == dynamics::ContactMode::single) {
          r.section = {x[dynamics::kY], x[dynamics::kYd], x[dynamics::kPsi], x[dynamics::kPsid], x[dynamics::kBeta]};
          r.has_section = true;  // (flexible rails: the next run starts with its rails at rest)
        }
        if (det.decided()) return det.verdict().message;
        return std::nullopt;
      });
  int strikes = 0;
  for (const solve::EventRecord& ev : sim.events) strikes += ev.kind == dynamics::EventKind::flange_contact_begin;
  classify(r, det, {sim.termination, sim.t_end, sim.max_abs_y, std::max(sim.max_LV[0], sim.max_LV[1]), strikes,
                    sim.message});
  return r;
}

LimitCycleResult limit_cycle(const dynamics::ElasticModel& model, const solve::InitialState& initial,
                             const solve::SimulationOptions& simulation, const LimitCycleOptions& options) {
  LimitCycleResult r;
  r.speed = model.inputs().speed;
  r.initial_y = initial.y;
  CycleDetector det(options);
  int strikes = 0;
  bool flanging[2] = {false, false};
  const solve::ElasticResult sim = solve::simulate_elastic(
      model, solve::elastic_initial_vector(model, initial), simulation, [](const solve::ElasticSample&) {},
      [&](double t, const double* x, const dynamics::ElasticEvaluation& e) -> std::optional<std::string> {
        bool flange[2] = {false, false};
        for (int k = 0; k < e.patches; ++k)
          if (e.patch[static_cast<std::size_t>(k)].flange) flange[e.patch[static_cast<std::size_t>(k)].wheel] = true;
        for (int i = 0; i < 2; ++i) {
          strikes += flange[i] && !flanging[i];  // a flange patch appears (seen at the accepted steps)
          flanging[i] = flange[i];
        }
        if (det.add(t, x[dynamics::eY], x[dynamics::eYd]) && !flange[0] && !flange[1]) {
          // The next run of a continuation starts at rest on the rails at (y, psi) with these rates.
          r.section = {x[dynamics::eY], x[dynamics::eYd], x[dynamics::ePsi], x[dynamics::ePsid], x[dynamics::eBeta]};
          r.has_section = true;
        }
        if (det.decided()) return det.verdict().message;
        return std::nullopt;
      });
  classify(r, det, {sim.termination, sim.t_end, sim.max_abs_y, std::max(sim.max_LV[0], sim.max_LV[1]), strikes,
                    sim.message});
  return r;
}

std::vector<LimitCycleResult> follow_attractor(
    const std::function<dynamics::WheelsetModel(double)>& model_at, const std::vector<double>& speeds,
    const solve::InitialState& initial, const std::function<solve::SimulationOptions(double)>& simulation_at,
    const LimitCycleOptions& options) {
  return follow(model_at, speeds, initial, simulation_at, options);
}

std::vector<LimitCycleResult> follow_attractor(
    const std::function<dynamics::ElasticModel(double)>& model_at, const std::vector<double>& speeds,
    const solve::InitialState& initial, const std::function<solve::SimulationOptions(double)>& simulation_at,
    const LimitCycleOptions& options) {
  return follow(model_at, speeds, initial, simulation_at, options);
}

}  // namespace wheelset::analysis
