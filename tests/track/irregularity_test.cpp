// Track irregularities (docs/model.md §5.10): the synthesised FRA spectra recovered from the rails by an
// independent estimate (Welch's method), a measured file's checks, and the left/right rails from the components.
#include "wheelset/track/irregularity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/io/irregularity_file.hpp"
#include "test_util.hpp"

namespace wheelset::track {
namespace {

constexpr double kPi = std::numbers::pi;

// One-sided PSD [m^2/(rad/m)] of x sampled every ds, by Welch's method (Hann window, half-overlapping segments of
// n samples), at the bins Omega_k = 2 pi k / (n ds).
std::vector<double> welch(const std::vector<double>& x, double ds, std::size_t n) {
  std::vector<double> w(n), psd(n / 2, 0.0);
  double w2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(n));
    w2 += w[i] * w[i];
  }
  int segments = 0;
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2, ++segments)
    for (std::size_t k = 1; k < n / 2; ++k) {
      std::complex<double> X = 0;
      const std::complex<double> step = std::polar(1.0, -2 * kPi * static_cast<double>(k) / static_cast<double>(n));
      std::complex<double> e = 1;
      for (std::size_t i = 0; i < n; ++i, e *= step) X += w[i] * x[start + i] * e;
      psd[k] += 2 * ds / (2 * kPi * w2) * std::norm(X);
    }
  for (double& p : psd) p /= segments;
  return psd;
}

// The rails of FRA class 4, sampled every 0.25 m over 4 km, give back the target spectra in octave bands of
// wavelength from 4 to 64 m (inside the synthesised 2-100 m) to within 15 %: alignment and gauge from the lateral
// displacements, profile and cross level from the vertical ones.
TEST(Irregularity, SynthesisedRailsHaveTheFraSpectra) {
  SynthesisOptions o;
  o.fra_class = 4;
  o.length = 4000;
  const Irregularity irr = Irregularity::synthesise(o);
  const FraSpectrum S = FraSpectrum::of_class(4);
  const double ds = 0.25;
  const auto m = static_cast<std::size_t>(o.length / ds);
  std::vector<double> a(m), g(m), v(m), c(m);
  for (std::size_t i = 0; i < m; ++i) {
    const RailOffset l = irr.at(0, ds * static_cast<double>(i)), r = irr.at(1, ds * static_cast<double>(i));
    a[i] = 0.5 * (l.y + r.y);
    g[i] = l.y - r.y;
    v[i] = 0.5 * (l.z + r.z);
    c[i] = l.z - r.z;
  }
  const std::size_t n = 1024;  // 256 m segments
  struct Component {
    const std::vector<double>* x;
    double (FraSpectrum::*psd)(double) const;
    const char* name;
  };
  for (const Component& k : {Component{&a, &FraSpectrum::alignment, "alignment"}, Component{&g, &FraSpectrum::gauge, "gauge"},
                             Component{&v, &FraSpectrum::profile, "profile"},
                             Component{&c, &FraSpectrum::cross_level, "cross level"}}) {
    const std::vector<double> est = welch(*k.x, ds, n);
    for (double lambda = 64; lambda > 4 + 1e-9; lambda /= 2) {  // octave [lambda/2, lambda]
      double e = 0, t = 0;
      for (std::size_t b = 1; b < n / 2; ++b) {
        const double W = 2 * kPi * static_cast<double>(b) / (static_cast<double>(n) * ds);
        if (W < 2 * kPi / lambda || W >= 4 * kPi / lambda) continue;
        e += est[b];
        t += (S.*k.psd)(W);
      }
      EXPECT_NEAR(e / t, 1.0, 0.15) << k.name << ", wavelengths " << lambda / 2 << "-" << lambda << " m";
    }
  }
}

// Class 6 is smoother than class 4, a seed gives the same track twice, another seed another one, and scale 0 the
// smooth track's zeros.
TEST(Irregularity, ClassesSeedsAndScale) {
  auto rms = [](const Irregularity& irr) {
    double sum = 0;
    for (int i = 0; i < 4000; ++i) sum += std::pow(irr.at(0, 0.25 * i).y, 2);
    return std::sqrt(sum / 4000);
  };
  SynthesisOptions o;
  const double r4 = rms(Irregularity::synthesise(o));
  o.fra_class = 6;
  EXPECT_LT(rms(Irregularity::synthesise(o)), 0.5 * r4);
  o.fra_class = 4;
  EXPECT_EQ(Irregularity::synthesise(o).at(1, 123.4).z, Irregularity::synthesise(o).at(1, 123.4).z);
  SynthesisOptions other = o;
  other.seed = 2;
  EXPECT_NE(Irregularity::synthesise(other).at(1, 123.4).z, Irregularity::synthesise(o).at(1, 123.4).z);
  o.scale = 0;
  const RailOffset z = Irregularity::synthesise(o).at(0, 55.5);
  EXPECT_EQ(z.y, 0.0);
  EXPECT_EQ(z.dz, 0.0);
  EXPECT_THROW(FraSpectrum::of_class(7), InputError);
}

// A measured file: units from the header, the rails interpolated; a distance that does not increase is refused
// naming the file and line.
TEST(Irregularity, MeasuredFile) {
  const auto dir = test::temp_dir("irregularity");
  {
    std::ofstream f(dir / "ok.csv");
    f << "# a measured irregularity\ns [m],left_lateral [mm],right_lateral [mm],left_vertical [m],right_vertical [mm]\n";
    for (int i = 0; i <= 10; ++i) f << i << "," << i << "," << -i << "," << 1e-3 * 2 * i << "," << 0 << "\n";
  }
  const Irregularity irr = io::read_irregularity_file(dir / "ok.csv", 1.0);
  EXPECT_NEAR(irr.at(0, 4.5).y, 4.5e-3, 1e-12);
  EXPECT_NEAR(irr.at(1, 4.5).y, -4.5e-3, 1e-12);
  EXPECT_NEAR(irr.at(0, 4.5).z, 9e-3, 1e-12);
  EXPECT_NEAR(irr.at(0, 4.5).dy, 1e-3, 1e-12);
  EXPECT_NEAR(irr.at(0, 20).y, 10e-3, 1e-12);  // beyond the samples the end values hold
  EXPECT_EQ(irr.at(0, 20).dy, 0.0);
  {
    std::ofstream f(dir / "bad.csv");
    f << "s [m],left_lateral [mm],right_lateral [mm],left_vertical [mm],right_vertical [mm]\n0,0,0,0,0\n1,0,0,0,0\n"
         "0.5,0,0,0,0\n2,0,0,0,0\n";
  }
  try {
    io::read_irregularity_file(dir / "bad.csv", 1.0);
    FAIL() << "accepted a distance that does not increase";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:4: distance s = 0.5 m does not increase"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// The largest departure of each rail's vertical curvature z'' from its chord over [s, s + L], sampled at 400 points.
double chord_departure(const Irregularity& irr, double s, double L) {
  double worst = 0;
  for (int r = 0; r < 2; ++r) {
    const double a = irr.at(r, s).ddz, b = irr.at(r, s + L).ddz;
    for (int i = 1; i < 400; ++i) {
      const double f = i / 400.0;
      worst = std::max(worst, std::abs(irr.at(r, s + f * L).ddz - (a + f * (b - a))));
    }
  }
  return worst;
}

// The distance over which the rails' vertical curvature stays within tol of its chord (the rigid model's step on
// irregular track, docs/model.md §5.10): from every start along a short dip and across a synthesised track's
// period (the walk wraps), z'' departs from its chord by at most tol over the distance given, which reaches at
// least to the next knot and, in the dip, less than an interval beyond; a parabola (constant curvature) and smooth
// rails set no limit.
TEST(Irregularity, TheVerticalResolutionLengthHoldsTheCurvatureToItsChord) {
  const double tol = 1e-3, depth = 60e-6, L = 0.15;
  std::vector<double> s;
  for (int i = 0; i <= 100; ++i) s.push_back(9.9 + 0.0035 * i);
  std::array<std::vector<double>, 2> lat, vert;
  for (double x : s)
    for (int r = 0; r < 2; ++r) {
      lat[r].push_back(0.0);
      const double u = std::clamp((x - 10) / L, 0.0, 1.0);
      vert[r].push_back(-0.5 * depth * (r == 0 ? 1.0 : 0.5) * (1 - std::cos(2 * kPi * u)));
    }
  const Irregularity dip = Irregularity::from_samples(s, lat, vert, "a dip");
  double beyond = 1;  // the least reach past the next knot
  for (double x = 9.9; x < 10.2; x += 0.002) {
    const double d = dip.vertical_resolution_length(x, 1.0, tol);
    const double next_knot = *std::upper_bound(s.begin(), s.end(), x) - x;
    EXPECT_GE(d, next_knot - 1e-12) << x;  // z'' is linear up to the next knot (the spline is cubic)
    EXPECT_LE(chord_departure(dip, x, d), tol * (1 + 1e-9)) << x;
    beyond = std::min(beyond, d - next_knot);
  }
  // In the dip the slope of z'' changes at every knot by up to |z''''| h = 320 1/m^2 (h = 3.5 mm): there tol
  // (1e-3 1/m) holds a distance to less than one interval past the next knot.
  EXPECT_LT(beyond, 0.0035);

  std::array<std::vector<double>, 2> bent;
  std::vector<double> p = {0, 1, 2, 3, 4, 5};
  for (int r = 0; r < 2; ++r)
    for (double x : p) bent[r].push_back(1e-3 * x * x);
  const std::vector<double> none(p.size(), 0.0);
  const Irregularity parabola = Irregularity::from_samples(p, {none, none}, bent, "a parabola");
  EXPECT_EQ(parabola.vertical_resolution_length(1.5, 2.0, tol), 2.0);
  EXPECT_EQ(Irregularity().vertical_resolution_length(1.5, 2.0, tol), 2.0);
  const Irregularity lateral_only = Irregularity::from_samples(s, {vert[0], vert[1]}, lat, "lateral only");
  EXPECT_EQ(lateral_only.vertical_resolution_length(10.0, 2.0, tol), 2.0);
  // A long wave sampled every 0.5 mm: 256 intervals walked, 0.128 m, answer for the rest.
  std::vector<double> fine;
  std::array<std::vector<double>, 2> wave, flat;
  for (int i = 0; i <= 4000; ++i) {
    fine.push_back(0.0005 * i);
    for (int r = 0; r < 2; ++r) {
      wave[r].push_back(1e-3 * std::sin(2 * kPi * fine.back() / 20));
      flat[r].push_back(0.0);
    }
  }
  const Irregularity long_wave = Irregularity::from_samples(fine, flat, wave, "a long wave");
  EXPECT_NEAR(long_wave.vertical_resolution_length(0.5, 1.0, tol), 256 * 0.0005, 1e-9);

  SynthesisOptions o;
  o.fra_class = 6;
  o.length = 50;
  o.wavelength_min = 0.5;
  const Irregularity fra = Irregularity::synthesise(o);
  for (double x : {49.0, 49.9, 49.99}) {
    const double d = fra.vertical_resolution_length(x, 5.0, tol);
    ASSERT_GT(d, 0) << x;
    EXPECT_LE(chord_departure(fra, x, d), tol * (1 + 1e-9)) << x;
  }
}

}  // namespace
}  // namespace wheelset::track
