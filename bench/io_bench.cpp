// Output and start-up benchmarks: a CSV number at 9 significant digits (fmt's and std::to_chars's precision
// formatting against io::append_g, which the time series uses: io/csv_number.hpp), and loading the paper's contact
// table from the cache on disk (io/table_cache.hpp) against building it.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <string>

#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/csv_number.hpp"
#include "wheelset/io/table_cache.hpp"

namespace {

using namespace wheelset;

// 1000 numbers of a time series' sizes, 9 significant digits.
double value(int i) { return 1e-3 * (i % 97) + 1e4 * std::sin(0.37 * i); }

void BM_CsvNumber_fmt(benchmark::State& st) {
  std::string out;
  for (auto _ : st) {
    out.clear();
    for (int i = 0; i < 1000; ++i) fmt::format_to(std::back_inserter(out), ",{:.9g}", value(i));
    benchmark::DoNotOptimize(out);
  }
  st.SetItemsProcessed(1000 * st.iterations());
}
BENCHMARK(BM_CsvNumber_fmt);

void BM_CsvNumber_to_chars(benchmark::State& st) {
  std::string out;
  char buf[32];
  for (auto _ : st) {
    out.clear();
    for (int i = 0; i < 1000; ++i) {
      out += ',';
      out.append(buf, std::to_chars(buf, buf + sizeof buf, value(i), std::chars_format::general, 9).ptr);
    }
    benchmark::DoNotOptimize(out);
  }
  st.SetItemsProcessed(1000 * st.iterations());
}
BENCHMARK(BM_CsvNumber_to_chars);

void BM_CsvNumber_append_g(benchmark::State& st) {
  std::string out;
  for (auto _ : st) {
    out.clear();
    for (int i = 0; i < 1000; ++i) {
      out += ',';
      io::append_g(out, value(i), 9);
    }
    benchmark::DoNotOptimize(out);
  }
  st.SetItemsProcessed(1000 * st.iterations());
}
BENCHMARK(BM_CsvNumber_append_g);

struct PaperTable {
  std::string key;
  io::CachedGeometry entry;
  geometry::SearchOptions search;
  geometry::SetupInput setup;
  PaperTable() {
    const io::CaseDescription d = io::read_case_description(WHEELSET_CASES_DIR "/haque1996/cg_load.toml");
    const auto profiles = io::place_profiles(d.geometry);
    key = io::geometry_key(d.geometry);
    setup = profiles->input();
    search = d.geometry.search;
    entry = {setup.flange_back_spacing, geometry::build_contact_table(*profiles, search)};
  }
};

void BM_PaperTable_Build(benchmark::State& st) {
  static const PaperTable p;
  const geometry::WheelsetTrack t(p.setup);
  for (auto _ : st) benchmark::DoNotOptimize(geometry::build_contact_table(t, p.search));
}
BENCHMARK(BM_PaperTable_Build)->Unit(benchmark::kMillisecond);

void BM_PaperTable_CacheLoad(benchmark::State& st) {
  static const PaperTable p;
  const auto dir = std::filesystem::temp_directory_path() / "wheelset_bench_cache";
  const io::TableCache cache(dir, "bench");
  cache.store(p.key, p.entry);
  for (auto _ : st) benchmark::DoNotOptimize(cache.load(p.key));
  cache.clear();
}
BENCHMARK(BM_PaperTable_CacheLoad)->Unit(benchmark::kMillisecond);

}  // namespace
