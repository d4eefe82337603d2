// wheelset hertz: the Hertz normal contact problem for one contact.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/io/analyses.hpp"

namespace wheelset::cli {
namespace {

constexpr double unset = std::numeric_limits<double>::quiet_NaN();

struct HertzOptions {
  double load = unset;                 // N
  double A = unset, B = unset;         // 1/m
  double wheel_radius = unset;         // m, rolling radius
  double wheel_transverse = unset;     // m, signed (concave negative), inf = flat
  double rail_transverse = unset;      // m, signed, inf = flat
  double G = unset, nu = unset;        // Pa, -
  double E = unset;                    // Pa (same E, nu for both bodies)
  bool json = false;
};

void run(const HertzOptions& o) {
  using namespace contact;
  require_non_negative(o.load, "--load", "N");
  Curvatures k;
  const bool have_AB = !std::isnan(o.A) || !std::isnan(o.B);
  const bool have_radii = !std::isnan(o.wheel_radius) || !std::isnan(o.wheel_transverse) || !std::isnan(o.rail_transverse);
  if (have_AB == have_radii)
    throw InputError("give either --A and --B, or --wheel-radius, --wheel-transverse-radius and --rail-transverse-radius");
  if (have_AB) {
    if (std::isnan(o.A) || std::isnan(o.B)) throw InputError("give both --A and --B (the gap coefficients)");
    k.A = require_finite(o.A, "--A", "1/m");
    k.B = require_finite(o.B, "--B", "1/m");
  } else {
    if (std::isnan(o.wheel_radius) || std::isnan(o.wheel_transverse) || std::isnan(o.rail_transverse))
      throw InputError("the radii form needs all of --wheel-radius, --wheel-transverse-radius, --rail-transverse-radius");
    k = curvatures_from_radii(o.wheel_radius, o.wheel_transverse, o.rail_transverse);
  }
  Elastic el;
  const bool have_E = !std::isnan(o.E);
  const bool have_G = !std::isnan(o.G);
  if (have_E && have_G) throw InputError("give either --G or --E, not both");
  const double nu = std::isnan(o.nu) ? 0.28 : o.nu;
  if (have_E) el = Elastic::from_two_bodies(o.E, nu, o.E, nu);
  else el = Elastic::from_G_nu(have_G ? o.G : 8.0e10, nu);

  const HertzPatch p = hertz(o.load, k.A, k.B, el);
  if (o.json) {
    fmt::print("{}\n", io::hertz_json(p, k.A, k.B, el).dump());
  } else {
    fmt::print("A = {:.6g} 1/m, B = {:.6g} 1/m, E* = {:.6g} Pa\n", k.A, k.B, el.contact_modulus());
    fmt::print("a = {:.6g} m (rolling), b = {:.6g} m (lateral), p0 = {:.6g} Pa, approach = {:.6g} m\n",
               p.a, p.b, p.p0, p.approach);
  }
}

}  // namespace

void register_hertz(CLI::App& app) {
  auto o = std::make_shared<HertzOptions>();
  CLI::App* c = app.add_subcommand("hertz", "Hertz normal contact: semi-axes, maximum pressure and approach");
  c->add_option("--load", o->load, "normal load N [N], >= 0")->required();
  c->add_option("--A", o->A, "gap coefficient A of h = A x^2 + B y^2, x rolling [1/m]");
  c->add_option("--B", o->B, "gap coefficient B, y lateral [1/m]");
  c->add_option("--wheel-radius", o->wheel_radius, "wheel rolling radius [m]");
  c->add_option("--wheel-transverse-radius", o->wheel_transverse,
                "wheel profile radius at the contact [m]; convex > 0, concave (throat) < 0, inf = flat");
  c->add_option("--rail-transverse-radius", o->rail_transverse, "rail head profile radius [m]; convex > 0, inf = flat");
  c->add_option("--G", o->G, "combined shear modulus [Pa] (default 8e10)");
  c->add_option("--E", o->E, "Young's modulus of both bodies [Pa] (alternative to --G)");
  c->add_option("--nu", o->nu, "Poisson's ratio, in (0, 0.5) (default 0.28)");
  c->add_flag("--json", o->json, "print one JSON object with SI values (keys a, b, p0, approach)");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
