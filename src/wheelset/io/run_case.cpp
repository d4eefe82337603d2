#include "wheelset/io/run_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "wheelset/core/error.hpp"
#include "wheelset/geometry/contact_search.hpp"
#include "wheelset/io/run_output.hpp"

namespace wheelset::io {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The first output sample with a wheel on its flange (contact angle at or above the flange threshold), and the
// distances from there to the climb (flange_climb) and to the derailment (derailed; the rigid model's wheel_climb).
void flange_contact(nlohmann::json& summary, const analysis::ForceSeries& f) {
  const double flange = geometry::SearchOptions{}.flange_angle_threshold;
  nlohmann::json first = nullptr;
  for (std::size_t i = 0; i < f.t.size() && first.is_null(); ++i)
    for (std::size_t k = 0; k < 2 && first.is_null(); ++k)
      if (f.angle[k][i] >= flange)
        first = {{"time", f.t[i]}, {"distance", f.speed * f.t[i]}, {"wheel", k == 0 ? "left" : "right"}};
  summary["first_flange_contact"] = first;
  nlohmann::json from = {{"flange_climb", nullptr}, {"derailment", nullptr}};
  if (!first.is_null())
    for (const auto& e : summary["events"]) {
      const std::string kind = e["kind"];
      const char* key = kind == "flange_climb" ? "flange_climb"
                        : kind == "derailed" || kind == "wheel_climb" ? "derailment"
                                                                      : nullptr;
      if (key && from[key].is_null()) from[key] = e["distance"].get<double>() - first["distance"].get<double>();
    }
  summary["from_flange_contact"] = from;
}

// The criteria of the recorded forces, into the summary (and their signals when asked for).
void assess(RunRecord& rec, const ForceRecorder& forces, bool series) {
  const analysis::ForceSeries& f = forces.series();
  flange_contact(rec.summary, f);
  if (f.t.size() < 2) {
    rec.summary["criteria"] = nlohmann::json::object();
    rec.summary["criteria_note"] = "not evaluated: fewer than two output samples";
    return;
  }
  const std::vector<analysis::Criterion> cs = analysis::evaluate_criteria(f);
  rec.summary["criteria"] = criteria_json(cs);
  if (series) rec.criteria_series = criteria_csv(f, cs);
}

/// The sink's time series into the record, or (streamed) the files completed.
void take_series(RunRecord& rec, SeriesSink& out, const SeriesFiles* stream) {
  out.finish();
  if (stream) return;
  rec.timeseries_npy = out.npy();
  rec.timeseries = out.take_csv();
}

RunRecord run_elastic(const Case& c, bool series, bool npy, const SeriesFiles* stream,
                      const std::function<void(double)>& progress) {
  const dynamics::ElasticModel model(c.model, c.profiles, c.track);
  RunRecord rec;
  SeriesSink out(npy);
  if (stream) out.stream_to(stream->csv, stream->npy);
  if (series) {
    out.header(elastic_timeseries_header(model));
    out.reserve(c.simulation.end_time / c.simulation.output_interval + 16, 320);
  }
  ForceRecorder forces(model.axle_load(), model.inputs().speed, c.model.contact.mu_flange, c.simulation.output_interval);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> x0 = solve::elastic_initial_vector(model, c.initial);
  const solve::ElasticResult r = solve::simulate_elastic(model, x0, c.simulation, [&](const solve::ElasticSample& s) {
    if (series) append_elastic_timeseries_row(out, s);
    forces.add(s.t, s.e);
    if (progress) progress(s.t);
  });
  const double wall = seconds_since(t0);
  rec.summary = elastic_summary_json(model, r, wall);
  rec.termination = r.termination;
  rec.line = fmt::format(
      "{}: {} at t = {:.4f} s ({}); elastic contact: max |y| = {:.4g} m, max L/V = {:.3f} / {:.3f}, max "
      "penetration {:.3g} mm, max lift {:.3g} / {:.3g} mm; {} steps ({}), {:.3f} s wall",
      c.file.string(), solve::termination_name(r.termination), r.t_end, r.message, r.max_abs_y, r.max_LV[0],
      r.max_LV[1], r.max_penetration * 1e3, r.max_height[0] * 1e3, r.max_height[1] * 1e3, r.counts.steps,
      solve::method_name(r.method), wall);
  assess(rec, forces, series);
  take_series(rec, out, stream);
  return rec;
}

}  // namespace

RunRecord run_case(const Case& c, bool series, bool npy, const SeriesFiles* stream,
                   const std::function<void(double)>& progress) {
  WHEELSET_ASSERT(!stream || series);
  if (c.model.contact.normal == "elastic") return run_elastic(c, series, npy, stream, progress);
  const dynamics::WheelsetModel model(c.model, c.geometry, c.track);
  RunRecord rec;
  SeriesSink out(npy);
  if (stream) out.stream_to(stream->csv, stream->npy);
  if (series) {
    out.header(timeseries_header(model));
    out.reserve(c.simulation.end_time / c.simulation.output_interval + 16, 400);
  }
  ForceRecorder forces(model.axle_load(), model.inputs().speed, c.model.contact.mu_flange, c.simulation.output_interval);
  const auto t0 = std::chrono::steady_clock::now();
  const solve::SimulationResult r = solve::simulate(model, c.initial, c.simulation, [&](const solve::Sample& s) {
    if (series) append_timeseries_row(out, model, s);
    forces.add(s.t, s.e);
    if (progress) progress(s.t);
  });
  const double wall = seconds_since(t0);
  rec.summary = summary_json(model, r, wall);
  rec.termination = r.termination;
  rec.line = fmt::format("{}: {} at t = {:.4f} s ({}); max |y| = {:.4g} m, max L/V = {:.3f} / {:.3f}; {} steps "
                         "({}), {:.3f} s wall",
                         c.file.string(), solve::termination_name(r.termination), r.t_end, r.message, r.max_abs_y,
                         r.max_LV[0], r.max_LV[1], r.counts.steps, solve::method_name(r.method), wall);
  assess(rec, forces, series);
  take_series(rec, out, stream);
  return rec;
}

ForceRecorder::ForceRecorder(double axle_load, double speed, double mu, double dt) {
  f_.dt = dt;
  f_.speed = speed;
  f_.mu = mu;
  f_.Q0 = {0.5 * axle_load, 0.5 * axle_load};
}

bool ForceRecorder::on_grid(double t) const {
  const double k = t / f_.dt;
  return std::abs(k - std::round(k)) < 1e-6 && (f_.t.empty() || t > f_.t.back());
}

void ForceRecorder::push(double t, const double L[2], const double V[2], const double angle[2]) {
  f_.t.push_back(t);
  for (std::size_t k = 0; k < 2; ++k) {
    f_.L[k].push_back(L[k]);
    f_.Q[k].push_back(V[k]);
    f_.angle[k].push_back(angle[k]);
  }
}

void ForceRecorder::add(double t, const dynamics::Evaluation& e) {
  if (!on_grid(t)) return;
  // In two-point contact contact[i] is the flange of wheel i, whose tread (contact[2]) has the smaller angle.
  const double angle[2] = {e.contact[0].geometry.delta, e.contact[1].geometry.delta};
  push(t, e.L, e.V, angle);
}

void ForceRecorder::add(double t, const dynamics::ElasticEvaluation& e) {
  if (!on_grid(t)) return;
  double angle[2] = {0, 0};  // a wheel in flight has no contact angle (Nadal does not apply)
  for (int k = 0; k < e.patches; ++k) {
    const dynamics::Patch& p = e.patch[static_cast<std::size_t>(k)];
    angle[p.wheel] = std::max(angle[p.wheel], p.angle);
  }
  push(t, e.L, e.V, angle);
}

nlohmann::json criteria_json(const std::vector<analysis::Criterion>& criteria) {
  nlohmann::json j = nlohmann::json::object();
  for (const analysis::Criterion& c : criteria) {
    j[c.name] = {{"standard", c.standard},
                 {"quantity", c.quantity},
                 {"value", finite_or_null(c.value)},
                 {"limit", finite_or_null(c.limit)},
                 {"utilisation", finite_or_null(c.utilisation)},
                 {"margin", finite_or_null(c.margin)},
                 {"wheel", c.wheel == 0 ? "left" : c.wheel == 1 ? "right" : "axle"},
                 {"exceeded", c.exceeded},
                 {"first_exceedance_time", finite_or_null(c.first_time)},
                 {"first_exceedance_distance", finite_or_null(c.first_distance)},
                 {"time_exceeded", c.time_exceeded},
                 {"distance_exceeded", c.distance_exceeded},
                 {"note", c.note}};
  }
  return j;
}

std::string criteria_csv(const analysis::ForceSeries& f, const std::vector<analysis::Criterion>& criteria) {
  std::string header = "t [s],s [m]";
  for (const analysis::Criterion& c : criteria)
    if (!c.signal.empty()) header += fmt::format(",{0},{0}_limit", c.name);
  SeriesSink out;
  out.header(header + '\n');
  const auto columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',') + 1);
  out.reserve(static_cast<double>(f.t.size()), 12 * columns);
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    out.number(f.t[i], 9);
    out.number(f.speed * f.t[i], 9);
    for (const analysis::Criterion& c : criteria) {
      if (c.signal.empty()) continue;
      for (double v : {c.signal[i], c.limit_signal[i]}) {
        if (std::isfinite(v))
          out.number(v, 6);
        else
          out.empty();
      }
    }
    out.end_row();
  }
  return out.take_csv();
}

}  // namespace wheelset::io
