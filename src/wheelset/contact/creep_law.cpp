#include "wheelset/contact/creep_law.hpp"

#include <fmt/format.h>

#include <cmath>

#include "wheelset/contact/fastsim.hpp"
#include "wheelset/contact/hertz.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/contact/polach.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {

void validate_input(const Creepage& s, const ContactInput& c) {
  // The laws' domain (docs/creep_laws.md): a creepage is a slip velocity over the rolling speed, |xi|, |eta| <= 1
  // (beyond, the wheel slides faster than it rolls: sliding, not creep); spin up to 1000 1/m (a flange contact at
  // 70 degrees on a 0.3 m wheel has about 3 1/m); loads up to 10 MN (require_normal_load).
  auto within = [](double v, double bound, const char* what, const char* unit) {
    require_finite(v, what, unit);
    if (std::abs(v) > bound)
      throw InputError(fmt::format("{} must be within +-{}{} (the creep laws' domain), got {}{}", what, bound, unit, v,
                                   unit));
  };
  within(s.xi, 1.0, "longitudinal creepage xi", "");
  within(s.eta, 1.0, "lateral creepage eta", "");
  within(s.phi, 1e3, "spin creepage", " 1/m");
  require_normal_load(c.N);
  require_positive(c.elastic.G, "shear modulus G", "Pa");
  require_open_interval(c.elastic.nu, 0.0, 0.5, "Poisson's ratio nu", "");
  require_positive(c.mu, "friction coefficient mu", "");
  require_non_negative(c.speed, "speed", "m/s");
  if (c.N > 0) {
    require_positive(c.a, "contact semi-axis a", "m");
    require_positive(c.b, "contact semi-axis b", "m");
  }
}

namespace {
CreepForce linear_forces(const Creepage& s, const ContactInput& c) {
  const CreepStiffness f = creep_stiffness(c.a, c.b, c.elastic.G, kalker_of(c));
  return {-f.f11 * s.xi, -f.f22 * s.eta - f.f23 * s.phi, f.f23 * s.eta - f.f33 * s.phi};
}
}  // namespace

CreepForce KalkerLinear::evaluate(const Creepage& s, const ContactInput& c) const {
  if (c.N <= 0) return {};
  return linear_forces(s, c);
}

CreepForce ModifiedVermeulenJohnson::evaluate(const Creepage& s, const ContactInput& c) const {
  if (c.N <= 0) return {};
  const CreepForce lin = linear_forces(s, c);
  const double F_lin = std::sqrt(lin.Fx * lin.Fx + lin.Fy * lin.Fy);  // forces far from overflow: no hypot needed
  const double limit = c.mu * c.N;
  if (F_lin <= 1e-300 * limit) return lin;  // epsilon -> 1 as F_lin -> 0
  const double u = F_lin / limit;
  // eps = F_sat / F_lin with F_sat = limit (u - u^2/3 + u^3/27) = F_lin (1 - u/3 + u^2/27) for u < 3.
  const double eps = u < 3.0 ? 1.0 + u * (u * (1.0 / 27.0) - 1.0 / 3.0) : limit / F_lin;
  return {eps * lin.Fx, eps * lin.Fy, eps * lin.Mz};
}

std::vector<std::string> creep_law_names() { return {"linear", "mvj", "polach", "fastsim"}; }

std::unique_ptr<CreepLaw> make_creep_law(std::string_view name) {
  if (name == "linear") return std::make_unique<KalkerLinear>();
  if (name == "mvj") return std::make_unique<ModifiedVermeulenJohnson>();
  if (name == "polach") return std::make_unique<Polach>();
  if (name == "fastsim") return std::make_unique<Fastsim>();
  std::string known;
  for (const auto& n : creep_law_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown creep law '{}' (known: {})", name, known));
}

}  // namespace wheelset::contact
