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

void append_timeseries_row(SeriesSink& out, const WheelsetModel& model, const solve::Sample& s) {
  const Evaluation& e = s.e;
  out.number(s.t, 9);
  for (double v : s.x) out.number(v, 10);
  for (double v : {e.g.z, e.g.phi, e.spin_rate}) out.number(v, 10);
  for (int i = 0; i < 2; ++i) {
    const dynamics::ContactState& c = e.contact[i];
    out.number(c.N, 9);
    for (double v : {c.xi, c.eta, c.spin}) out.number(v, 6);
    out.number(c.Fx, 9);
    out.number(c.Fy, 9);
    out.number(c.Mz, 6);
    out.number(c.geometry.r, 9);
    out.number(c.geometry.delta, 6);
    out.integer(c.geometry.flange ? 1 : 0);
    out.number(c.lead, 6);
    out.number(e.L[i], 9);
    out.number(e.V[i], 9);
    out.number(e.LV[i], 6);
  }
  out.integer(static_cast<int>(e.mode));
  out.number(e.contacts > 2 ? e.contact[2].N : 0.0, 9);
  for (double v : {flanging_nadal_limit(model, e), model.normalized_lateral_force(e), model.normalized_yaw_moment(e)})
    out.number(v, 6);
  out.end_row();
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) && std::abs(v) < 1e299 ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json events_json(const std::vector<solve::EventRecord>& events, double speed) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& ev : events) {
    nlohmann::json j = {{"time", ev.t},
                        {"distance", speed * ev.t},
                        {"kind", std::string(dynamics::to_string(ev.kind))},
                        {"wheel", core::to_string(ev.wheel)}};
    if (std::isfinite(ev.height)) j["height"] = ev.height;
    if (std::isfinite(ev.duration)) j["duration"] = ev.duration;
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::json summary_json(const WheelsetModel& model, const solve::SimulationResult& r, double wall_seconds) {
  const nlohmann::json events = events_json(r.events, model.config().speed);
  return {
      {"termination", std::string(solve::termination_name(r.termination))},
      {"termination_time", r.t_end},
      {"message", r.message},
      {"events", events},
      {"max_abs_y", r.max_abs_y},
      {"impact_energy", r.impact_energy},
      {"zeno_strikes", r.zeno_strikes},
      {"max_hop", r.max_hop},
      {"hop_tolerance", model.hop_tolerance()},
      {"tread_jumps", r.tread_jumps},
      {"max_LV", {{"left", r.max_LV[0]}, {"right", r.max_LV[1]}}},
      {"min_N", {{"left", finite_or_null(r.min_N[0])}, {"right", finite_or_null(r.min_N[1])}}},
      {"counts",
       {{"steps", r.counts.steps},
        {"rhs_evaluations", r.counts.rhs_evaluations},
        {"failed_steps", r.counts.failed_steps},
        {"model_evaluations", r.evaluations},
        {"normal_force_iterations", r.normal_iterations}}},
      {"method", std::string(solve::method_name(r.method))},
      {"stiffness_ratio", finite_or_null(r.stiffness_ratio)},
      {"speed", model.config().speed},
      {"axle_load", model.axle_load()},
      {"wall_time", wall_seconds},
  };
}

std::string elastic_timeseries_header(const dynamics::ElasticModel& model) {
  std::string h = "t [s],y [m],yd [m/s],z [m],zd [m/s],phi [rad],phid [rad/s],psi [rad],psid [rad/s],beta [rad/s]";
  if (model.config().rails.flexible)
    h += ",y_rail_left [m],yd_rail_left [m/s],y_rail_right [m],yd_rail_right [m/s]";
  h += ",spin_rate [rad/s]";
  for (const char* w : {"left", "right"}) {
    h += fmt::format(",height_{0} [m],N_{0} [N],L_{0} [N],V_{0} [N],LV_{0} [-],tip_height_{0} [m],patches_{0} [-]", w);
    for (int k = 1; k <= 2; ++k)
      h += fmt::format(",penetration_{0}{1} [m],N_{0}{1} [N],angle_{0}{1} [rad],wheel_t_{0}{1} [m]", w, k);
  }
  return h + "\n";
}

void append_elastic_timeseries_row(SeriesSink& out, const solve::ElasticSample& s) {
  const dynamics::ElasticEvaluation& e = s.e;
  out.number(s.t, 9);
  for (double v : s.x) out.number(v, 10);
  out.number(e.spin_rate, 10);
  for (int i = 0; i < 2; ++i) {
    // The wheel's patches, the one nearest the field side (largest t) first.
    const dynamics::Patch* slot[2] = {nullptr, nullptr};
    int count = 0;
    for (int k = 0; k < e.patches; ++k) {
      const dynamics::Patch& p = e.patch[static_cast<std::size_t>(k)];
      if (p.wheel != i) continue;
      ++count;
      if (!slot[0] || p.wheel_t > slot[0]->wheel_t) {
        slot[1] = slot[0];
        slot[0] = &p;
      } else if (!slot[1] || p.wheel_t > slot[1]->wheel_t) {
        slot[1] = &p;
      }
    }
    for (double v : {e.height[i], e.N[i], e.L[i], e.V[i]}) out.number(v, 9);
    out.number(e.LV[i], 6);
    out.number(e.tip_height[i], 9);
    out.integer(count);
    for (const dynamics::Patch* p : slot) {
      if (p) {
        out.number(p->penetration, 9);
        out.number(p->N, 9);
        out.number(p->angle, 6);
        out.number(p->wheel_t, 9);
      } else {
        for (int k = 0; k < 4; ++k) out.empty();
      }
    }
  }
  out.end_row();
}

nlohmann::json elastic_summary_json(const dynamics::ElasticModel& model, const solve::ElasticResult& r,
                                    double wall_seconds) {
  return {
      {"normal", "elastic"},
      {"termination", std::string(solve::termination_name(r.termination))},
      {"termination_time", r.t_end},
      {"message", r.message},
      {"events", events_json(r.events, model.inputs().speed)},
      {"max_abs_y", r.max_abs_y},
      {"max_LV", {{"left", r.max_LV[0]}, {"right", r.max_LV[1]}}},
      {"min_N", {{"left", finite_or_null(r.min_N[0])}, {"right", finite_or_null(r.min_N[1])}}},
      {"max_penetration", r.max_penetration},
      {"max_lift_height", {{"left", r.max_height[0]}, {"right", r.max_height[1]}}},
      {"flight_time", {{"left", r.flight_time[0]}, {"right", r.flight_time[1]}}},
      {"non_hertzian_steps", r.non_hertzian},
      {"counts",
       {{"steps", r.counts.steps},
        {"rhs_evaluations", r.counts.rhs_evaluations},
        {"failed_steps", r.counts.failed_steps},
        {"model_evaluations", r.evaluations}}},
      {"method", std::string(solve::method_name(r.method))},
      {"stiffness_ratio", finite_or_null(r.stiffness_ratio)},
      {"speed", model.inputs().speed},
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
