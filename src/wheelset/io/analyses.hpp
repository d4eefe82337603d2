#pragma once
// The analyses of a case as both front ends report them: the command-line tool (apps/wheelset) and the Python
// module (python/). One implementation, so that the two agree by construction (docs/python.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wheelset/analysis/limit_cycle.hpp"
#include "wheelset/analysis/steady_state.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::io {

/// The case's simulation options at a speed; `distance` > 0 [m] sets the end time to distance / speed.
solve::SimulationOptions simulation_at(const Case& c, double speed, double distance);

/// One limit-cycle run of the case on its own contact model (rigid or elastic) at `speed` [m/s] from the initial
/// lateral offset `y0` [m] over `distance` [m] (0: the case's end time).
analysis::LimitCycleResult limit_cycle_run(const Case& c, double speed, double y0, double distance);

/// A steady state as `wheelset steady --json` prints it (`flexible`: with the rails' deflections).
nlohmann::json steady_json(const analysis::SteadyState& s, bool flexible);

/// A Hertz patch as `wheelset hertz --json` prints it (SI values: a, b, p0, approach, A, B, m, n, E_star).
nlohmann::json hertz_json(const contact::HertzPatch& p, double A, double B, const contact::Elastic& elastic);

/// The linear analysis over speeds: eigenvalues.csv and stability.json of `wheelset stability`.
struct StabilityReport {
  std::string csv;
  nlohmann::json json;
};
/// `method`: "classical" | "full"; `name` names the case in the CSV's comment line.
StabilityReport stability_report(const Case& c, const std::vector<double>& speeds, const std::string& method,
                                 const std::string& name);

}  // namespace wheelset::io
