#pragma once
// One run of a case on its contact model (rigid or elastic), with its running-safety assessment: what
// `wheelset run` writes and what each point of `wheelset sweep` records (docs/outputs.md, docs/criteria.md).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wheelset/analysis/criteria.hpp"
#include "wheelset/dynamics/elastic_model.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::io {

struct RunRecord {
  nlohmann::json summary;          ///< summary.json: termination, events, maxima, counts and "criteria"
  std::string timeseries;          ///< timeseries.csv (empty unless asked for)
  std::string timeseries_npy;      ///< timeseries.npy, the same rows as doubles (empty unless asked for)
  std::string criteria_series;     ///< criteria.csv: each criterion's processed signal and limit (if asked for)
  solve::Termination termination = solve::Termination::end_time;
  std::string line;                ///< the run in one line
};

/// Where a run streams its time series as it goes (the .npy file only with `npy`), instead of holding it.
struct SeriesFiles {
  core::AtomicFile* csv = nullptr;
  core::AtomicFile* npy = nullptr;
};

/// Runs the case. `series`: also build the time series and the criteria's signals (a sweep keeps only the
/// summary); `npy`: the time series as a .npy file as well; `stream`: write the time series to these files as the
/// run goes (RunRecord::timeseries and timeseries_npy stay empty; the caller commits the files); `progress`: called
/// with the time of every output sample [s] (a progress line). Throws InputError for a case that cannot run (an
/// initial state off the table, ...).
RunRecord run_case(const Case& c, bool series, bool npy = false, const SeriesFiles* stream = nullptr,
                   const std::function<void(double t)>& progress = {});

/// The wheel forces of output samples at the case's output interval (samples off that grid, such as the last one
/// at the termination time, are skipped), for the criteria.
class ForceRecorder {
 public:
  ForceRecorder(double axle_load, double speed, double mu, double dt);
  void add(double t, const dynamics::Evaluation& e);
  void add(double t, const dynamics::ElasticEvaluation& e);
  const analysis::ForceSeries& series() const { return f_; }

 private:
  bool on_grid(double t) const;
  void push(double t, const double L[2], const double V[2], const double angle[2]);
  analysis::ForceSeries f_;
};

/// The criteria as summary.json carries them (key: criterion name).
nlohmann::json criteria_json(const std::vector<analysis::Criterion>& criteria);
/// criteria.csv: t, s, then per criterion its processed signal and limit (empty where not compared).
std::string criteria_csv(const analysis::ForceSeries& f, const std::vector<analysis::Criterion>& criteria);

}  // namespace wheelset::io
