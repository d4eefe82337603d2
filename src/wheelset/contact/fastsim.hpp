#pragma once
// Kalker's FASTSIM: the simplified theory of rolling contact solved by marching along strips of the contact
// ellipse, with three flexibilities so that the linear limits reproduce Kalker's C11, C22 and C23.
//
// Sources:
//  [K82] J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics
//        11 (1982) 1-13: the algorithm (strips across y, elements along x marched from the leading edge,
//        parabolic traction bound, traction scaled back onto the bound where it exceeds it).
//  [K90] J.J. Kalker, "Three-dimensional elastic bodies in rolling contact", Kluwer 1990, ch. 3 (simplified
//        theory, flexibilities L = 8a/(3 C11 G), 8a/(3 C22 G), pi a sqrt(a/b)/(4 C23 G)).
//  [CON] E.A.H. Vollebregt, CONTACT, github.com/eve70a/CONTACT, src/m_hertz.f90 subroutine simpflex (the same
//        three flexibilities); used as the validation reference (tests/validation).
//
// As implemented. Contact ellipse |x| <= a(y) = a sqrt(1 - y^2/b^2), |y| <= b; rolling carries material from
// the leading edge x = +a(y) to the trailing edge x = -a(y); tractions p are those on the wheel.
//   L1 = 8a / (3 C11 G),  L2 = 8a / (3 C22 G),  L3 = pi a^2 / (4 sqrt(ab) C23 G)          [m/Pa]
//   traction bound g = mu p_n,  p_n = p0 (1 - x^2/a^2 - y^2/b^2)        (parabolic, [K82]; option)
//                               p_n = p0 sqrt(1 - x^2/a^2 - y^2/b^2)    (elliptic = Hertz, default)
//   p0 chosen so that the discrete integral of p_n over the grid equals N exactly (so |F| <= mu N holds exactly).
//   Strip j (of ny) is centred at y_j = -b + (j + 1/2) 2b/ny and has width dy = 2b/ny; it is divided into nx
//   elements of length dx = 2 a(y_j)/nx with centres x_k = a(y_j) - (k - 1/2) dx, k = 1..nx. The traction is
//   0 at the leading edge and is marched from there to each centre in turn (a half element to x_1, then dx):
//     p_x <- p_x - h (xi/L1 - phi y_j/L3),   p_y <- p_y - h (eta/L2 + phi x_m/L3),
//   h the step, x_m its midpoint; then, if |p| > g(x_k, y_j), p <- g p/|p| (slip) [K82].
//   Forces by the midpoint rule in both directions:
//     (Fx, Fy, Mz) = sum_j sum_k dx dy (p_x, p_y, x_k p_y - y_j p_x).
// In full adhesion (small creepage) the traction is linear along a strip, so Fx = -G a b C11 xi and
// Fy = -G a b C22 eta hold up to the midpoint rule across strips (relative error exactly +1/(2 ny^2)), and
// Fy = -G (ab)^1.5 C23 phi up to O(nx^-2) + O(ny^-2) (measured +1.5e-3 at 20 x 20). With slip the scheme is
// first order in the element size (the projection onto the bound), as Kalker's.
// The three-flexibility theory does NOT reproduce Kalker's Mz slopes: its linear spin moment is
//   Mz = (pi a^3 b / (4 L2)) eta - (8 a^2 b^3 / (15 L3)) phi
//      = (3 pi/32) G a^2 b C22 eta - (32/(15 pi)) G a^0.5 b^3.5 C23 phi,
// not f23 eta - f33 phi (for a/b = 1.44, nu = 0.28: 24 % and 17.5 % below them; circle: 27 % and 15 %).
// Mz is returned as computed by the algorithm.
// Departures from [K82]: three flexibilities (one per creepage, as CONTACT's "M = 3") instead of one weighted
// flexibility; the first step from the leading edge is half an element, which makes the adhesion area exact;
// the pressure is normalised on the grid; the elliptic bound is an option (CONTACT's "B = 2").
//
// Cost: O(ny nx) per evaluation (about 0.7 us at 20 x 20 on the development machine, docs/creep_laws.md §4), no
// allocation: the strip table and the grid are built once by the constructor.

#include <vector>

#include "wheelset/contact/creep_law.hpp"
#include "wheelset/contact/kalker.hpp"

namespace wheelset::contact {

/// Shape of the traction bound g = mu p_n over the contact ellipse.
enum class FastsimBound {
  parabolic,  ///< p_n proportional to 1 - x^2/a^2 - y^2/b^2 (Kalker 1982, consistent with the simplified theory)
  elliptic,   ///< p_n proportional to sqrt(1 - x^2/a^2 - y^2/b^2) (Hertz)
};

/// Options of FASTSIM. The default grid (20 x 20) keeps the discretisation error of the forces at or below about
/// 1.5 % (elliptic bound; 0.4 % parabolic) for translational creepage and 1 % with large spin, at about 0.7
/// microseconds per evaluation (convergence table in docs/creep_laws.md). The default bound is the elliptic one:
/// against the exact theory (CONTACT) it is nearer on both published series (docs/creep_laws.md).
struct FastsimOptions {
  int strips = 20;    ///< number of strips across the contact, lateral direction y [-], 1 <= strips <= 10000
  int elements = 20;  ///< number of elements along each strip, rolling direction x [-], 1 <= elements <= 10000
  FastsimBound bound = FastsimBound::elliptic;  ///< shape of the traction bound [-], parabolic or elliptic
  /// Blend the three flexibilities towards one combined flexibility as the creepage grows (CONTACT's simpflex,
  /// blended_flexibilities): false keeps Kalker's three.
  bool blend = false;
};

/// Throws InputError naming the option if o is outside the ranges documented in FastsimOptions.
void validate(const FastsimOptions& o);

/// Kalker's three flexibilities [m/Pa] (= m^3/N): tangential displacement per unit traction.
struct Flexibilities {
  double L1 = 0;  ///< longitudinal, 8a / (3 C11 G)
  double L2 = 0;  ///< lateral, 8a / (3 C22 G)
  double L3 = 0;  ///< spin, pi a^2 / (4 sqrt(ab) C23 G)
};
/// Flexibilities for semi-axes a, b [m] (> 0), combined shear modulus G [Pa] and Kalker's coefficients.
Flexibilities fastsim_flexibilities(double a, double b, double G, const KalkerCoefficients& k);

/// The flexibilities blended towards one as the creepage grows (Vollebregt's CONTACT, m_hertz.f90 simpflex; the
/// equations in docs/creep_laws.md): with c = sqrt(ab), the combined flexibility
///   L_c = (xi^2 + eta^2 + (phi f)^2) / (xi^2/L1 + eta^2/L2 + (phi f)^2/L3),  f = (pi a^2/4) / (8a/3),
/// the creepage measured against the creepages that saturate the linear theory,
///   r = sqrt((xi^2 + eta^2 + phi^2) / (s_xi^2 + s_eta^2 + s_phi^2)),
///   s_xi = mu N / (c^2 G C11), s_eta = mu N / (c^2 G C22), s_phi = mu N / (c^3 G C23),
/// and the weight w = min(1, r / 3): L_i <- (1 - w) L_i + w L_c. (CONTACT sums xi^2 and phi^2 in its units, mm and
/// 1/mm; the same here in mm so that the weight equals CONTACT's.) Zero creepage: the three unchanged.
Flexibilities blended_flexibilities(const Flexibilities& L, const Creepage& s, const ContactInput& c,
                                    const KalkerCoefficients& k);

class Fastsim final : public CreepLaw {
 public:
  /// Throws InputError for invalid options.
  explicit Fastsim(const FastsimOptions& options = {});
  std::string_view name() const override { return "fastsim"; }
  /// FASTSIM with the flexibilities of fastsim_flexibilities() for this contact.
  CreepForce evaluate(const Creepage& s, const ContactInput& c) const override;
  /// FASTSIM with given flexibilities (all > 0), e.g. to reproduce another code that prints its own.
  CreepForce evaluate_with_flexibilities(const Creepage& s, const ContactInput& c, const Flexibilities& L) const;
  const FastsimOptions& options() const { return options_; }

 private:
  FastsimOptions options_;
  std::vector<double> strip_y_;     // strip centres y_j / b
  std::vector<double> strip_half_;  // strip half-lengths a(y_j) / a
  double bound_integral_ = 0;       // discrete integral of the bound shape over the unit disc
  // The grid, which depends on the options only, in blocks of strips element by element (march()): the element
  // centres x / a, the bound's shape there and its square (0 in lanes past the last strip).
  std::vector<double> grid_x_, grid_bound_, grid_bound2_;
};

}  // namespace wheelset::contact
