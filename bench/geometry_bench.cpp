// Geometry benchmarks: building a 601-point contact table (+-15 mm, 0.05 mm step) for the two cases of issue 3,
// with and without the yaw terms, and the cost of one table query (what the dynamics calls per right-hand side).
#include <benchmark/benchmark.h>

#include <cmath>

#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/profile/parametric.hpp"
#include "wheelset/io/profile_file.hpp"

namespace {

using namespace wheelset;

geometry::SetupInput s1002_uic60() {
  geometry::SetupInput in;
  const auto rail = io::read_profile(WHEELSET_DATA_DIR "/profiles/rail_UIC60_MBench_v3_canted_1in40.txt");
  in.wheel = {profile::s1002_wheel(), profile::s1002_wheel()};
  in.rail = {rail, rail};
  in.r0 = {0.46, 0.46};
  in.flange_back_spacing = 1.360;
  in.inclination = 0;  // the file is inclined 1:40
  return in;
}

geometry::SetupInput aar_136re() {
  geometry::SetupInput in;
  in.wheel = {profile::aar_1in20_wheel(), profile::aar_1in20_wheel()};
  in.rail = {profile::arema_136re_rail(), profile::arema_136re_rail()};
  in.r0 = {0.4572, 0.4572};
  in.flange_back_spacing = 1.3577;
  in.inclination = std::atan(1.0 / 40);
  in.placement.gauge = 1.4351;
  in.placement.gauge_depth = 0.015875;
  return in;
}

geometry::SearchOptions table601(bool yaw) {
  geometry::SearchOptions o;
  o.y_min = -0.015;
  o.y_max = 0.015;
  o.step = 5e-5;
  o.yaw_terms = yaw;
  return o;
}

void BM_Table601_S1002_UIC60(benchmark::State& st) {
  const geometry::WheelsetTrack t(s1002_uic60());
  const auto o = table601(st.range(0) != 0);
  std::size_t n = 0;
  for (auto _ : st) {
    auto table = geometry::build_contact_table(t, o);
    n = table.size();
    benchmark::DoNotOptimize(table);
  }
  st.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_Table601_S1002_UIC60)->Arg(1)->Arg(0)->ArgName("yaw")->Unit(benchmark::kMillisecond);

void BM_Table601_AAR_136RE(benchmark::State& st) {
  const geometry::WheelsetTrack t(aar_136re());
  const auto o = table601(st.range(0) != 0);
  std::size_t n = 0;
  for (auto _ : st) {
    auto table = geometry::build_contact_table(t, o);
    n = table.size();
    benchmark::DoNotOptimize(table);
  }
  st.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_Table601_AAR_136RE)->Arg(1)->Arg(0)->ArgName("yaw")->Unit(benchmark::kMillisecond);

void BM_TableQuery(benchmark::State& st) {
  const geometry::WheelsetTrack t(s1002_uic60());
  const auto table = geometry::build_contact_table(t, table601(true));
  double y = -0.014;
  for (auto _ : st) {
    auto s = table.at(y, 0.003);
    benchmark::DoNotOptimize(s);
    y += 1.37e-5;
    if (y > 0.014) y = -0.014;
  }
}
BENCHMARK(BM_TableQuery);

// The flange-back spacing that gives the paper's 8 mm flange clearance (what a case with `flange_clearance` solves
// before its table; the table cache keeps its result).
void BM_SpacingForClearance_AAR_136RE(benchmark::State& st) {
  const geometry::SetupInput in = aar_136re();
  int evaluations = 0;
  for (auto _ : st) {
    const geometry::ClearanceResult r = geometry::spacing_for_clearance(in, 0.008);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  st.counters["onset_searches"] = evaluations;
}
BENCHMARK(BM_SpacingForClearance_AAR_136RE)->Unit(benchmark::kMillisecond);

}  // namespace
