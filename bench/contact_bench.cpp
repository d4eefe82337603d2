// Cost of one evaluation of the contact layer: Hertz and each creep law.
#include <benchmark/benchmark.h>

#include "wheelset/contact/creep_law.hpp"
#include "wheelset/contact/fastsim.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/contact/kalker.hpp"

namespace {
using namespace wheelset::contact;

void BM_Hertz(benchmark::State& state) {
  const Elastic el = Elastic::steel();
  double B = 1.6;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hertz(80e3, 1.087, B, el));
    B += 1e-9;  // defeat caching of identical inputs
  }
}
BENCHMARK(BM_Hertz);

// The Hertz coefficient table filled on demand: up to ratio 50 (the wheel-rail contacts' range, what a run reads)
// and the whole of it (4096 exact inversions).
void BM_HertzCoefficientTable(benchmark::State& state) {
  const double top = static_cast<double>(state.range(0));
  for (auto _ : state) {
    const HertzCoefficientTable t;
    for (double ratio = 1; ratio < top; ratio *= 1.01) benchmark::DoNotOptimize(t.at(ratio));
  }
}
BENCHMARK(BM_HertzCoefficientTable)->Arg(50)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_KalkerCoefficients(benchmark::State& state) {
  double g = 0.73;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kalker_coefficients(g, 0.28));
    g += 1e-9;
  }
}
BENCHMARK(BM_KalkerCoefficients);

void BM_CreepLaw(benchmark::State& state, const char* name) {
  const auto law = make_creep_law(name);
  ContactInput c;
  c.N = 80e3;
  c.a = 6.5e-3;
  c.b = 4.5e-3;
  c.mu = 0.375;
  c.speed = 30;
  Creepage s{1e-3, -5e-4, 0.05};
  for (auto _ : state) {
    benchmark::DoNotOptimize(law->evaluate(s, c));
    s.xi += 1e-12;
  }
}
BENCHMARK_CAPTURE(BM_CreepLaw, linear, "linear");
BENCHMARK_CAPTURE(BM_CreepLaw, mvj, "mvj");
BENCHMARK_CAPTURE(BM_CreepLaw, polach, "polach");
BENCHMARK_CAPTURE(BM_CreepLaw, fastsim, "fastsim");  // default grid, 20 x 20

// FASTSIM at several grids (strips x elements); same contact and creepage as BM_CreepLaw (partial slip with spin).
void BM_FastsimGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fastsim law({n, n, FastsimBound::parabolic});
  ContactInput c;
  c.N = 80e3;
  c.a = 6.5e-3;
  c.b = 4.5e-3;
  c.mu = 0.375;
  c.speed = 30;
  Creepage s{1e-3, -5e-4, 0.05};
  for (auto _ : state) {
    benchmark::DoNotOptimize(law.evaluate(s, c));
    s.xi += 1e-12;
  }
  state.counters["elements"] = static_cast<double>(n) * n;
}
BENCHMARK(BM_FastsimGrid)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Arg(80);
}  // namespace
