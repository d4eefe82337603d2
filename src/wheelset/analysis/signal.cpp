#include "wheelset/analysis/signal.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "wheelset/core/error.hpp"

namespace wheelset::analysis {

LowPass::LowPass(int order, double fc, double fs) : fs_(fs) {
  if (order < 2 || order % 2 != 0 || order > 12)
    throw InputError(fmt::format("low-pass filter order must be even, 2 to 12, got {}", order));
  require_positive(fs, "sampling frequency", "Hz");
  if (!(fc > 0 && fc < 0.5 * fs))
    throw InputError(fmt::format("low-pass corner frequency must lie in (0, {:g}) Hz (half the sampling frequency "
                                 "{:g} Hz), got {:g} Hz",
                                 0.5 * fs, fs, fc));
  // Analog Butterworth: pole pairs at angles theta_k = pi (2k - 1) / (2n) from the imaginary axis, damping
  // zeta_k = sin(theta_k); bilinear transform with K = tan(pi fc / fs) (prewarped: the corner maps exactly).
  const double K = std::tan(std::numbers::pi * fc / fs), K2 = K * K;
  for (int k = 1; k <= order / 2; ++k) {
    const double zeta = std::sin(std::numbers::pi * (2 * k - 1) / (2.0 * order));
    const double norm = 1 / (1 + 2 * zeta * K + K2);
    const double b0 = K2 * norm;
    sections_.push_back({b0, 2 * b0, b0, 2 * (K2 - 1) * norm, (1 - 2 * zeta * K + K2) * norm});
  }
}

std::vector<double> LowPass::apply(const std::vector<double>& x) const {
  std::vector<double> y = x;
  if (x.empty()) return y;
  for (const Section& s : sections_) {
    double x1 = y[0], x2 = y[0], y1 = y[0], y2 = y[0];  // the steady state of the first sample (DC gain 1)
    for (double& v : y) {
      const double in = v;
      const double out = s.b0 * in + s.b1 * x1 + s.b2 * x2 - s.a1 * y1 - s.a2 * y2;
      x2 = x1;
      x1 = in;
      y2 = y1;
      y1 = out;
      v = out;
    }
  }
  return y;
}

double LowPass::gain(double f) const {
  const std::complex<double> z1 = std::polar(1.0, -2 * std::numbers::pi * f / fs_);  // z^-1
  std::complex<double> h = 1;
  for (const Section& s : sections_) h *= (s.b0 + z1 * (s.b1 + z1 * s.b2)) / (1.0 + z1 * (s.a1 + z1 * s.a2));
  return std::abs(h);
}

std::vector<double> sliding_mean(const std::vector<double>& x, int window, int step) {
  WHEELSET_ASSERT(window >= 1 && step >= 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(x.size(), nan);
  std::vector<double> sum(x.size() + 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) sum[i + 1] = sum[i] + x[i];
  const auto w = static_cast<std::size_t>(window), st = static_cast<std::size_t>(step);
  double held = nan;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i + 1 >= w && (i + 1 - w) % st == 0) held = (sum[i + 1] - sum[i + 1 - w]) / static_cast<double>(w);
    out[i] = held;
  }
  return out;
}

std::vector<double> held_level(const std::vector<double>& x, int window) {
  WHEELSET_ASSERT(window >= 1);
  const auto w = static_cast<std::size_t>(window);
  std::vector<double> out(x.size(), std::numeric_limits<double>::quiet_NaN());
  // q[head, tail): indices of increasing values, the window's minimum at the front (each index enters once, so
  // a vector of x's size holds the queue: two thirds of the instructions of a std::deque).
  std::vector<std::size_t> q(x.size());
  std::size_t head = 0, tail = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    while (tail > head && x[q[tail - 1]] >= x[i]) --tail;
    q[tail++] = i;
    if (q[head] + w <= i) ++head;
    if (i + 1 >= w) out[i] = x[q[head]];
  }
  return out;
}

}  // namespace wheelset::analysis
