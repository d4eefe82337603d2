// Cost of the wheelset model and of the analyses on the paper's free wheelset (cases/haque1996/cg_load.toml).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "wheelset/analysis/criteria.hpp"
#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/analysis/stability.hpp"
#include "wheelset/analysis/steady_state.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"

namespace {
using namespace wheelset;

const io::Case& paper_case() {
  static const io::Case c = io::read_case(WHEELSET_CASES_DIR "/haque1996/cg_load.toml");
  return c;
}

void BM_ModelEvaluation(benchmark::State& state) {
  const io::Case& c = paper_case();
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  std::vector<double> x(5, 0.0), dx(5);
  x[dynamics::kY] = 0.004;
  x[dynamics::kYd] = 0.05;
  x[dynamics::kPsi] = 0.002;
  dynamics::Evaluation e;
  double N[3] = {0.5 * m.axle_load(), 0.5 * m.axle_load(), 0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.evaluate(0, x.data(), dx.data(), e, N));
    x[dynamics::kY] += 1e-12;
  }
  state.counters["iterations"] = e.iterations;
}
BENCHMARK(BM_ModelEvaluation);

// The counters of a simulation benchmark (either model's result).
template <class Result>
void set_run_counters(benchmark::State& state, const Result& r) {
  state.counters["rhs_per_sim_s"] = static_cast<double>(r.counts.rhs_evaluations) / r.t_end;
  state.counters["evals_per_sim_s"] = static_cast<double>(r.evaluations) / r.t_end;
  state.counters["sim_s"] = r.t_end;
  state.counters["realtime_factor"] =
      benchmark::Counter(r.t_end * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// 10 s of the free wheelset at 30 m/s (single-threaded); counters: RHS evaluations per simulated second (as ARKODE
// counts them, including those the model's cache answers), model evaluations per simulated second (right-hand
// sides, events and outputs actually computed) and the real-time factor (simulated / wall seconds).
void BM_Simulate10s(benchmark::State& state, bool two_point) {
  const io::Case& c = paper_case();
  dynamics::ModelConfig cfg = c.model;
  cfg.speed = 30;
  cfg.contact.two_point = two_point;
  const dynamics::WheelsetModel m(cfg, c.geometry, c.track);
  solve::SimulationOptions o = c.simulation;
  o.end_time = 10;
  solve::SimulationResult r;
  for (auto _ : state) {
    r = solve::simulate(m, c.initial, o, [](const solve::Sample&) {});
    benchmark::DoNotOptimize(r);
  }
  set_run_counters(state, r);
}
// The paper's case switches two-point contact off (single contact per wheel: flange strikes chatter).
BENCHMARK_CAPTURE(BM_Simulate10s, paper_two_point_off, false)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Simulate10s, two_point_on, true)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same 10 s on the elastic normal contact (docs/model.md §5.8), beside the rigid runs above. The gap search's
// candidate table is filled as the motion reaches its nodes: `cold` builds the model (an empty table) in every
// iteration, `warm` once.
void BM_SimulateElastic10s(benchmark::State& state, bool cold) {
  const io::Case& c = paper_case();
  dynamics::ModelConfig cfg = c.model;
  cfg.speed = 30;
  cfg.contact.normal = "elastic";
  cfg.contact.restitution = dynamics::kElasticRestitution;
  auto model = std::make_unique<dynamics::ElasticModel>(cfg, c.profiles, c.track);
  solve::SimulationOptions o = c.simulation;
  o.end_time = 10;
  o.integrator.atol.assign(static_cast<std::size_t>(model->state_size()), 1e-7);
  for (int i : {dynamics::eY, dynamics::eZ, dynamics::ePhi, dynamics::ePsi}) o.integrator.atol[i] = 1e-9;
  const std::vector<double> x0 = solve::elastic_initial_vector(*model, c.initial);
  solve::ElasticResult r;
  if (!cold) r = solve::simulate_elastic(*model, x0, o, [](const solve::ElasticSample&) {});
  for (auto _ : state) {
    if (cold) model = std::make_unique<dynamics::ElasticModel>(cfg, c.profiles, c.track);
    r = solve::simulate_elastic(*model, x0, o, [](const solve::ElasticSample&) {});
    benchmark::DoNotOptimize(r);
  }
  set_run_counters(state, r);
}
BENCHMARK_CAPTURE(BM_SimulateElastic10s, cold, true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SimulateElastic10s, warm, false)->Unit(benchmark::kMillisecond)->Iterations(3);

// Building the elastic model (its Hertz and Kalker tables, the candidate table's empty nodes): what a cold run adds.
void BM_ElasticModelConstruction(benchmark::State& state) {
  const io::Case& c = paper_case();
  dynamics::ModelConfig cfg = c.model;
  cfg.contact.normal = "elastic";
  cfg.contact.restitution = dynamics::kElasticRestitution;
  for (auto _ : state) {
    const dynamics::ElasticModel m(cfg, c.profiles, c.track);
    benchmark::DoNotOptimize(&m);
  }
}
BENCHMARK(BM_ElasticModelConstruction)->Unit(benchmark::kMillisecond);

// One evaluation of the elastic model (both wheels' gap searches, the patches' forces) near the flange.
void BM_ElasticEvaluation(benchmark::State& state) {
  const io::Case& c = paper_case();
  dynamics::ModelConfig cfg = c.model;
  cfg.contact.restitution = dynamics::kElasticRestitution;
  const dynamics::ElasticModel m(cfg, c.profiles, c.track);
  std::vector<double> x = solve::elastic_rest_state(m, 0.004, 0.002), dx(x.size());
  x[dynamics::eYd] = 0.05;
  dynamics::ElasticEvaluation e;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.evaluate(0, x.data(), dx.data(), e));
    x[dynamics::eY] += 1e-12;
  }
}
BENCHMARK(BM_ElasticEvaluation);

// The gap search of one wheel alone (the scan and the Newton refinement of its minima).
void BM_GapSearch(benchmark::State& state) {
  const io::Case& c = paper_case();
  const geometry::GapSearch gaps(c.profiles);
  geometry::Pose q{0.004, c.profiles->r0_mean() - 3e-4, 3e-4, 0.002};
  for (auto _ : state) {
    benchmark::DoNotOptimize(gaps.find(core::Side::left, q));
    q.y += 1e-12;
  }
}
BENCHMARK(BM_GapSearch);

void BM_SteadyState(benchmark::State& state) {
  const io::Case& c = paper_case();
  const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
  for (auto _ : state) benchmark::DoNotOptimize(analysis::steady_state(m, {0.004, 0.002, 0}));
}
BENCHMARK(BM_SteadyState)->Unit(benchmark::kMicrosecond);

void BM_CriticalSpeedSearch(benchmark::State& state) {
  const io::Case& c = paper_case();
  const dynamics::WheelsetModel m(analysis::linear_config(c.model, analysis::LinearMethod::classical), c.geometry,
                                  c.track);
  for (auto _ : state) benchmark::DoNotOptimize(analysis::critical_speed(m, 0.2, 40, 40));
}
BENCHMARK(BM_CriticalSpeedSearch)->Unit(benchmark::kMillisecond)->Iterations(3);

// The seven-speed limit-cycle table of issue 5 (single-threaded, initial y = 7 mm, up to 8 s each).
void BM_LimitCycleTable(benchmark::State& state) {
  const io::Case& c = paper_case();
  solve::SimulationOptions o = c.simulation;
  o.end_time = 8;
  for (auto _ : state) {
    for (double v : {2.0, 15.0, 20.0, 22.5, 25.0, 27.5, 30.0}) {
      dynamics::ModelConfig cfg = c.model;
      cfg.speed = v;
      const dynamics::WheelsetModel m(cfg, c.geometry, c.track);
      solve::InitialState s0 = c.initial;
      s0.y = 0.007;
      benchmark::DoNotOptimize(analysis::limit_cycle(m, s0, o));
    }
  }
}
BENCHMARK(BM_LimitCycleTable)->Unit(benchmark::kMillisecond)->Iterations(1);

// The running-safety criteria of a 10 s run sampled every 2 ms (5,001 samples): hunting-like wheel forces with a
// flange strike every quarter second (what a run and every point of a sweep evaluate after the integration).
void BM_Criteria10s(benchmark::State& state) {
  analysis::ForceSeries f;
  f.dt = 0.002;
  f.speed = 30;
  f.mu = 0.375;
  f.Q0 = {44.7e3, 44.7e3};
  for (int i = 0; i <= 5000; ++i) {
    const double t = i * f.dt, strike = std::fmod(t, 0.25) < 0.02 ? 1.0 : 0.0;
    f.t.push_back(t);
    for (std::size_t k = 0; k < 2; ++k) {
      const double s = k == 0 ? 1.0 : -1.0;
      f.L[k].push_back(2e3 + 8e3 * s * std::sin(12 * t) + 25e3 * strike);
      f.Q[k].push_back(44.7e3 + 4e3 * s * std::cos(12 * t) + 10e3 * strike);
      f.angle[k].push_back(strike > 0 ? 1.2 : 0.05);
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(analysis::evaluate_criteria(f));
}
BENCHMARK(BM_Criteria10s)->Unit(benchmark::kMicrosecond);

}  // namespace
