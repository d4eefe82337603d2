#include "wheelset/io/analyses.hpp"

#include <fmt/format.h>

#include <cmath>

#include "wheelset/analysis/stability.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/interrupt.hpp"
#include "wheelset/dynamics/elastic_model.hpp"
#include "wheelset/io/run_output.hpp"

namespace wheelset::io {

solve::SimulationOptions simulation_at(const Case& c, double speed, double distance) {
  solve::SimulationOptions s = c.simulation;
  if (distance > 0) s.end_time = distance / speed;
  return s;
}

analysis::LimitCycleResult limit_cycle_run(const Case& c, double speed, double y0, double distance) {
  if (!(speed >= kMinSpeed && speed <= kMaxSpeed))
    throw InputError(fmt::format("speed must be in [{}, {}] m/s for a time simulation, got {} m/s", kMinSpeed,
                                 kMaxSpeed, speed));
  require_non_negative(distance, "distance", "m");
  dynamics::ModelConfig cfg = c.model;
  cfg.speed = speed;
  solve::InitialState s0 = c.initial;
  s0.y = require_finite(y0, "initial lateral offset", "m");
  const solve::SimulationOptions sim = simulation_at(c, speed, distance);
  if (cfg.contact.normal == "elastic")
    return analysis::limit_cycle(dynamics::ElasticModel(cfg, c.profiles, c.track), s0, sim);
  return analysis::limit_cycle(dynamics::WheelsetModel(cfg, c.geometry, c.track), s0, sim);
}

nlohmann::json steady_json(const analysis::SteadyState& s, bool flexible) {
  nlohmann::json contacts = nlohmann::json::array();
  for (int c = 0; c < s.e.contacts; ++c) {
    const dynamics::ContactState& k = s.e.contact[c];
    contacts.push_back({{"wheel", k.wheel == 0 ? "left" : "right"}, {"flange", k.geometry.flange}, {"N", k.N},
                        {"xi", k.xi}, {"eta", k.eta}, {"spin", k.spin}, {"Fx", k.Fx}, {"Fy", k.Fy}, {"Mz", k.Mz}});
  }
  nlohmann::json j = {{"converged", s.converged}, {"message", s.message}, {"beta", s.beta}, {"beta_fraction", s.beta_fraction},
          {"required_lateral_force", s.required_lateral_force}, {"required_yaw_moment", s.required_yaw_moment},
          {"LV", {{"left", s.e.LV[0]}, {"right", s.e.LV[1]}}}, {"lateral_force_norm", s.lateral_force_norm},
          {"yaw_moment_norm", s.yaw_moment_norm}, {"contacts", contacts}, {"y", s.y},
          {"two_point", analysis::two_point_status_name(s.two_point)},
          {"two_point_range", s.two_point == analysis::TwoPointStatus::none
                                  ? nlohmann::json(nullptr)
                                  : nlohmann::json{finite_or_null(s.two_point_range[0]),
                                                   finite_or_null(s.two_point_range[1])}}};
  if (flexible) {
    j["rail_deflection"] = {{"left", s.rail_deflection[0]}, {"right", s.rail_deflection[1]}};
    if (s.two_point != analysis::TwoPointStatus::none)
      j["two_point_y_range"] = {finite_or_null(s.two_point_y_range[0]), finite_or_null(s.two_point_y_range[1])};
  }
  return j;
}

nlohmann::json hertz_json(const contact::HertzPatch& p, double A, double B, const contact::Elastic& elastic) {
  return {{"a", p.a}, {"b", p.b}, {"p0", p.p0}, {"approach", p.approach}, {"A", A}, {"B", B},
          {"m", p.m}, {"n", p.n}, {"E_star", elastic.contact_modulus()}};
}

StabilityReport stability_report(const Case& c, const std::vector<double>& speeds, const std::string& method_name,
                                 const std::string& name) {
  if (speeds.empty()) throw InputError("stability: no speeds given");
  for (double v : speeds) require_positive(v, "speed", "m/s");
  analysis::require_increasing_speeds(speeds, "stability");  // before any work: the search needs it
  const analysis::LinearMethod method = analysis::linear_method_from_name(method_name);
  const dynamics::WheelsetModel model(analysis::linear_config(c.model, method), c.geometry, c.track);

  StabilityReport out;
  out.csv = fmt::format("# wheelset stability of {} ({} linear analysis)\n", name, method_name);
  out.csv += "speed [m/s],mode [-],real [1/s],imag [1/s],frequency [Hz],damping_ratio [-],hunting [-]\n";
  nlohmann::json hunting = nlohmann::json::array(), failed = nlohmann::json::array();
  for (double v : speeds) {
    if (core::stop_signal()) break;  // interrupted: the speeds so far, and "interrupted" in the JSON
    const analysis::StabilityPoint p = analysis::stability_at(model, v);
    if (!p.ok) {  // that speed's outcome; the other speeds are kept
      failed.push_back({{"speed", v}, {"message", p.message}});
      continue;
    }
    int i = 0;
    for (const analysis::Mode& m : p.modes) {
      const bool h = p.has_hunting && m.eigenvalue == p.hunting.eigenvalue;
      out.csv += fmt::format("{:.6g},{},{:.9g},{:.9g},{:.9g},{:.6g},{}\n", v, i++, m.eigenvalue.real(),
                             m.eigenvalue.imag(), m.frequency, m.damping_ratio, h ? 1 : 0);
    }
    if (p.has_hunting)
      hunting.push_back({{"speed", v}, {"frequency", p.hunting.frequency}, {"real", p.hunting.eigenvalue.real()},
                         {"damping_ratio", p.hunting.damping_ratio}});
  }
  // The search scans the same speeds (interrupted: not at all, its scan would take as long again); one speed gives
  // its modes only, and the message says how its hunting mode stands.
  const bool search = speeds.size() >= 2 && !core::stop_signal();
  const analysis::CriticalSpeed cs = search ? analysis::critical_speed(model, speeds, 1e-3) : analysis::CriticalSpeed{};
  std::string message = cs.summary.message;
  if (speeds.size() == 1 && !core::stop_signal()) {
    const double v = speeds.front();
    if (!failed.empty()) {
      message = fmt::format("no result at {} m/s ({})", v, failed[0]["message"].get<std::string>());
    } else if (hunting.empty()) {
      message = fmt::format("no hunting mode at {} m/s", v);
    } else {
      const double re = hunting[0]["real"].get<double>();
      message = fmt::format("the hunting mode at {} m/s is {} (real part {:.4g} 1/s, {:.4g} Hz)", v,
                            re < 0 ? "stable" : "unstable", re, hunting[0]["frequency"].get<double>());
    }
    message += "; a critical speed needs two or more speeds";
  }
  out.json = {{"method", method_name},
              {"critical_speed", cs.found ? nlohmann::json(cs.speed) : nlohmann::json()},
              {"critical_frequency", cs.found ? nlohmann::json(cs.frequency) : nlohmann::json()},
              {"message", message},
              {"search", search ? solve::to_string(cs.summary.termination) : "not_searched"},
              {"hunting", hunting},
              {"failed", failed}};
  if (core::stop_signal()) out.json["interrupted"] = core::stop_message();
  return out;
}

}  // namespace wheelset::io
