#pragma once
// Output of a time simulation: the time-series CSV (a header naming every quantity and its unit) and the
// summary JSON (termination reason, events, maxima, counts). Columns and keys: docs/outputs.md.

#include <nlohmann/json.hpp>
#include <string>

#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/io/series_sink.hpp"
#include "wheelset/solve/simulate.hpp"
#include "wheelset/solve/simulate_elastic.hpp"

namespace wheelset::io {

/// v as JSON, or null when it is not finite or a "none yet" sentinel (|v| >= 1e299, e.g. a minimum never updated).
nlohmann::json finite_or_null(double v);

/// The CSV header line (with newline) for a model.
std::string timeseries_header(const dynamics::WheelsetModel& model);
/// Appends one row for a sample.
void append_timeseries_row(SeriesSink& out, const dynamics::WheelsetModel& model, const solve::Sample& s);
/// Nadal limit of the flanging wheel at this sample: the wheel on its flange (or with the larger L/V), with its
/// maximum flange angle and the flange friction.
double flanging_nadal_limit(const dynamics::WheelsetModel& model, const dynamics::Evaluation& e);
/// The summary of a run. `wall_seconds` is the measured wall time of the integration.
nlohmann::json summary_json(const dynamics::WheelsetModel& model, const solve::SimulationResult& r, double wall_seconds);
/// The same for the elastic normal contact: the states, then per wheel its lowest gap (its height above the rail
/// when flying), normal force, L, V, L/V and flange-crown height, and two patch slots (the patch nearest the
/// field side first: tread, then flange) with penetration, normal force, contact angle and wheel profile t.
std::string elastic_timeseries_header(const dynamics::ElasticModel& model);
void append_elastic_timeseries_row(SeriesSink& out, const solve::ElasticSample& s);
nlohmann::json elastic_summary_json(const dynamics::ElasticModel& model, const solve::ElasticResult& r,
                                    double wall_seconds);
/// The events of a run: time, distance travelled, kind, wheel (and a landing's flight height and duration).
nlohmann::json events_json(const std::vector<solve::EventRecord>& events, double speed);
/// One classified run (limit-cycle and bifurcation commands); `with_cycles` adds its list of cycles.
nlohmann::json limit_cycle_json(const analysis::LimitCycleResult& r, bool with_cycles);

}  // namespace wheelset::io
