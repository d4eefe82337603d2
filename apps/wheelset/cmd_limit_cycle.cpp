// wheelset limit-cycle: outcome, amplitude and frequency of the motion for speeds x initial offsets, in parallel.
#include <fmt/format.h>

#include <atomic>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "parallel.hpp"
#include "progress.hpp"
#include "ranges.hpp"
#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/analyses.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/run_output.hpp"

namespace wheelset::cli {
namespace {

struct LimitCycleCliOptions {
  std::string case_file, speeds, initial_y, out;
  std::vector<std::string> set;
  double distance = 0;
  int jobs = 0;
  bool json = false;
};

void run(const LimitCycleCliOptions& o) {
  const io::Case c = io::read_case(o.case_file, o.set);
  const std::vector<double> speeds = parse_values(o.speeds, "--speeds");
  const std::vector<double> y0s = parse_values(o.initial_y, "--initial-y");
  for (double v : speeds) require_positive(v, "--speeds value", "m/s");
  require_non_negative(o.distance, "--distance", "m");
  if (speeds.size() * y0s.size() > 10'000)
    throw InputError(fmt::format("--speeds x --initial-y gives {} x {} = {} runs, more than 10000: split the table",
                                 speeds.size(), y0s.size(), speeds.size() * y0s.size()));
  struct Job {
    double speed, y0;
    analysis::LimitCycleResult result;
  };
  std::vector<Job> jobs;
  for (double v : speeds)
    for (double y0 : y0s) jobs.push_back({v, y0, {}});
  // Models are built per job (cheap: the geometry is shared and read-only).
  std::atomic<std::size_t> done{0};
  ProgressLine progress;
  std::exception_ptr error;
  try {
    parallel_for(jobs.size(), job_threads(o.jobs), [&](std::size_t i) {
      jobs[i].result = io::limit_cycle_run(c, jobs[i].speed, jobs[i].y0, o.distance);
      const std::size_t d = ++done;
      progress.update([&] { return fmt::format("limit-cycle: {}/{} runs done", d, jobs.size()); });
    });
  } catch (...) {
    error = std::current_exception();
  }
  progress.clear();
  if (error) std::rethrow_exception(error);

  nlohmann::json list = nlohmann::json::array(), file = nlohmann::json::array();
  std::string csv = fmt::format("# wheelset limit cycles of {}\n", o.case_file);
  csv += "speed [m/s],initial_y [m],outcome [-],amplitude [m],amplitude_min [m],amplitude_max [m],frequency [Hz],"
         "period_cycles [-],time [s],max_abs_y [m],max_LV [-],flange_strikes [-]\n";
  for (const Job& j : jobs) {
    const analysis::LimitCycleResult& r = j.result;
    list.push_back(io::limit_cycle_json(r, false));
    file.push_back(io::limit_cycle_json(r, true));
    const analysis::CycleVerdict& v = r.verdict;
    csv += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{}\n", r.speed, r.initial_y,
                       analysis::outcome_name(v.outcome), v.amplitude, v.amplitude_min, v.amplitude_max, v.frequency,
                       v.period_cycles, r.time, r.max_abs_y, r.max_LV, r.flange_strikes);
  }
  if (!o.out.empty()) {
    core::write_file_atomic(std::filesystem::path(o.out) / "limit_cycles.csv", csv);
    core::write_file_atomic(std::filesystem::path(o.out) / "limit_cycles.json", file.dump(1) + "\n");
  }
  if (o.json) {
    fmt::print("{}\n", list.dump());
  } else {
    for (const auto& e : list)
      fmt::print("V = {:6.2f} m/s, y0 = {:.4f} m: {:12s} amplitude {:.4f} m, {:.3f} Hz ({})\n", e["speed"].get<double>(),
                 e["initial_y"].get<double>(), e["outcome"].get<std::string>(), e["amplitude"].get<double>(),
                 e["frequency"].get<double>(), e["message"].get<std::string>());
  }
}

}  // namespace

void register_limit_cycle(CLI::App& app) {
  auto o = std::make_shared<LimitCycleCliOptions>();
  CLI::App* c = app.add_subcommand("limit-cycle", "Limit cycles from time simulation for speeds x initial offsets");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--speeds", o->speeds, "speeds a,b,c or FROM:TO:N [m/s]")->required();
  c->add_option("--initial-y", o->initial_y, "initial lateral offsets a,b,c [m]")->required();
  c->add_option("--out", o->out, "directory for limit_cycles.csv and limit_cycles.json");
  c->add_option("--distance", o->distance, "distance to run at each speed [m]: end time = distance / speed "
                 "(default: the case's end time)");
  c->add_option("--jobs", o->jobs, "parallel runs (default: the number of cores)")->check(CLI::Range(1, 1024));
  c->add_option("--set", o->set, "override a case-file key (repeatable)");
  c->add_flag("--json", o->json, "print a JSON list of {speed, initial_y, outcome, amplitude, frequency, ...}");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
