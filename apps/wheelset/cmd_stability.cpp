// wheelset stability: eigenvalues versus speed and the linear critical speed.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ranges.hpp"
#include "wheelset/analysis/stability.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::cli {
namespace {

struct StabilityOptions {
  std::string case_file, speeds = "1:40:40", method = "classical", out;
  std::vector<std::string> set;
  bool json = false, plot = false;
};

void run(const StabilityOptions& o) {
  const io::Case c = io::read_case(o.case_file, o.set);
  const std::vector<double> speeds = parse_values(o.speeds, "--speeds");
  for (double v : speeds) require_positive(v, "--speeds value", "m/s");
  const analysis::LinearMethod method = analysis::linear_method_from_name(o.method);
  const dynamics::WheelsetModel model(analysis::linear_config(c.model, method), c.geometry, c.track);

  std::string csv = fmt::format("# wheelset stability of {} ({} linear analysis)\n", o.case_file, o.method);
  csv += "speed [m/s],mode [-],real [1/s],imag [1/s],frequency [Hz],damping_ratio [-],hunting [-]\n";
  nlohmann::json hunting = nlohmann::json::array(), failed = nlohmann::json::array();
  for (double v : speeds) {
    const analysis::StabilityPoint p = analysis::stability_at(model, v);
    if (!p.ok) {  // that speed's outcome; the other speeds are kept
      failed.push_back({{"speed", v}, {"message", p.message}});
      continue;
    }
    int i = 0;
    for (const analysis::Mode& m : p.modes) {
      const bool h = p.has_hunting && m.eigenvalue == p.hunting.eigenvalue;
      csv += fmt::format("{:.6g},{},{:.9g},{:.9g},{:.9g},{:.6g},{}\n", v, i++, m.eigenvalue.real(), m.eigenvalue.imag(),
                         m.frequency, m.damping_ratio, h ? 1 : 0);
    }
    if (p.has_hunting)
      hunting.push_back({{"speed", v}, {"frequency", p.hunting.frequency}, {"real", p.hunting.eigenvalue.real()},
                         {"damping_ratio", p.hunting.damping_ratio}});
  }
  const analysis::CriticalSpeed cs =
      analysis::critical_speed(model, speeds.front(), speeds.back(), static_cast<int>(speeds.size()), 1e-3);
  nlohmann::json j{{"method", o.method},
                   {"critical_speed", cs.found ? nlohmann::json(cs.speed) : nlohmann::json()},
                   {"critical_frequency", cs.found ? nlohmann::json(cs.frequency) : nlohmann::json()},
                   {"message", cs.summary.message},
                   {"search", solve::to_string(cs.summary.termination)},
                   {"hunting", hunting},
                   {"failed", failed}};
  if (!o.out.empty()) {
    core::write_file_atomic(std::filesystem::path(o.out) / "eigenvalues.csv", csv);
    core::write_file_atomic(std::filesystem::path(o.out) / "stability.json", j.dump(2) + "\n");
    if (o.plot) run_script("plot_stability", o.out);
  }
  if (o.json) {
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{} ({} linear analysis)\n", cs.summary.message, o.method);
    for (const auto& e : failed)
      fmt::print("at {} m/s: no result ({})\n", e["speed"].get<double>(), e["message"].get<std::string>());
    if (cs.found) fmt::print("critical speed {:.3f} m/s, hunting frequency {:.3f} Hz\n", cs.speed, cs.frequency);
  }
}

}  // namespace

void register_stability(CLI::App& app) {
  auto o = std::make_shared<StabilityOptions>();
  CLI::App* c = app.add_subcommand("stability", "Linearisation, eigenvalues versus speed, linear critical speed");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--speeds", o->speeds, "speeds FROM:TO:N or a,b,c [m/s] (default 1:40:40)");
  c->add_option("--method", o->method, "classical (Kalker linear, coefficients at the static load) | full")
      ->check(CLI::IsMember({"classical", "full"}));
  c->add_option("--out", o->out, "directory for eigenvalues.csv and stability.json");
  c->add_option("--set", o->set, "override a case-file key (repeatable)");
  c->add_flag("--json", o->json, "print one JSON object (critical_speed [m/s], critical_frequency [Hz], hunting)");
  c->add_flag("--plot", o->plot, "draw the root locus (needs --out)");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
