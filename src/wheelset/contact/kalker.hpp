#pragma once
// Kalker's linear-theory creepage and spin coefficients C11, C22, C23 (= -C32), C33 for an elliptic
// contact with semi-axes a (rolling direction) and b (lateral).
// Source: Kalker (1967) thesis table, as reproduced in Table E.3 of Kalker (1990) "Three-dimensional elastic
// bodies in rolling contact", Kluwer; copy in data/contact/kalker_creep_coefficients_1967.txt.
//
// Interpolation (docs/model.md, "Kalker coefficients"):
//  * in g: linear between the tabulated rows, separately on the two sides g = a/b <= 1 and g = b/a <= 1;
//  * in nu: Kalker/CONTACT's quadratic on 1/C through nu = 0, 0.25, 0.5:
//      1/C(nu) = 8(nu-.25)(nu-.5)/C0 - 16(nu-.5)nu/C25 + 8nu(nu-.25)/C50;
//  * below g = 0.1 on either side: the slender-ellipse asymptotes (as used by CONTACT, m_hertz.f90), scaled by
//    the factor that makes them meet the table at g = 0.1 (so that C is continuous). C33 on the b/a side has no
//    asymptote in our sources and is held at its g = 0.1 value (stated in docs/model.md).

#include <array>
#include <cmath>

namespace wheelset::contact {

struct KalkerCoefficients {
  double C11 = 0;  ///< longitudinal creepage coefficient [-]
  double C22 = 0;  ///< lateral creepage coefficient [-]
  double C23 = 0;  ///< lateral-spin coupling coefficient [-]
  double C33 = 0;  ///< spin coefficient [-]
};

/// Coefficients at semi-axis ratio a/b (> 0, finite) and Poisson's ratio nu in [0, 0.5].
/// Throws InputError outside those domains.
KalkerCoefficients kalker_coefficients(double a_over_b, double nu);

/// kalker_coefficients() at one Poisson's ratio, the table's rows interpolated in nu once: for a caller looking
/// coefficients up at many a/b (a model, at every evaluation). The same values as kalker_coefficients(a_over_b, nu).
class KalkerCoefficientTable {
 public:
  /// Throws InputError for nu outside [0, 0.5].
  explicit KalkerCoefficientTable(double nu);
  /// Coefficients at a/b (> 0, finite; InputError otherwise).
  KalkerCoefficients at(double a_over_b) const;

 private:
  double nu_ = 0;
  std::array<KalkerCoefficients, 20> rows_{};  ///< the rows of kalker_table() at nu_
  KalkerCoefficients edge_table_[2]{}, edge_asymptote_[2]{};  ///< per side (b/a, a/b): table, asymptote at g = 0.1
};

/// Kalker/CONTACT's interpolation in nu of a coefficient given at nu = 0, 0.25, 0.5 (quadratic in 1/C).
double kalker_interpolate_nu(const std::array<double, 3>& at_0_025_05, double nu);

/// One row of the shipped table: side (true: g = a/b, false: g = b/a), g and the values at nu = 0, 0.25, 0.5.
struct KalkerTableRow {
  bool a_over_b_side;
  double g;
  std::array<double, 3> C11, C22, C23, C33;
};
/// The embedded table, in the order of the data file (a/b 0.1..1, then b/a 1..0.1).
const std::array<KalkerTableRow, 20>& kalker_table();

/// Kalker linear creep stiffnesses for semi-axes a, b [m] and shear modulus G [Pa]:
///   f11 = G a b C11, f22 = G a b C22 [N]; f23 = G (ab)^1.5 C23 [N m]; f33 = G (ab)^2 C33 [N m^2].
struct CreepStiffness {
  double f11 = 0, f22 = 0, f23 = 0, f33 = 0;
};
inline CreepStiffness creep_stiffness(double a, double b, double G, const KalkerCoefficients& c) {
  const double ab = a * b;
  const double c_ = std::sqrt(ab);
  return {G * ab * c.C11, G * ab * c.C22, G * ab * c_ * c.C23, G * ab * ab * c.C33};
}

}  // namespace wheelset::contact
