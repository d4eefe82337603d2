#include "wheelset/io/run_output.hpp"

#include <fmt/format.h>

namespace wheelset::io {

using dynamics::Evaluation;
using dynamics::WheelsetModel;

std::string timeseries_header(const WheelsetModel& model) {
  std::string h = "t [s],y [m],yd [m/s],psi [rad],psid [rad/s],beta [rad/s]";
  if (model.config().rails.flexible)
    h += ",y_rail_left [m],yd_rail_left [m/s],y_rail_right [m],yd_rail_right [m/s]";
  h += ",z [m],phi [rad],spin_rate [rad/s]";
  for (const char* w : {"left", "right"})
    h += fmt::format(",N_{0} [N],xi_{0} [-],eta_{0} [-],spin_{0} [1/m],Fx_{0} [N],Fy_{0} [N],Mz_{0} [N m],"
                     "r_{0} [m],delta_{0} [rad],flange_{0} [-],lead_{0} [m],L_{0} [N],V_{0} [N],LV_{0} [-]",
                     w);
  h += ",contact_mode [-],N_second [N],nadal_limit [-],lateral_force_norm [-],yaw_moment_norm [-]\n";
  return h;
}

double flanging_nadal_limit(const WheelsetModel& model, const Evaluation& e) {
  const dynamics::GeometryLimits lim = model.geometry().limits();
  int w = e.LV[0] >= e.LV[1] ? 0 : 1;
  if (e.contact[0].geometry.flange != e.contact[1].geometry.flange) w = e.contact[0].geometry.flange ? 0 : 1;
  const double angle = w == 0 ? lim.max_flange_angle_left : lim.max_flange_angle_right;
  return dynamics::nadal_limit(angle, model.config().contact.mu_flange);
}

void append_timeseries_row(std::string& csv, const WheelsetModel& model, const solve::Sample& s) {
  const Evaluation& e = s.e;
  fmt::format_to(std::back_inserter(csv), "{:.9g}", s.t);
  for (double v : s.x) fmt::format_to(std::back_inserter(csv), ",{:.10g}", v);
  fmt::format_to(std::back_inserter(csv), ",{:.10g},{:.10g},{:.10g}", e.g.z, e.g.phi, e.spin_rate);
  for (int i = 0; i < 2; ++i) {
    const dynamics::ContactState& c = e.contact[i];
    fmt::format_to(std::back_inserter(csv), ",{:.9g},{:.6g},{:.6g},{:.6g},{:.9g},{:.9g},{:.6g},{:.9g},{:.6g},{},{:.6g},{:.9g},{:.9g},{:.6g}",
                   c.N, c.xi, c.eta, c.spin, c.Fx, c.Fy, c.Mz, c.geometry.r, c.geometry.delta,
                   c.geometry.flange ? 1 : 0, c.lead, e.L[i], e.V[i], e.LV[i]);
  }
  fmt::format_to(std::back_inserter(csv), ",{},{:.9g},{:.6g},{:.6g},{:.6g}\n", static_cast<int>(e.mode),
                 e.contacts > 2 ? e.contact[2].N : 0.0, flanging_nadal_limit(model, e),
                 model.normalized_lateral_force(e), model.normalized_yaw_moment(e));
}

nlohmann::json summary_json(const WheelsetModel& model, const solve::SimulationResult& r, double wall_seconds) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& ev : r.events) events.push_back({{"time", ev.t}, {"kind", std::string(dynamics::to_string(ev.kind))}, {"wheel", core::to_string(ev.wheel)}});
  auto finite_or_null = [](double v) { return std::isfinite(v) && std::abs(v) < 1e299 ? nlohmann::json(v) : nlohmann::json(); };
  return {
      {"termination", std::string(solve::termination_name(r.termination))},
      {"termination_time", r.t_end},
      {"message", r.message},
      {"events", events},
      {"max_abs_y", r.max_abs_y},
      {"impact_energy", r.impact_energy},
      {"hop_strikes", r.hop_strikes},
      {"tread_jumps", r.tread_jumps},
      {"max_LV", {{"left", r.max_LV[0]}, {"right", r.max_LV[1]}}},
      {"min_N", {{"left", finite_or_null(r.min_N[0])}, {"right", finite_or_null(r.min_N[1])}}},
      {"counts",
       {{"steps", r.counts.steps},
        {"rhs_evaluations", r.counts.rhs_evaluations},
        {"failed_steps", r.counts.failed_steps},
        {"model_evaluations", r.evaluations},
        {"normal_force_iterations", r.normal_iterations}}},
      {"speed", model.config().speed},
      {"axle_load", model.axle_load()},
      {"wall_time", wall_seconds},
  };
}

nlohmann::json limit_cycle_json(const analysis::LimitCycleResult& r, bool with_cycles) {
  const analysis::CycleVerdict& v = r.verdict;
  nlohmann::json j = {{"speed", r.speed},
                      {"initial_y", r.initial_y},
                      {"outcome", std::string(analysis::outcome_name(v.outcome))},
                      {"amplitude", v.amplitude},
                      {"amplitude_min", v.amplitude_min},
                      {"amplitude_max", v.amplitude_max},
                      {"frequency", v.frequency},
                      {"period_cycles", v.period_cycles},
                      {"time", r.time},
                      {"max_abs_y", r.max_abs_y},
                      {"max_LV", r.max_LV},
                      {"flange_strikes", r.flange_strikes},
                      {"message", v.message},
                      {"termination_message", r.message}};
  if (with_cycles) {
    nlohmann::json cycles = nlohmann::json::array();
    for (const analysis::Cycle& c : r.cycles) cycles.push_back({c.t, c.amplitude, c.offset, c.period});
    j["cycles"] = std::move(cycles);  // [time [s], amplitude [m], offset [m], period [s]] per cycle
  }
  return j;
}

}  // namespace wheelset::io
