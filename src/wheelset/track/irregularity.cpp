#include "wheelset/track/irregularity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>

#include "wheelset/core/error.hpp"

namespace wheelset::track {

namespace {

constexpr double kK = 0.25;  // the spectra's constant k

// Hamid et al. (1981) via Garg & Dukkipati (1984): A_v, A_a [cm^2 rad/m], Omega_s, Omega_c [rad/m], classes 1..6
// (UNCONFIRMED against the FRA report itself: docs/model.md §5.10).
constexpr double kTable[6][4] = {{1.2107, 3.3634, 0.6046, 0.8245}, {1.0181, 1.2107, 0.9308, 0.8245},
                                 {0.6816, 0.4128, 0.8520, 0.8245}, {0.5376, 0.3027, 1.1312, 0.8245},
                                 {0.2095, 0.0762, 0.8209, 0.8245}, {0.0339, 0.0339, 0.4380, 0.8245}};

}  // namespace

FraSpectrum FraSpectrum::of_class(int c) {
  if (c < 1 || c > 6) throw InputError(fmt::format("FRA track class must be 1 to 6, got {}", c));
  const double* r = kTable[c - 1];
  return {r[0] * 1e-4, r[1] * 1e-4, r[2], r[3]};
}

double FraSpectrum::profile(double W) const { return kK * A_v * Omega_c * Omega_c / (W * W * (W * W + Omega_c * Omega_c)); }
double FraSpectrum::alignment(double W) const {
  return kK * A_a * Omega_c * Omega_c / (W * W * (W * W + Omega_c * Omega_c));
}
double FraSpectrum::cross_level(double W) const {
  return 4 * kK * A_v * Omega_c * Omega_c / ((W * W + Omega_c * Omega_c) * (W * W + Omega_s * Omega_s));
}
double FraSpectrum::gauge(double W) const { return cross_level(W); }

Irregularity Irregularity::from_samples(std::vector<double> s, std::array<std::vector<double>, 2> lateral,
                                        std::array<std::vector<double>, 2> vertical, const std::string& where) {
  if (s.size() < 4) throw InputError(fmt::format("{}: an irregularity needs at least 4 samples, got {}", where, s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) throw InputError(fmt::format("{}: sample {}: distance {} is not finite", where, i + 1, s[i]));
    if (i > 0 && !(s[i] > s[i - 1]))
      throw InputError(fmt::format("{}: sample {}: distance {} m does not increase (the previous is {} m)", where, i + 1,
                                   s[i], s[i - 1]));
  }
  Irregularity r;
  r.v_ = {std::move(lateral[0]), std::move(lateral[1]), std::move(vertical[0]), std::move(vertical[1])};
  for (std::size_t k = 0; k < 4; ++k) {
    WHEELSET_ASSERT(r.v_[k].size() == s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!std::isfinite(r.v_[k][i]))
        throw InputError(fmt::format("{}: sample {}: a displacement is not finite", where, i + 1));
    r.spline_[k] = core::CubicSpline(s, r.v_[k]);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const std::vector<double>& z = r.v_[2 + k];
    r.vertical_level_[k] = std::all_of(z.begin(), z.end(), [&](double v) { return v == z.front(); });
  }
  r.s_ = std::move(s);
  r.description_ = where;
  return r;
}

Irregularity Irregularity::synthesise(const SynthesisOptions& o) {
  const FraSpectrum S = FraSpectrum::of_class(o.fra_class);
  require_non_negative(o.scale, "irregularity scale", "");
  require_positive(o.wavelength_min, "irregularity shortest wavelength", "m");
  require_positive(o.length, "irregularity length", "m");
  if (!(o.wavelength_max > o.wavelength_min))
    throw InputError(fmt::format("irregularity longest wavelength must exceed the shortest ({} m), got {} m",
                                 o.wavelength_min, o.wavelength_max));
  const double L = o.length, dW = 2 * std::numbers::pi / L;
  const long n_lo = std::max(1L, static_cast<long>(std::ceil(L / o.wavelength_max)));
  const long n_hi = static_cast<long>(std::floor(L / o.wavelength_min));
  const double ds = o.wavelength_min / 16;
  const auto m = static_cast<std::size_t>(std::ceil(L / ds)) + 1;
  if (static_cast<double>(n_hi - n_lo + 1) * static_cast<double>(m) > 2e9)
    throw InputError(fmt::format("irregularity: {} m at wavelengths from {} m takes too long to synthesise; "
                                 "shorten irregularity.length or raise irregularity.wavelength_min",
                                 L, o.wavelength_min));
  std::vector<double> s(m);
  for (std::size_t i = 0; i < m; ++i) s[i] = L * static_cast<double>(i) / static_cast<double>(m - 1);
  std::mt19937_64 rng(o.seed);
  auto phase = [&] { return 2 * std::numbers::pi * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  // Components alignment, gauge, profile, cross level: their sums at the samples, by rotating phasors.
  std::array<std::vector<double>, 4> comp;
  using Psd = double (FraSpectrum::*)(double) const;
  const Psd psd[4] = {&FraSpectrum::alignment, &FraSpectrum::gauge, &FraSpectrum::profile, &FraSpectrum::cross_level};
  for (std::size_t k = 0; k < 4; ++k) {
    comp[k].assign(m, 0.0);
    for (long n = n_lo; n <= n_hi; ++n) {
      const double W = dW * static_cast<double>(n), phi = phase();  // every phase drawn, used or not
      if (!o.use[k] || o.scale == 0) continue;
      const double a = o.scale * std::sqrt(2 * (S.*psd[k])(W) * dW);
      const std::complex<double> step = std::polar(1.0, W * (s[1] - s[0]));
      std::complex<double> z = std::polar(a, phi);
      for (std::size_t i = 0; i < m; ++i) {
        comp[k][i] += z.real();
        z *= step;
      }
    }
  }
  std::array<std::vector<double>, 2> lat, vert;
  for (std::size_t r = 0; r < 2; ++r) {
    const double sg = r == 0 ? 0.5 : -0.5;
    lat[r].resize(m);
    vert[r].resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      lat[r][i] = comp[0][i] + sg * comp[1][i];
      vert[r][i] = comp[2][i] + sg * comp[3][i];
    }
  }
  Irregularity out = from_samples(std::move(s), std::move(lat), std::move(vert), "synthesised irregularity");
  out.period_ = L;
  out.description_ = fmt::format("FRA class {} spectra, seed {}, scale {:g}, wavelengths {:g}-{:g} m, period {:g} m",
                                 o.fra_class, o.seed, o.scale, o.wavelength_min, o.wavelength_max, L);
  return out;
}

RailOffset Irregularity::at(int rail, double s) const {
  RailOffset r;
  if (s_.empty()) return r;
  const bool held = period_ == 0 && (s < s_.front() || s > s_.back());
  if (period_ > 0) s -= period_ * std::floor(s / period_);
  s = std::clamp(s, s_.front(), s_.back());
  const core::Eval3 y = spline_[static_cast<std::size_t>(rail)].eval(s);
  const core::Eval3 z = spline_[static_cast<std::size_t>(2 + rail)].eval(s);
  r.y = y.f;
  r.z = z.f;
  if (!held) {
    r.dy = y.d1, r.ddy = y.d2;
    r.dz = z.d1, r.ddz = z.d2;
  }
  return r;
}

double Irregularity::vertical_resolution_length(double s, double ds_max, double tol) const {
  if (s_.empty() || !(ds_max > 0)) return ds_max;
  // On a distance L whose slopes of z'' lie in [lo, hi], z'' departs from its chord by at most L (hi - lo) / 4 (the
  // chord's slope lies between them). The intervals are walked from the one holding s; `start` is the distance from
  // s to the current interval's start (<= 0 for the first), and L may reach into an interval only as far as the
  // slopes up to it allow.
  double allowed = ds_max;
  const std::size_t last = s_.size() - 2;
  for (std::size_t k = 2; k < 4; ++k) {
    if (vertical_level_[k - 2]) continue;  // a rail at one height throughout (a lateral-only file)
    const core::CubicSpline& sp = spline_[k];
    double x = period_ > 0 ? s - period_ * std::floor(s / period_) : s;
    if (period_ == 0 && x >= s_.back()) continue;  // beyond the samples the rails hold their last place
    double start = 0;
    if (x < s_.front()) {
      start = s_.front() - x;
      x = s_.front();
    }
    std::size_t i = sp.interval(x);
    start -= x - s_[i];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int walked = 0; start < allowed; ++walked) {
      if (walked == kMaxIntervals) {  // (what was walked holds: a finely sampled file bounds the cost a step)
        allowed = start;
        break;
      }
      lo = std::min(lo, sp.third_in(i));
      hi = std::max(hi, sp.third_in(i));
      if (hi > lo) allowed = std::min(allowed, std::max(start, 4 * tol / (hi - lo)));
      start += s_[i + 1] - s_[i];
      if (i < last) ++i;
      else if (period_ > 0) i = 0;
      else break;
    }
  }
  return allowed;
}

}  // namespace wheelset::track
