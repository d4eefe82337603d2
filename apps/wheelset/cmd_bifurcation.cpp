// wheelset bifurcation: follow the attractor in speed (down and up from a sustained motion), each run starting from
// the previous one's state on its section; the lowest speed with sustained motion is the non-linear critical speed.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "wheelset/io/analyses.hpp"
#include "ranges.hpp"
#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/run_output.hpp"

namespace wheelset::cli {
namespace {

struct BifurcationCliOptions {
  std::string case_file, down, up, out;
  std::vector<std::string> set;
  double initial_y = 0.007, distance = 0;
  bool json = false;
};

void run(const BifurcationCliOptions& o) {
  const io::Case c = io::read_case(o.case_file, o.set);
  if (o.down.empty() && o.up.empty()) throw InputError("give --down and/or --up: the speeds of a branch");
  const std::vector<double> down = o.down.empty() ? std::vector<double>{} : parse_values(o.down, "--down");
  const std::vector<double> up = o.up.empty() ? std::vector<double>{} : parse_values(o.up, "--up");
  for (double v : down) require_positive(v, "--down value", "m/s");
  for (double v : up) require_positive(v, "--up value", "m/s");
  require_finite(o.initial_y, "--initial-y", "m");
  require_non_negative(o.distance, "--distance", "m");
  solve::InitialState s0 = c.initial;
  s0.y = o.initial_y;
  auto config_at = [&](double v) {
    dynamics::ModelConfig cfg = c.model;
    cfg.speed = v;
    return cfg;
  };
  const std::function<dynamics::WheelsetModel(double)> rigid_at = [&](double v) {
    return dynamics::WheelsetModel(config_at(v), c.geometry, c.track);
  };
  const std::function<dynamics::ElasticModel(double)> elastic_at = [&](double v) {
    return dynamics::ElasticModel(config_at(v), c.profiles, c.track);
  };
  const bool elastic = c.model.contact.normal == "elastic";
  auto sim_at = [&](double v) { return io::simulation_at(c, v, o.distance); };
  // The two branches are independent: one thread each.
  std::vector<analysis::LimitCycleResult> branch_down, branch_up;
  std::exception_ptr error_down, error_up;
  auto follow = [&](const std::vector<double>& speeds, std::vector<analysis::LimitCycleResult>& out,
                    std::exception_ptr& error) {
    try {
      if (speeds.empty()) return;
      out = elastic ? analysis::follow_attractor(elastic_at, speeds, s0, sim_at)
                    : analysis::follow_attractor(rigid_at, speeds, s0, sim_at);
    } catch (...) {
      error = std::current_exception();
    }
  };
  std::thread t_up(follow, std::cref(up), std::ref(branch_up), std::ref(error_up));
  follow(down, branch_down, error_down);
  t_up.join();
  if (error_down) std::rethrow_exception(error_down);
  if (error_up) std::rethrow_exception(error_up);

  // The lowest speed at which a motion was sustained, on either branch.
  nlohmann::json lowest;
  for (const auto* b : {&branch_down, &branch_up})
    for (const analysis::LimitCycleResult& r : *b)
      if (analysis::sustained(r.verdict.outcome) && (lowest.is_null() || r.speed < lowest.get<double>()))
        lowest = r.speed;
  nlohmann::json result = {{"case", o.case_file}, {"initial_y", o.initial_y}, {"lowest_sustained_speed", lowest}};
  std::string csv = fmt::format("# wheelset bifurcation diagram of {}\n", o.case_file);
  csv += "branch [-],speed [m/s],outcome [-],amplitude [m],amplitude_min [m],amplitude_max [m],frequency [Hz],"
         "max_abs_y [m],time [s]\n";
  for (const auto& [name, b] : {std::pair{"down", &branch_down}, std::pair{"up", &branch_up}}) {
    nlohmann::json list = nlohmann::json::array();
    for (const analysis::LimitCycleResult& r : *b) {
      list.push_back(io::limit_cycle_json(r, !o.out.empty()));
      const analysis::CycleVerdict& v = r.verdict;
      csv += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", name, r.speed,
                         analysis::outcome_name(v.outcome), v.amplitude, v.amplitude_min, v.amplitude_max,
                         v.frequency, r.max_abs_y, r.time);
    }
    result[name] = std::move(list);
  }
  if (!o.out.empty()) {
    core::write_file_atomic(std::filesystem::path(o.out) / "bifurcation.csv", csv);
    core::write_file_atomic(std::filesystem::path(o.out) / "bifurcation.json", result.dump(1) + "\n");
  }
  if (o.json) {
    for (const char* name : {"down", "up"})
      for (auto& e : result[name]) e.erase("cycles");
    fmt::print("{}\n", result.dump());
    return;
  }
  for (const char* name : {"down", "up"})
    for (const auto& e : result[name])
      fmt::print("{:4s} V = {:6.2f} m/s: {:12s} amplitude {:.4f} m ({:.4f} to {:.4f}), {:.3f} Hz\n", name,
                 e["speed"].get<double>(), e["outcome"].get<std::string>(), e["amplitude"].get<double>(),
                 e["amplitude_min"].get<double>(), e["amplitude_max"].get<double>(), e["frequency"].get<double>());
  if (lowest.is_null())
    fmt::print("no sustained motion on either branch\n");
  else
    fmt::print("lowest speed with sustained motion: {} m/s\n", lowest.get<double>());
}

}  // namespace

void register_bifurcation(CLI::App& app) {
  auto o = std::make_shared<BifurcationCliOptions>();
  CLI::App* c = app.add_subcommand(
      "bifurcation", "Follow the attractor in speed, each run from the previous one's state (bifurcation diagram)");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--down", o->down, "speeds of the downward branch, in order: a,b,c or FROM:TO:N [m/s]");
  c->add_option("--up", o->up, "speeds of the upward branch, in order [m/s]");
  c->add_option("--initial-y", o->initial_y, "initial lateral offset at the first speed of each branch [m]");
  c->add_option("--distance", o->distance, "distance to run at each speed [m]: end time = distance / speed "
                 "(default: the case's end time)");
  c->add_option("--out", o->out, "directory for bifurcation.csv and bifurcation.json (with every cycle)");
  c->add_option("--set", o->set, "override a case-file key (repeatable)");
  c->add_flag("--json", o->json, "print {lowest_sustained_speed, down: [...], up: [...]}");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
