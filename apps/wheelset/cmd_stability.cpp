// wheelset stability: eigenvalues versus speed and the linear critical speed.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ranges.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/analyses.hpp"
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
  const io::StabilityReport r = io::stability_report(c, speeds, o.method, o.case_file);
  const nlohmann::json& j = r.json;
  if (!o.out.empty()) {
    core::write_file_atomic(std::filesystem::path(o.out) / "eigenvalues.csv", r.csv);
    core::write_file_atomic(std::filesystem::path(o.out) / "stability.json", j.dump(2) + "\n");
    if (o.plot) run_script("plot_stability", o.out);
  }
  if (o.json) {
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{} ({} linear analysis)\n", j["message"].get<std::string>(), o.method);
    for (const auto& e : j["failed"])
      fmt::print("at {} m/s: no result ({})\n", e["speed"].get<double>(), e["message"].get<std::string>());
    if (!j["critical_speed"].is_null())
      fmt::print("critical speed {:.3f} m/s, hunting frequency {:.3f} Hz\n", j["critical_speed"].get<double>(),
                 j["critical_frequency"].get<double>());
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
