#include "wheelset/contact/fastsim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "wheelset/core/error.hpp"

namespace wheelset::contact {

namespace {
constexpr int max_cells = 10000;
// Strips marched together (march_block): the default 20 strips in two blocks, five SSE2 registers of two lanes.
// At 20 x 20, 4, 6, 8, 12 and 16 lanes were slower (fewer chains to overlap, or registers spilled).
constexpr int kLanes = 10;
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
  grid_bound2_.assign(grid_x_.size(), 0.0);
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
      grid_bound2_[i] = grid_bound_[i] * grid_bound_[i];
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

// One block of kLanes strips marched element by element on the precomputed grid (gx: x / a, gb and gb2: the
// bound's shape and its square, kLanes values per element), the loop-carried chains of its strips side by side;
// adds each strip's sums of p_x, p_y and x p_y / a to sx, sy, sg. Element k moves the traction by dpx in x and by
// c0 + c1 x_k / a in y (the strip's rates times the element length, the first element half of it: d0, e0, e1); the
// vector version computes the slip projection's factor g/|p| for both lanes of a register when either slips and
// keeps it only where |p| exceeds the bound (f = 1 elsewhere); the scalar version computes it lane by lane. Both
// do the same operations in the same order on each lane (IEEE sqrt and division are correctly rounded, and this
// file is compiled without fused multiply-adds: contact/CMakeLists.txt), so they give the same bits.
struct Block {
  double dpx[kLanes], c0[kLanes], c1[kLanes];  // per element (k >= 1)
  double d0[kLanes], e0[kLanes], e1[kLanes];   // the first, half element
  double sx[kLanes] = {}, sy[kLanes] = {}, sg[kLanes] = {};
};

#if defined(__SSE2__)
// SSE2 (every x86-64): two lanes per register. The march is bound by the latency of the square root and the
// division in the slip area, which five registers of chains overlap (bench/README.md, session 12).
void march_block(Block& B, const double* gx, const double* gb, const double* gb2, int nx, double gmax) {
  constexpr int R = kLanes / 2;  // registers
  const __m128d vg = _mm_set1_pd(gmax), vg2 = _mm_set1_pd(gmax * gmax), one = _mm_set1_pd(1.0);
  __m128d px[R], py[R], sx[R], sy[R], sg[R];
  for (int r = 0; r < R; ++r) px[r] = py[r] = sx[r] = sy[r] = sg[r] = _mm_setzero_pd();
  auto element = [&](const double* dpx, const double* c0, const double* c1) {
    for (int r = 0; r < R; ++r) {
      const __m128d x = _mm_loadu_pd(gx + 2 * r);
      px[r] = _mm_sub_pd(px[r], _mm_loadu_pd(dpx + 2 * r));
      py[r] = _mm_sub_pd(py[r], _mm_add_pd(_mm_loadu_pd(c0 + 2 * r), _mm_mul_pd(_mm_loadu_pd(c1 + 2 * r), x)));
      const __m128d m2 = _mm_add_pd(_mm_mul_pd(px[r], px[r]), _mm_mul_pd(py[r], py[r]));
      const __m128d slip = _mm_cmpgt_pd(m2, _mm_mul_pd(vg2, _mm_loadu_pd(gb2 + 2 * r)));
      if (_mm_movemask_pd(slip) != 0) {
        const __m128d g = _mm_mul_pd(vg, _mm_loadu_pd(gb + 2 * r));
        const __m128d q = _mm_div_pd(g, _mm_sqrt_pd(m2));  // used only where slipping (elsewhere it may be 0/0)
        const __m128d f = _mm_or_pd(_mm_and_pd(slip, q), _mm_andnot_pd(slip, one));
        px[r] = _mm_mul_pd(px[r], f);
        py[r] = _mm_mul_pd(py[r], f);
      }
      sx[r] = _mm_add_pd(sx[r], px[r]);
      sy[r] = _mm_add_pd(sy[r], py[r]);
      sg[r] = _mm_add_pd(sg[r], _mm_mul_pd(x, py[r]));
    }
    gx += kLanes;
    gb += kLanes;
    gb2 += kLanes;
  };
  element(B.d0, B.e0, B.e1);  // the first, half element
  for (int k = 1; k < nx; ++k) element(B.dpx, B.c0, B.c1);
  for (int r = 0; r < R; ++r) {
    _mm_storeu_pd(B.sx + 2 * r, sx[r]);
    _mm_storeu_pd(B.sy + 2 * r, sy[r]);
    _mm_storeu_pd(B.sg + 2 * r, sg[r]);
  }
}
#else
void march_block(Block& B, const double* gx, const double* gb, const double* gb2, int nx, double gmax) {
  const double g2max = gmax * gmax;
  double px[kLanes] = {}, py[kLanes] = {};
  for (int k = 0; k < nx; ++k, gx += kLanes, gb += kLanes, gb2 += kLanes) {
    const bool first = k == 0;
    for (int l = 0; l < kLanes; ++l) {
      px[l] -= first ? B.d0[l] : B.dpx[l];
      py[l] -= (first ? B.e0[l] : B.c0[l]) + (first ? B.e1[l] : B.c1[l]) * gx[l];
      const double m2 = px[l] * px[l] + py[l] * py[l];
      if (m2 > g2max * gb2[l]) {  // slip: scale back onto the bound
        const double f = gmax * gb[l] / std::sqrt(m2);
        px[l] *= f;
        py[l] *= f;
      }
      B.sx[l] += px[l];
      B.sy[l] += py[l];
      B.sg[l] += gx[l] * py[l];
    }
  }
}
#endif

// Strips are marched in blocks of kLanes independent lanes (march_block). Lanes past the last strip have zero
// length and zero bound, and contribute nothing. Along a strip at y, p_x moves by (ux - uphi y) and p_y by
// (uy + uphi x) per unit of -x; over an element of length h ending at x (from the leading edge) that is
// h (ux - uphi y) and h (uy + uphi (x + h/2)) = h (uy + uphi h/2) + (h uphi a) x / a. The moment's sum
// sum (x p_y - y p_x) is a sum(x/a p_y) - y sum(p_x), y being constant along the strip.
CreepForce march(const std::vector<double>& strip_y, const std::vector<double>& strip_half, const double* grid_x,
                 const double* grid_bound, const double* grid_bound2, int nx, double a, double b, double gmax,
                 double ux, double uy, double uphi) {
  const int ny = static_cast<int>(strip_y.size());
  double Fx = 0.0, Fy = 0.0, Mz = 0.0;
  for (int j0 = 0; j0 < ny; j0 += kLanes) {
    Block B;
    double y[kLanes], dx[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const int j = j0 + l;
      const bool live = j < ny;
      y[l] = b * (live ? strip_y[static_cast<std::size_t>(j)] : 0.0);
      dx[l] = 2.0 * a * (live ? strip_half[static_cast<std::size_t>(j)] : 0.0) / nx;
      const double rate_x = ux - uphi * y[l], h0 = 0.5 * dx[l];
      B.dpx[l] = dx[l] * rate_x;
      B.c0[l] = dx[l] * (uy + uphi * (0.5 * dx[l]));
      B.c1[l] = dx[l] * uphi * a;
      B.d0[l] = h0 * rate_x;
      B.e0[l] = h0 * (uy + uphi * (0.5 * h0));
      B.e1[l] = h0 * uphi * a;
    }
    const std::size_t at = static_cast<std::size_t>(j0) * static_cast<std::size_t>(nx);
    march_block(B, grid_x + at, grid_bound + at, grid_bound2 + at, nx, gmax);
    for (int l = 0; l < kLanes; ++l) {
      Fx += B.sx[l] * dx[l];
      Fy += B.sy[l] * dx[l];
      Mz += (a * B.sg[l] - y[l] * B.sx[l]) * dx[l];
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
  return march(strip_y_, strip_half_, grid_x_.data(), grid_bound_.data(), grid_bound2_.data(), options_.elements, c.a,
               c.b, gmax, ux, uy, uphi);
}

}  // namespace wheelset::contact
