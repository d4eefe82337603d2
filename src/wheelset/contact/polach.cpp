#include "wheelset/contact/polach.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "wheelset/contact/kalker.hpp"
#include "wheelset/core/error.hpp"

namespace wheelset::contact {

void validate(const PolachOptions& o) {
  require_finite(o.k_A, "Polach reduction factor k_A", "");
  require_finite(o.k_S, "Polach reduction factor k_S", "");
  if (!(o.k_A > 0.0 && o.k_A <= 1.0))
    throw InputError(fmt::format("Polach reduction factor k_A must be in (0, 1], got {}", o.k_A));
  if (!(o.k_S > 0.0 && o.k_S <= o.k_A))
    throw InputError(fmt::format("Polach reduction factor k_S must be in (0, k_A] = (0, {}], got {} "
                                 "(Polach 2005: k_S <= k_A <= 1)",
                                 o.k_A, o.k_S));
  require_finite(o.A, "Polach falling-friction ratio A", "");
  if (!(o.A >= 0.0 && o.A <= 1.0))
    throw InputError(fmt::format("Polach falling-friction ratio A = mu_infinity/mu0 must be in [0, 1], got {}", o.A));
  require_non_negative(o.B, "Polach falling-friction rate B", "s/m");
}

Polach::Polach(const PolachOptions& options) : options_(options) { validate(options_); }

double Polach::friction(double mu0, double w) const {
  if (options_.A == 1.0 || options_.B == 0.0) return mu0;
  return mu0 * ((1.0 - options_.A) * std::exp(-options_.B * w) + options_.A);
}

CreepForce Polach::evaluate(const Creepage& s, const ContactInput& c) const {
  if (c.N <= 0) return {};
  constexpr double pi = std::numbers::pi;
  const double a = c.a, b = c.b, G = c.elastic.G, Q = c.N;

  // Lateral creepage including spin [P99]: the spin contribution counts only where it increases |s_y|.
  const double sy_spin = s.eta + s.phi * a;
  const double syC = std::abs(sy_spin) > std::abs(s.eta) ? sy_spin : s.eta;
  const double sC = std::hypot(s.xi, syC);
  if (sC == 0.0) return {};

  const double mu = friction(c.mu, sC * c.speed);
  if (!(mu > 0.0)) return {};  // A = 0 and exp(-B w) underflowed: no friction left
  const KalkerCoefficients k = kalker_of(c);

  CreepForce F;
  // Longitudinal/lateral resultant [P99, P05].
  const double s_tr = std::hypot(s.xi, s.eta);
  if (s_tr > 0.0) {
    const double cjj = std::hypot(k.C11 * s.xi / s_tr, k.C22 * s.eta / s_tr);
    const double eps = 0.25 * G * pi * a * b * cjj * sC / (Q * mu);
    const double eA = options_.k_A * eps;
    const double Fres = 2.0 * Q * mu / pi * (eA / (1.0 + eA * eA) + std::atan(options_.k_S * eps));
    F.Fx = -Fres * s.xi / sC;
    F.Fy = -Fres * s.eta / sC;
  }
  // Lateral force from spin [P99]. K_M = -(2/3)|eps_M| / (1 + eps_M^2)^2 is Polach's expression simplified.
  if (s.phi != 0.0) {
    const double KS = 1.0 + 6.3 * (1.0 - std::exp(-a / b));
    const double epsM = 8.0 / 3.0 * G * b * std::sqrt(a * b) * k.C23 * std::abs(syC) / (Q * mu * KS);
    const double q = 1.0 + epsM * epsM;
    const double KM = -2.0 / 3.0 * epsM / (q * q);
    const double FyS = -9.0 / 16.0 * a * Q * mu * KM * KS * s.phi / sC;
    F.Fy -= FyS;
  }
  F.Mz = 0.0;  // Polach's model has no spin moment.
  return F;
}

}  // namespace wheelset::contact
