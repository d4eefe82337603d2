// wheelset run: time simulation of a case file.
#include <fmt/format.h>

#include <cstdlib>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/run_case.hpp"

namespace wheelset::cli {
namespace {

struct RunOptions {
  std::string case_file;
  std::string out;
  std::vector<std::string> set;
  bool json = false;
  bool plot = false;
  bool npy = false;
};

int run(const RunOptions& o) {
  if (o.out.empty()) throw InputError("--out must name the output folder (it is empty)");
  const io::Case c = io::read_case(o.case_file, o.set);
  const std::filesystem::path dir(o.out);
  // A previous run's result set goes before this one starts: a folder never holds one run's time series beside
  // another's summary. summary.json is written last, so a folder without it is a run that did not finish writing.
  for (const char* name : {"summary.json", "timeseries.csv", "timeseries.npy", "criteria.csv"}) {
    std::error_code ec;
    std::filesystem::remove(dir / name, ec);
    if (ec) throw IoError(fmt::format("cannot remove the previous result {}: {}", (dir / name).string(), ec.message()));
  }
  // The time series streams to its temporary files as the run goes: a long run is never held whole in memory.
  core::AtomicFile csv(dir / "timeseries.csv");
  std::optional<core::AtomicFile> npy;
  if (o.npy) npy.emplace(dir / "timeseries.npy");
  const io::SeriesFiles files{&csv, npy ? &*npy : nullptr};
  ProgressLine progress;
  std::function<void(double)> on_time;
  if (progress.shown())
    on_time = [&, end = c.simulation.end_time](double t) {
      progress.update([&] {
        return fmt::format("run: t = {:.3f} of {} s ({:.0f} %), {:.1f} s elapsed", t, end, 100 * t / end,
                           progress.elapsed());
      });
    };
  io::RunRecord rec = io::run_case(c, true, o.npy, &files, on_time);
  progress.clear();  // the progress line, if any, gives way to the result
  rec.summary["case"] = o.case_file;
  rec.summary["title"] = c.title;
  rec.summary["overrides"] = o.set;
  csv.commit();
  if (npy) npy->commit();
  core::write_file_atomic(dir / "criteria.csv", rec.criteria_series);
  core::write_file_atomic(dir / "summary.json", rec.summary.dump(2) + "\n");
  if (o.plot) run_script("plot_run", dir);
  if (o.json) {
    fmt::print("{}\n", rec.summary.dump());
  } else {
    fmt::print("{}\n", rec.line);
    fmt::print("wrote {0}/timeseries.csv{1}, {0}/criteria.csv and {0}/summary.json\n", o.out,
               o.npy ? fmt::format(", {}/timeseries.npy", o.out) : "");
  }
  const bool failed = rec.termination == solve::Termination::integrator_failure ||
                      rec.termination == solve::Termination::model_failure;
  return failed ? kSimulationFailed : kOk;
}

}  // namespace

void register_run(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* c = app.add_subcommand("run", "Time simulation of a case file (hunting, wheel lift, wheel climb)");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "output directory (timeseries.csv, criteria.csv, summary.json)")->required();
  c->add_option("--set", o->set, "override a case-file key: --set simulation.speed=35 (repeatable)");
  c->add_flag("--json", o->json, "print the summary as one JSON object");
  c->add_flag("--plot", o->plot, "also draw the figures (PNG) with the Python module wheelset_py.plot_run");
  c->add_flag("--npy", o->npy, "also write the time series as timeseries.npy (NumPy, one float64 field per column)");
  c->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace wheelset::cli
