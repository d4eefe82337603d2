#include "wheelset/contact/fastsim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wheelset/core/error.hpp"

namespace wheelset::contact {

namespace {
constexpr int max_cells = 10000;
constexpr int kLanes = 4;  // strips marched together (march())
}  // namespace

void validate(const FastsimOptions& o) {
  if (o.strips < 1 || o.strips > max_cells)
    throw InputError(fmt::format("FASTSIM number of strips must be in [1, {}], got {}", max_cells, o.strips));
  if (o.elements < 1 || o.elements > max_cells)
    throw InputError(
        fmt::format("FASTSIM number of elements per strip must be in [1, {}], got {}", max_cells, o.elements));
  if (o.bound != FastsimBound::parabolic && o.bound != FastsimBound::elliptic)
    throw InputError("FASTSIM traction bound must be 'parabolic' or 'elliptic'");
}

Flexibilities fastsim_flexibilities(double a, double b, double G, const KalkerCoefficients& k) {
  constexpr double pi = std::numbers::pi;
  return {8.0 * a / (3.0 * k.C11 * G), 8.0 * a / (3.0 * k.C22 * G), pi * a * a / (4.0 * std::sqrt(a * b) * k.C23 * G)};
}

Fastsim::Fastsim(const FastsimOptions& options) : options_(options) {
  validate(options_);
  const int ny = options_.strips, nx = options_.elements;
  strip_y_.resize(static_cast<std::size_t>(ny));
  strip_half_.resize(static_cast<std::size_t>(ny));
  // The grid of march(), block by block: element k of strip j at [((j / kLanes) nx + k) kLanes + j % kLanes]; lanes
  // past the last strip keep zero length and zero bound. The bound's integral over the unit disc on that grid.
  const int blocks = (ny + kLanes - 1) / kLanes;
  grid_x_.assign(static_cast<std::size_t>(blocks * nx * kLanes), 0.0);
  grid_bound_.assign(grid_x_.size(), 0.0);
  const double dyh = 2.0 / ny;
  double integral = 0.0;
  for (int j = 0; j < ny; ++j) {
    const double yh = -1.0 + (j + 0.5) * dyh;
    const double sh = std::sqrt(1.0 - yh * yh);
    strip_y_[static_cast<std::size_t>(j)] = yh;
    strip_half_[static_cast<std::size_t>(j)] = sh;
    double strip = 0.0;
    for (int k = 0; k < nx; ++k) {
      const double xh = sh * (1.0 - (2.0 * k + 1.0) / nx);  // element centre: x = a(y) t
      const double q = std::max(0.0, 1.0 - xh * xh - yh * yh);
      const auto i = static_cast<std::size_t>(((j / kLanes) * nx + k) * kLanes + j % kLanes);
      grid_x_[i] = xh;
      grid_bound_[i] = options_.bound == FastsimBound::parabolic ? q : std::sqrt(q);
      strip += grid_bound_[i];
    }
    integral += strip * (2.0 * sh / nx) * dyh;
  }
  bound_integral_ = integral;
}

Flexibilities blended_flexibilities(const Flexibilities& L, const Creepage& s, const ContactInput& c,
                                    const KalkerCoefficients& k) {
  constexpr double pi = std::numbers::pi, mm = 1e3;  // CONTACT's length unit: the weight mixes xi^2 and phi^2
  const double a = c.a * mm, b = c.b * mm, G = c.elastic.G / (mm * mm), phi = s.phi / mm;  // mm, N/mm^2, 1/mm
  const double l[3] = {L.L1 * 1e9, L.L2 * 1e9, L.L3 * 1e9};                                // mm^3/N
  const double xi2 = s.xi * s.xi, eta2 = s.eta * s.eta, sp = phi * (pi * a * a / 4) / (8 * a / 3);
  const double den = xi2 / l[0] + eta2 / l[1] + sp * sp / l[2];
  if (!(den > 0)) return L;
  const double Lc = (xi2 + eta2 + sp * sp) / den;
  const double cc = std::sqrt(a * b), muN = c.mu * c.N;
  const double s_xi = muN / (cc * cc * G * k.C11), s_eta = muN / (cc * cc * G * k.C22),
               s_phi = muN / (cc * cc * cc * G * k.C23);
  const double r = std::sqrt((xi2 + eta2 + phi * phi) / (s_xi * s_xi + s_eta * s_eta + s_phi * s_phi));
  const double w = std::min(1.0, r / 3.0);
  auto blend = [&](double li) { return 1e-9 * ((1 - w) * li + w * Lc); };
  return {blend(l[0]), blend(l[1]), blend(l[2])};
}

CreepForce Fastsim::evaluate(const Creepage& s, const ContactInput& c) const {
  if (c.N <= 0) return {};
  const KalkerCoefficients k = kalker_of(c);
  const Flexibilities L = fastsim_flexibilities(c.a, c.b, c.elastic.G, k);
  return evaluate_with_flexibilities(s, c, options_.blend ? blended_flexibilities(L, s, c, k) : L);
}

namespace {

// Strips are marched in blocks of kLanes independent lanes, element by element, on the precomputed grid, so that
// the loop-carried chains of different strips overlap in the pipeline. Lanes past the last strip have zero length
// and zero bound, and contribute nothing.
CreepForce march(const std::vector<double>& strip_y, const std::vector<double>& strip_half, const double* grid_x,
                 const double* grid_bound, int nx, double a, double b, double gmax, double ux, double uy, double uphi) {
  const int ny = static_cast<int>(strip_y.size());
  double Fx = 0.0, Fy = 0.0, Mz = 0.0;
  for (int j0 = 0; j0 < ny; j0 += kLanes) {
    double y[kLanes], dx[kLanes], rate_x[kLanes];
    double px[kLanes], py[kLanes], sx[kLanes], sy[kLanes], sm[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const int j = j0 + l;
      const bool live = j < ny;
      y[l] = b * (live ? strip_y[static_cast<std::size_t>(j)] : 0.0);
      dx[l] = 2.0 * a * (live ? strip_half[static_cast<std::size_t>(j)] : 0.0) / nx;
      rate_x[l] = ux - uphi * y[l];  // d p_x / d(-x), constant along the strip
      px[l] = py[l] = sx[l] = sy[l] = sm[l] = 0.0;
    }
    const double* gx = grid_x + static_cast<std::size_t>(j0) * static_cast<std::size_t>(nx);
    const double* gb = grid_bound + static_cast<std::size_t>(j0) * static_cast<std::size_t>(nx);
    for (int k = 0; k < nx; ++k, gx += kLanes, gb += kLanes) {
      const double step = k == 0 ? 0.5 : 1.0;  // from the leading edge: half an element
      for (int l = 0; l < kLanes; ++l) {
        const double x = a * gx[l];
        const double h = step * dx[l];
        px[l] -= h * rate_x[l];
        py[l] -= h * (uy + uphi * (x + 0.5 * h));
        const double g = gmax * gb[l];
        const double m2 = px[l] * px[l] + py[l] * py[l];
        const double f = m2 > g * g ? g / std::sqrt(m2) : 1.0;  // slip: scale back onto the bound
        px[l] *= f;
        py[l] *= f;
        sx[l] += px[l];
        sy[l] += py[l];
        sm[l] += x * py[l] - y[l] * px[l];
      }
    }
    for (int l = 0; l < kLanes; ++l) {
      Fx += sx[l] * dx[l];
      Fy += sy[l] * dx[l];
      Mz += sm[l] * dx[l];
    }
  }
  const double dy = 2.0 * b / ny;
  return {Fx * dy, Fy * dy, Mz * dy};
}

}  // namespace

CreepForce Fastsim::evaluate_with_flexibilities(const Creepage& s, const ContactInput& c,
                                                const Flexibilities& L) const {
  if (c.N <= 0) return {};
  if (!(L.L1 > 0.0 && L.L2 > 0.0 && L.L3 > 0.0))
    throw InputError(fmt::format("FASTSIM flexibilities must be > 0, got L1 = {}, L2 = {}, L3 = {} m/Pa", L.L1, L.L2,
                                 L.L3));
  const double gmax = c.mu * c.N / (c.a * c.b * bound_integral_);  // mu p0
  const double ux = s.xi / L.L1, uy = s.eta / L.L2, uphi = s.phi / L.L3;
  return march(strip_y_, strip_half_, grid_x_.data(), grid_bound_.data(), options_.elements, c.a, c.b, gmax, ux, uy,
               uphi);
}

}  // namespace wheelset::contact
