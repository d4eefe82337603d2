// wheelset._core: the C++ library for Python (pybind11). A thin layer: each function reads its inputs, releases
// the GIL for the computation and hands back plain values (JSON text, bytes, lists); python/wheelset/__init__.py
// turns them into dicts and NumPy arrays. The analyses are those of the command-line tool (io/analyses.hpp), so
// the two agree by construction; errors are the tool's, as Python exceptions (docs/python.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "wheelset/contact/creep_law.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/analyses.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/run_case.hpp"
#include "wheelset/io/run_output.hpp"

namespace py = pybind11;
using namespace wheelset;

namespace {

using CasePtr = std::shared_ptr<io::Case>;

py::tuple run(const CasePtr& c) {
  io::RunRecord rec;
  {
    py::gil_scoped_release unlocked;
    rec = io::run_case(*c, true, true);
  }
  return py::make_tuple(rec.summary.dump(), py::bytes(rec.timeseries_npy), rec.criteria_series, rec.line);
}

std::string steady(const CasePtr& c, double y, double yaw, double station, const std::string& two_point,
                   double lateral_force) {
  py::gil_scoped_release unlocked;
  dynamics::ContactMode mode = dynamics::ContactMode::single;
  if (two_point == "left") mode = dynamics::ContactMode::two_point_left;
  else if (two_point == "right") mode = dynamics::ContactMode::two_point_right;
  else if (!two_point.empty()) throw InputError("two_point must be 'left', 'right' or None, not '" + two_point + "'");
  const dynamics::WheelsetModel m(c->model, c->geometry, c->track);
  const analysis::SteadyState s = analysis::steady_state(
      m, {require_finite(y, "y", "m"), require_finite(yaw, "yaw", "rad"), require_finite(station, "station", "m"), mode,
          require_finite(lateral_force, "lateral_force", "N")});
  nlohmann::json j = io::steady_json(s, c->model.rails.flexible);
  j["yaw"] = yaw;
  return j.dump();
}

/// The rigid contact constraint of the case's geometry at each y (and one yaw): column name -> values.
py::dict contact_table(const CasePtr& c, const std::vector<double>& ys, double psi) {
  static const char* names[] = {"z", "phi", "z_y", "phi_y", "r_left", "r_right", "delta_left", "delta_right",
                                "axial_left", "axial_right", "flange_left", "flange_right"};
  constexpr int n = sizeof(names) / sizeof(names[0]);
  std::vector<std::vector<double>> cols(n, std::vector<double>(ys.size()));
  {
    py::gil_scoped_release unlocked;
    require_finite(psi, "psi", "rad");
    dynamics::ConstraintGeometry g;
    for (std::size_t i = 0; i < ys.size(); ++i) {
      c->geometry->at(require_finite(ys[i], "y", "m"), psi, g);
      const double v[n] = {g.z, g.phi, g.z_y, g.phi_y, g.wheel[0].r, g.wheel[1].r, g.wheel[0].delta,
                           g.wheel[1].delta, g.wheel[0].axial, g.wheel[1].axial, g.wheel[0].flange ? 1.0 : 0.0,
                           g.wheel[1].flange ? 1.0 : 0.0};
      for (int k = 0; k < n; ++k) cols[k][i] = v[k];
    }
  }
  py::dict d;
  for (int k = 0; k < n; ++k) d[names[k]] = std::move(cols[k]);
  return d;
}

/// Creep forces of one contact for each creepage triple (xi[i], eta[i], spin[i]): (Fx, Fy, Mz) lists.
py::tuple creep(const std::string& law_name, const std::vector<double>& xi, const std::vector<double>& eta,
                const std::vector<double>& spin, double load, double a, double b, double G, double nu, double mu,
                double speed) {
  if (xi.size() != eta.size() || xi.size() != spin.size())
    throw InputError("creep: xi, eta and spin must have the same length");
  std::vector<double> Fx(xi.size()), Fy(xi.size()), Mz(xi.size());
  {
    py::gil_scoped_release unlocked;
    const auto law = contact::make_creep_law(law_name);
    contact::ContactInput in;
    in.N = load;
    in.a = a;
    in.b = b;
    in.elastic = contact::Elastic::from_G_nu(G, nu);
    in.mu = mu;
    in.speed = speed;
    if (in.N > 0 && (in.a <= 0 || in.b <= 0)) throw InputError("a and b must be > 0 when load > 0");
    for (std::size_t i = 0; i < xi.size(); ++i) {
      const contact::Creepage s{xi[i], eta[i], spin[i]};
      contact::validate_input(s, in);
      const contact::CreepForce f = law->evaluate(s, in);
      Fx[i] = f.Fx + 0.0;
      Fy[i] = f.Fy + 0.0;
      Mz[i] = f.Mz + 0.0;
    }
  }
  return py::make_tuple(Fx, Fy, Mz);
}

std::string hertz(double load, double A, double B, double G, double nu) {
  const contact::Elastic el = contact::Elastic::from_G_nu(G, nu);
  return io::hertz_json(contact::hertz(load, A, B, el), A, B, el).dump();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "wheelset's C++ library (use the package wheelset, not this module)";
  m.attr("version") = WHEELSET_VERSION;
  // DomainError derives from InputError in C++; pybind11 tries the later registration first.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<IoError>(m, "IoError", PyExc_OSError);

  py::class_<io::Case, CasePtr>(m, "Case")
      .def_property_readonly("file", [](const io::Case& c) { return c.file.string(); })
      .def_property_readonly("title", [](const io::Case& c) { return c.title; })
      .def_property_readonly("speed", [](const io::Case& c) { return c.model.speed; })
      .def_property_readonly("contact_model", [](const io::Case& c) { return c.model.contact.normal; })
      .def_property_readonly("flexible_rails", [](const io::Case& c) { return c.model.rails.flexible; })
      .def_property_readonly("end_time", [](const io::Case& c) { return c.simulation.end_time; })
      .def_property_readonly("output_interval", [](const io::Case& c) { return c.simulation.output_interval; });

  m.def(
      "load_case",
      [](const std::string& file, const std::vector<std::string>& overrides) {
        return std::make_shared<io::Case>(io::read_case(file, overrides));
      },
      py::arg("file"), py::arg("overrides"), py::call_guard<py::gil_scoped_release>());
  m.def("run", &run, py::arg("case"));
  m.def(
      "stability",
      [](const CasePtr& c, const std::vector<double>& speeds, const std::string& method) {
        const io::StabilityReport r = io::stability_report(*c, speeds, method, c->file.string());
        return std::make_pair(r.json.dump(), r.csv);
      },
      py::arg("case"), py::arg("speeds"), py::arg("method"), py::call_guard<py::gil_scoped_release>());
  m.def("steady", &steady, py::arg("case"), py::arg("y"), py::arg("yaw"), py::arg("station"), py::arg("two_point"),
        py::arg("lateral_force"));
  m.def(
      "limit_cycle",
      [](const CasePtr& c, double speed, double y0, double distance) {
        return io::limit_cycle_json(io::limit_cycle_run(*c, speed, y0, distance), true).dump();
      },
      py::arg("case"), py::arg("speed"), py::arg("initial_y"), py::arg("distance"),
      py::call_guard<py::gil_scoped_release>());
  m.def("contact_table", &contact_table, py::arg("case"), py::arg("y"), py::arg("psi"));
  m.def("creep", &creep, py::arg("law"), py::arg("xi"), py::arg("eta"), py::arg("spin"), py::arg("load"), py::arg("a"),
        py::arg("b"), py::arg("G"), py::arg("nu"), py::arg("mu"), py::arg("speed"));
  m.def("creep_laws", &contact::creep_law_names);
  m.def("hertz", &hertz, py::arg("load"), py::arg("A"), py::arg("B"), py::arg("G"), py::arg("nu"));
  m.def("curvatures", [](double wheel_radius, double wheel_transverse, double rail_transverse) {
    const contact::Curvatures k = contact::curvatures_from_radii(wheel_radius, wheel_transverse, rail_transverse);
    return std::make_pair(k.A, k.B);
  });
}
