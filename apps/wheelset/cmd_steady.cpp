// wheelset steady: steady-state curving and steering (docs/model.md §6), at one point or on a grid.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "commands.hpp"
#include "ranges.hpp"
#include "wheelset/analysis/steady_state.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/core/interrupt.hpp"
#include "wheelset/io/analyses.hpp"
#include "wheelset/io/case_file.hpp"

namespace wheelset::cli {
namespace {

struct SteadyOptions {
  std::string case_file, y_grid, yaw_grid, radii, out, two_point, lateral_force_grid;
  double y = 0, yaw = 0, station = 0, cant = 0, lateral_force = 0;
  std::vector<std::string> set;
  bool json = false;
  bool y_given = false, lateral_force_given = false;
};

/// --two-point left|right -> the contact mode; checks the options that go with it. Rigid rails: the wheelset sits at
/// the jump and the lateral force is given; flexible rails: y is given (it sets the flanging rail's deflection) and
/// the lateral force is an output.
dynamics::ContactMode contact_mode(const SteadyOptions& o, bool flexible) {
  const bool force_given = o.lateral_force_given || !o.lateral_force_grid.empty();
  if (o.two_point.empty()) {
    if (force_given)
      throw InputError("--lateral-force and --lateral-force-grid need --two-point left|right on rigid rails (with "
                       "single-point contact the lateral force is an output)");
    return dynamics::ContactMode::single;
  }
  if (flexible) {
    if (force_given)
      throw InputError("--lateral-force and --lateral-force-grid do not apply with --two-point on flexible rails "
                       "(rails.flexible = true): the rail equation splits tread and flange and the lateral force is "
                       "an output; give --y or --y-grid (the flanging rail deflects by about y minus the jump)");
    if (!o.y_given && o.y_grid.empty())
      throw InputError("--two-point on flexible rails (rails.flexible = true) needs the lateral displacement --y or "
                       "--y-grid: the flanging rail deflects by about y minus the wheel's contact jump");
  } else {
    if (o.y_given || !o.y_grid.empty())
      throw InputError("--y and --y-grid do not apply with --two-point on rigid rails: the wheelset sits at the "
                       "wheel's contact jump");
    if (!force_given)
      throw InputError("--two-point on rigid rails needs the applied lateral force: --lateral-force N or "
                       "--lateral-force-grid");
  }
  if (o.two_point == "left") return dynamics::ContactMode::two_point_left;
  if (o.two_point == "right") return dynamics::ContactMode::two_point_right;
  throw InputError(fmt::format("--two-point must be left or right, not '{}'", o.two_point));
}

void run(const SteadyOptions& o) {
  io::Case c = io::read_case(o.case_file, o.set);
  const bool flexible = c.model.rails.flexible;
  const dynamics::ContactMode mode = contact_mode(o, flexible);
  if (o.y_grid.empty() && o.yaw_grid.empty() && o.radii.empty() && o.lateral_force_grid.empty()) {
    const dynamics::WheelsetModel m(c.model, c.geometry, c.track);
    const analysis::SteadyState s = analysis::steady_state(m, {o.y, o.yaw, o.station, mode, o.lateral_force});
    nlohmann::json j = io::steady_json(s, flexible);
    j["yaw"] = o.yaw;
    if (o.json) fmt::print("{}\n", j.dump());
    else fmt::print("{}\n", j.dump(2));
    return;
  }
  if (o.out.empty())
    throw InputError("the grid mode (--y-grid, --yaw-grid, --radii, --lateral-force-grid) needs --out FILE.csv");
  const std::vector<double> ys = o.y_grid.empty() ? std::vector<double>{o.y} : parse_values(o.y_grid, "--y-grid");
  const std::vector<double> yaws = o.yaw_grid.empty() ? std::vector<double>{o.yaw} : parse_values(o.yaw_grid, "--yaw-grid");
  const std::vector<double> radii = o.radii.empty() ? std::vector<double>{0.0} : parse_values(o.radii, "--radii");
  // Two-point contact on rigid rails: the grid runs over the applied lateral force in place of y (y is the contact
  // jump); on flexible rails over y as in single-point contact.
  const bool two = mode != dynamics::ContactMode::single && !flexible;
  const std::vector<double> forces = o.lateral_force_grid.empty()
                                         ? std::vector<double>{o.lateral_force}
                                         : parse_values(o.lateral_force_grid, "--lateral-force-grid");
  const std::size_t outer = two ? forces.size() : ys.size();
  if (radii.size() * outer * yaws.size() > 100'000)
    throw InputError(fmt::format("the grid has {} points, more than 100000: use fewer values in --y-grid, --yaw-grid, "
                                 "--radii or --lateral-force-grid", radii.size() * outer * yaws.size()));
  std::string csv = fmt::format("# wheelset steady-state grid of {}\n", o.case_file);
  csv += "radius [m],y [m],yaw [rad],converged [-],beta [rad/s],beta_fraction [-],required_lateral_force [N],"
         "required_yaw_moment [N m],N_left [N],N_right [N],N_second [N],LV_left [-],LV_right [-],"
         "lateral_force_norm [-],yaw_moment_norm [-],flange_left [-],flange_right [-]\n";
  int failed = 0;
  for (double R : radii) {
    require_non_negative(R, "--radii value", "m");
    const track::Track t = R > 0 ? track::Track({{track::Segment::Kind::curve, 1e5, R, o.cant}}) : c.track;
    const dynamics::WheelsetModel m(c.model, c.geometry, t);
    for (std::size_t i = 0; i < outer; ++i)
      for (double yaw : yaws) {
        if (core::stop_signal()) break;  // interrupted: the points so far are written, marked below
        const double y = two ? 0.0 : ys[i], Q = two ? forces[i] : 0.0;  // (rigid two-point: y is the jump)
        const analysis::SteadyState s = analysis::steady_state(m, {y, yaw, R > 0 ? 10.0 : o.station, mode, Q});
        failed += s.converged ? 0 : 1;
        csv += fmt::format("{},{:.9g},{:.9g},{},{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n",
                           R, s.y, yaw, s.converged ? 1 : 0, s.beta, s.beta_fraction, s.required_lateral_force,
                           s.required_yaw_moment, s.e.contact[0].N, s.e.contact[1].N,
                           s.e.contacts > 2 ? s.e.contact[2].N : 0.0, s.e.LV[0], s.e.LV[1], s.lateral_force_norm,
                           s.yaw_moment_norm, s.e.contact[0].geometry.flange ? 1 : 0,
                           s.e.contact[1].geometry.flange ? 1 : 0);
      }
  }
  if (core::stop_signal()) csv += fmt::format("# {}: the grid is incomplete\n", core::stop_message());
  core::write_file_atomic(o.out, csv);
  const std::size_t n = radii.size() * outer * yaws.size();
  if (o.json) fmt::print("{}\n", nlohmann::json{{"file", o.out}, {"points", n}, {"not_converged", failed}}.dump());
  else if (mode != dynamics::ContactMode::single)
    fmt::print("wrote {} two-point steady states to {} ({} did not converge or had a normal force < 0)\n", n, o.out,
               failed);
  else fmt::print("wrote {} steady states to {} ({} did not converge)\n", n, o.out, failed);
}

}  // namespace

void register_steady(CLI::App& app) {
  auto o = std::make_shared<SteadyOptions>();
  CLI::App* c = app.add_subcommand("steady", "Steady state at a lateral displacement and yaw (spin equilibrium, forces, L/V)");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  CLI::Option* y_opt = c->add_option("--y", o->y, "lateral displacement [m] (default 0)");
  c->add_option("--yaw", o->yaw, "yaw angle (angle of attack) [rad] (default 0)");
  c->add_option("--station", o->station, "position on the case's track [m] (a constant curve there)");
  c->add_option("--y-grid", o->y_grid, "grid of y: FROM:TO:N or a,b,c [m]");
  c->add_option("--yaw-grid", o->yaw_grid, "grid of yaw: FROM:TO:N or a,b,c [rad]");
  c->add_option("--radii", o->radii, "curve radii a,b,c [m] (0 = tangent) for the grid");
  c->add_option("--cant", o->cant, "superelevation angle with --radii [rad] (default 0)");
  c->add_option("--two-point", o->two_point,
                 "two-point contact (tread + flange) on the left or right wheel; rigid rails: y is that wheel's "
                 "contact jump and the lateral force is given; flexible rails: y is given and the lateral force "
                 "is an output");
  CLI::Option* q_opt =
      c->add_option("--lateral-force", o->lateral_force, "applied lateral force Q_in along +y at the cg with --two-point on rigid rails [N]");
  c->add_option("--lateral-force-grid", o->lateral_force_grid,
                "grid of Q_in with --two-point on rigid rails: FROM:TO:N or a,b,c [N] (replaces --y-grid)");
  c->add_option("--out", o->out, "CSV file for the grid");
  c->add_option("--set", o->set, "override a case-file key (repeatable)");
  c->add_flag("--json", o->json, "print one JSON object");
  c->callback([o, y_opt, q_opt] {
    o->y_given = y_opt->count() > 0;
    o->lateral_force_given = q_opt->count() > 0;
    run(*o);
  });
}

}  // namespace wheelset::cli
