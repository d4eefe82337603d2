// wheelset creep: creep forces of one contact, at one point or along a creepage sweep.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "wheelset/contact/creep_law.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/atomic_file.hpp"

namespace wheelset::cli {
namespace {

struct CreepOptions {
  std::string law = "mvj";
  contact::Creepage s;
  double load = 0, a = 0, b = 0;
  double G = 8.0e10, nu = 0.28, mu = 0.3, speed = 0;
  // Sweep: vary one creepage from `from` to `to` in `points` points, the others held at their values.
  std::string sweep;  // "", "xi", "eta" or "spin"
  double from = 0, to = 0;
  int points = 101;
  std::string out;
  bool json = false;
};

double& swept(contact::Creepage& s, const std::string& which) {
  if (which == "xi") return s.xi;
  if (which == "eta") return s.eta;
  return s.phi;
}

void run(const CreepOptions& o) {
  using namespace contact;
  const auto law = make_creep_law(o.law);
  ContactInput c;
  c.N = o.load;
  c.a = o.a;
  c.b = o.b;
  c.elastic = Elastic::from_G_nu(o.G, o.nu);
  c.mu = o.mu;
  c.speed = o.speed;
  validate_input(o.s, c);
  if (c.N > 0 && (c.a <= 0 || c.b <= 0)) throw InputError("--a and --b must be > 0 when --load > 0");

  if (o.sweep.empty()) {
    CreepForce f = law->evaluate(o.s, c);
    f = {f.Fx + 0.0, f.Fy + 0.0, f.Mz + 0.0};  // print 0, not -0
    if (o.json) {
      fmt::print("{}\n", nlohmann::json{{"law", o.law}, {"Fx", f.Fx}, {"Fy", f.Fy}, {"Mz", f.Mz}}.dump());
    } else {
      fmt::print("law {}: Fx = {:.6g} N, Fy = {:.6g} N, Mz = {:.6g} N m\n", o.law, f.Fx, f.Fy, f.Mz);
    }
    return;
  }

  if (o.points < 2 || o.points > 1'000'000)
    throw InputError(fmt::format("--points must be between 2 and 1000000, got {}", o.points));
  require_finite(o.from, "--from", o.sweep == "spin" ? "1/m" : "");
  require_finite(o.to, "--to", o.sweep == "spin" ? "1/m" : "");
  if (o.out.empty()) throw InputError("--sweep needs --out FILE.csv");
  std::string csv = fmt::format("# wheelset creep sweep, law {}, N = {} N, a = {} m, b = {} m, G = {} Pa, nu = {}, mu = {}\n",
                                o.law, c.N, c.a, c.b, c.elastic.G, c.elastic.nu, c.mu);
  csv += "xi [-],eta [-],spin [1/m],Fx [N],Fy [N],Mz [N m]\n";
  Creepage s = o.s;
  for (int i = 0; i < o.points; ++i) {
    swept(s, o.sweep) = o.from + (o.to - o.from) * i / (o.points - 1);
    validate_input(s, c);
    const CreepForce f = law->evaluate(s, c);
    csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.xi, s.eta, s.phi, f.Fx, f.Fy, f.Mz);
  }
  core::write_file_atomic(o.out, csv);
  if (o.json) fmt::print("{}\n", nlohmann::json{{"law", o.law}, {"file", o.out}, {"points", o.points}}.dump());
  else fmt::print("wrote {} points to {}\n", o.points, o.out);
}

}  // namespace

void register_creep(CLI::App& app) {
  auto o = std::make_shared<CreepOptions>();
  CLI::App* c = app.add_subcommand("creep", "Creep forces of one contact (Kalker linear, MVJ, Polach, FASTSIM)");
  std::string laws;
  for (const auto& n : contact::creep_law_names()) laws += (laws.empty() ? "" : "|") + n;
  c->add_option("--law", o->law, "creep law: " + laws + " (default mvj)");
  c->add_option("--load", o->load, "normal load N [N], >= 0")->required();
  c->add_option("--a", o->a, "contact semi-axis in the rolling direction [m]")->required();
  c->add_option("--b", o->b, "contact semi-axis in the lateral direction [m]")->required();
  c->add_option("--G", o->G, "combined shear modulus [Pa] (default 8e10)");
  c->add_option("--nu", o->nu, "Poisson's ratio, in (0, 0.5) (default 0.28)");
  c->add_option("--mu", o->mu, "friction coefficient, > 0 (default 0.3)");
  c->add_option("--speed", o->speed, "rolling speed [m/s] for velocity-dependent friction (default 0)");
  c->add_option("--xi", o->s.xi, "longitudinal creepage [-]");
  c->add_option("--eta", o->s.eta, "lateral creepage [-]");
  c->add_option("--spin", o->s.phi, "spin creepage [1/m]");
  c->add_option("--sweep", o->sweep, "vary one creepage: xi, eta or spin")->check(CLI::IsMember({"xi", "eta", "spin"}));
  c->add_option("--from", o->from, "first value of the swept creepage");
  c->add_option("--to", o->to, "last value of the swept creepage");
  c->add_option("--points", o->points, "number of sweep points (default 101)");
  c->add_option("--out", o->out, "CSV file for the sweep");
  c->add_flag("--json", o->json, "print one JSON object with SI values (keys Fx, Fy, Mz)");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
