#pragma once
// Tangential rolling contact: creep-force laws behind one interface.
//
// Conventions (docs/conventions.md): in the contact plane, x is the rolling direction, y lateral, n the normal
// into the wheel. Creepages are the slip velocity of the wheel relative to the rail divided by the reference
// speed V: xi (longitudinal) [-], eta (lateral) [-], spin phi [1/m]. Forces are those acting ON THE WHEEL, so in
// the linear range Fx = -f11 xi, Fy = -f22 eta - f23 phi, Mz = f23 eta - f33 phi (Kalker).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wheelset/contact/elastic.hpp"
#include "wheelset/contact/kalker.hpp"

namespace wheelset::contact {

struct Creepage {
  double xi = 0;   ///< longitudinal creepage [-]
  double eta = 0;  ///< lateral creepage [-]
  double phi = 0;  ///< spin creepage [1/m]
};

/// Everything a creep law needs about one contact.
struct ContactInput {
  double N = 0;      ///< normal load [N], >= 0
  double a = 0;      ///< contact semi-axis in the rolling direction [m], > 0 when N > 0
  double b = 0;      ///< contact semi-axis in the lateral direction [m], > 0 when N > 0
  Elastic elastic;   ///< combined G [Pa] and nu [-]
  double mu = 0.3;   ///< friction coefficient [-], >= 0 (at zero slip velocity for laws with falling friction)
  double speed = 0;  ///< rolling speed V [m/s], >= 0; only used for velocity-dependent friction
  /// Kalker's coefficients at a/b and nu, when the caller has them (a model evaluating one contact at several
  /// loads: a/b does not change with N); null: the law looks them up.
  const KalkerCoefficients* kalker = nullptr;
};

/// Kalker's coefficients of contact c: the caller's, or looked up at a/b and nu.
inline KalkerCoefficients kalker_of(const ContactInput& c) {
  return c.kalker ? *c.kalker : kalker_coefficients(c.a / c.b, c.elastic.nu);
}

struct CreepForce {
  double Fx = 0;  ///< longitudinal creep force on the wheel [N]
  double Fy = 0;  ///< lateral creep force on the wheel [N]
  double Mz = 0;  ///< spin moment on the wheel about the contact normal [N m]
};

/// A creep-force law: maps creepages to tangential forces. Implementations are stateless and thread-safe.
class CreepLaw {
 public:
  virtual ~CreepLaw() = default;
  /// Short identifier as used on the command line and in case files ("linear", "mvj", "polach", "fastsim").
  virtual std::string_view name() const = 0;
  /// Forces for creepages s at contact c. N = 0 gives zero force. Inputs are assumed valid (validate_input).
  virtual CreepForce evaluate(const Creepage& s, const ContactInput& c) const = 0;
};

/// Throws InputError naming the value if c or s is outside the domain of the creep laws.
void validate_input(const Creepage& s, const ContactInput& c);

/// Kalker's linear theory (no saturation).
class KalkerLinear final : public CreepLaw {
 public:
  std::string_view name() const override { return "linear"; }
  CreepForce evaluate(const Creepage& s, const ContactInput& c) const override;
};

/// Modified Vermeulen-Johnson law (Shen, Hedrick & Elkins 1983): Kalker's linear forces (spin through the lateral
/// force) with their resultant saturated by the Vermeulen-Johnson cubic, u = |F_lin|/(mu N):
///   |F| = mu N (u - u^2/3 + u^3/27) for u < 3, mu N otherwise; Fx, Fy and Mz are scaled by |F|/|F_lin|.
/// The paper's law and wheelset's default.
class ModifiedVermeulenJohnson final : public CreepLaw {
 public:
  std::string_view name() const override { return "mvj"; }
  CreepForce evaluate(const Creepage& s, const ContactInput& c) const override;
};

/// Names of all available laws, for messages and the contract tests.
std::vector<std::string> creep_law_names();
/// Builds a law by name with its default options. Throws InputError for an unknown name (listing the known ones).
std::unique_ptr<CreepLaw> make_creep_law(std::string_view name);

}  // namespace wheelset::contact
