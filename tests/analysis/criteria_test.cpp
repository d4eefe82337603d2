// The running-safety criteria and their signal processing (docs/criteria.md) on signals with known answers.
#include "wheelset/analysis/criteria.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "wheelset/analysis/signal.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/model.hpp"

namespace wheelset::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
using dynamics::nadal_limit;

// The bilinear Butterworth's exact magnitude: |H|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2n)).
TEST(LowPass, GainIsTheDiscreteButterworths) {
  for (int order : {2, 4, 6}) {
    const LowPass lp(order, 20, 500);
    EXPECT_NEAR(lp.gain(0), 1, 1e-12);
    EXPECT_NEAR(lp.gain(20), 1 / std::sqrt(2.0), 1e-12) << order;  // -3.01 dB at the corner
    for (double f : {5.0, 40.0, 100.0}) {
      const double r = std::tan(kPi * f / 500) / std::tan(kPi * 20 / 500);
      EXPECT_NEAR(lp.gain(f), 1 / std::sqrt(1 + std::pow(r, 2 * order)), 1e-12) << order << " " << f;
    }
  }
}

// A sinusoid at the corner comes out with amplitude 1/sqrt(2) once the start has died away; a constant is kept.
TEST(LowPass, ASinusoidAtTheCornerIsAttenuatedByRootTwo) {
  const double fs = 1000, fc = 25;
  const LowPass lp(4, fc, fs);
  std::vector<double> x(4000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 3 + std::sin(2 * kPi * fc * static_cast<double>(i) / fs);
  const std::vector<double> y = lp.apply(x);
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 2000; i < y.size(); ++i) lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
  EXPECT_NEAR(0.5 * (hi - lo), 1 / std::sqrt(2.0), 2e-3);  // sampled peaks: 40 samples per period
  EXPECT_NEAR(0.5 * (hi + lo), 3, 2e-3);
  EXPECT_NEAR(lp.apply(std::vector<double>(50, 2.5)).back(), 2.5, 1e-12);
}

TEST(LowPass, RefusesACornerAboveNyquist) {
  EXPECT_THROW(LowPass(4, 300, 500), InputError);
  EXPECT_THROW(LowPass(3, 20, 500), InputError);
}

// The 2 m sliding mean: of a ramp, the value at the window's centre; of a sinusoid of 2 m wavelength, zero; of a
// 1 m rectangle of height 1, at most 1/2.
TEST(SlidingMean, KnownSignals) {
  const int w = 200, step = 50;  // 2 m and 0.5 m at 1 cm per sample
  std::vector<double> ramp(1000), sine(1000), rect(1000, 0.0);
  for (std::size_t i = 0; i < 1000; ++i) {
    ramp[i] = 0.01 * static_cast<double>(i);
    sine[i] = std::sin(2 * kPi * 0.01 * static_cast<double>(i) / 2.0);
  }
  for (std::size_t i = 400; i < 500; ++i) rect[i] = 1;
  const auto mr = sliding_mean(ramp, w, step), ms = sliding_mean(sine, w, step), mq = sliding_mean(rect, w, step);
  EXPECT_TRUE(std::isnan(mr[198]));
  EXPECT_NEAR(mr[199], 0.01 * 99.5, 1e-12);  // the mean of samples 0..199
  EXPECT_NEAR(mr[249], 0.01 * 149.5, 1e-12);
  EXPECT_EQ(mr[248], mr[199]);  // held between the 0.5 m steps
  double max_s = 0, max_q = 0;
  for (std::size_t i = 199; i < 1000; ++i) max_s = std::max(max_s, std::abs(ms[i])), max_q = std::max(max_q, mq[i]);
  EXPECT_LT(max_s, 1e-12);
  EXPECT_NEAR(max_q, 0.5, 1e-12);
}

// A force series at 1 kHz with constant loads, the lateral force of wheel 0 shaped by `lv` (L/V), wheel 1 at rest.
ForceSeries series(double speed, double duration, const std::function<double(double)>& lv, double angle = 1.2217) {
  ForceSeries f;
  f.dt = 1e-3;
  f.speed = speed;
  f.mu = 0.5;
  f.Q0 = {50e3, 50e3};
  const auto n = static_cast<std::size_t>(std::lround(duration / f.dt)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * f.dt;
    f.t.push_back(t);
    for (std::size_t k = 0; k < 2; ++k) {
      f.Q[k].push_back(50e3);
      f.L[k].push_back(k == 0 ? 50e3 * lv(t) : 0.0);
      f.angle[k].push_back(k == 0 ? angle : 0.05);
    }
  }
  return f;
}

std::function<double(double)> pulse(double start, double length, double height, double base = 0.1) {
  return [=](double t) { return t >= start - 1e-9 && t < start + length - 1e-9 ? height : base; };
}

const Criterion& find(const std::vector<Criterion>& cs, const std::string& name) {
  for (const Criterion& c : cs)
    if (c.name == name) return c;
  throw std::runtime_error("no criterion " + name);
}

TEST(Criteria, NadalAndWeinstockAtTheContactAngle) {
  EXPECT_NEAR(nadal_limit(70 * kPi / 180, 0.5), (std::tan(70 * kPi / 180) - 0.5) / (1 + 0.5 * std::tan(70 * kPi / 180)),
              1e-15);
  const auto cs = evaluate_criteria(series(20, 0.5, [](double) { return 0.9; }, 70 * kPi / 180));
  const Criterion& n = find(cs, "nadal");
  EXPECT_EQ(n.wheel, 0);
  EXPECT_NEAR(n.value, 0.9, 1e-12);
  EXPECT_NEAR(n.limit, nadal_limit(70 * kPi / 180, 0.5), 1e-12);  // 0.9468
  EXPECT_NEAR(n.margin, 1 - 0.9 / n.limit, 1e-12);
  EXPECT_FALSE(n.exceeded);
  const Criterion& w = find(cs, "weinstock");
  EXPECT_NEAR(w.value, 0.9, 1e-12);  // the other wheel's L is zero
  EXPECT_NEAR(w.limit, n.limit + 0.5, 1e-12);
  // On the tread (1:20) Nadal does not apply.
  const auto tread = evaluate_criteria(series(20, 0.5, [](double) { return 0.2; }, 0.05));
  EXPECT_TRUE(std::isnan(find(tread, "nadal").value));
}

// AAR's 50 ms rule: a 40 ms L/V pulse of 1.2 passes, a 60 ms one exceeds 1.0 for the 10 ms (+ one sample) during
// which the last 50 ms were all above it.
TEST(Criteria, AarFiftyMillisecondRule) {
  const Criterion p40 = find(evaluate_criteria(series(20, 0.5, pulse(0.2, 0.040, 1.2))), "aar_wheel_lv");
  EXPECT_FALSE(p40.exceeded);
  EXPECT_NEAR(p40.value, 0.1, 1e-12);
  const Criterion p60 = find(evaluate_criteria(series(20, 0.5, pulse(0.2, 0.060, 1.2))), "aar_wheel_lv");
  EXPECT_TRUE(p60.exceeded);
  EXPECT_NEAR(p60.value, 1.2, 1e-12);
  EXPECT_NEAR(p60.first_time, 0.249, 1e-9);  // the first sample whose last 50 samples are all in the pulse
  EXPECT_NEAR(p60.time_exceeded, 0.011, 1e-9);
  EXPECT_NEAR(p60.distance_exceeded, 20 * 0.011, 1e-9);
}

// FRA's 5 ft rule at three speeds: a pulse half the time of 5 ft passes; one twice as long exceeds for the pulse
// less the 5 ft window less what the 25 Hz low-pass takes off (the filtered pulse crosses the limit later on the
// rise than on the fall: the step response's times to the limit's level and to its complement).
TEST(Criteria, FraFiveFootRuleAtSeveralSpeeds) {
  const double base = 0.1, height = 1.2, lim = nadal_limit(1.2217, 0.5);
  const std::vector<double> step = LowPass(4, 25, 1000).apply([] {
    std::vector<double> u(200, 1.0);
    u[0] = 0;
    return u;
  }());
  auto time_to = [&](double level) {
    std::size_t i = 0;
    while (step[i] < level) ++i;
    return static_cast<double>(i) * 1e-3;
  };
  const double p = (lim - base) / (height - base), shortening = time_to(p) - time_to(1 - p);
  EXPECT_GT(shortening, 0.005);  // about 8 ms
  for (double v : {10.0, 20.0, 40.0}) {
    const double t5 = 5 * 0.3048 / v;
    const Criterion half = find(evaluate_criteria(series(v, 1.0, pulse(0.3, 0.5 * t5, height, base))), "fra_wheel_lv");
    EXPECT_FALSE(half.exceeded) << v;
    const Criterion twice = find(evaluate_criteria(series(v, 1.0, pulse(0.3, 2 * t5, height, base))), "fra_wheel_lv");
    EXPECT_TRUE(twice.exceeded) << v;
    EXPECT_NEAR(twice.time_exceeded, t5 - shortening, 2e-3) << v;  // two samples
    EXPECT_NEAR(twice.distance_exceeded, v * twice.time_exceeded, 1e-9) << v;
  }
}

// EN 14363's 2 m mean of Y/Q: a 1 m pulse of 1.2 averages to about 0.65 (< 0.8), a 3 m one to 1.2.
TEST(Criteria, EnTwoMetreMean) {
  const double v = 20;
  const Criterion short_pulse = find(evaluate_criteria(series(v, 1.0, pulse(0.3, 1.0 / v, 1.2))), "en14363_yq");
  EXPECT_FALSE(short_pulse.exceeded);
  EXPECT_NEAR(short_pulse.value, 0.5 * 1.2 + 0.5 * 0.1, 0.03);
  const Criterion long_pulse = find(evaluate_criteria(series(v, 1.0, pulse(0.3, 3.0 / v, 1.2))), "en14363_yq");
  EXPECT_TRUE(long_pulse.exceeded);
  EXPECT_NEAR(long_pulse.value, 1.2, 0.01);
  // The track-shift force: |sum Y| = 0.6 Q0 = 30 kN held against 0.85 (10 + 100/3) = 36.8 kN.
  const Criterion shift = find(evaluate_criteria(series(v, 1.0, [](double) { return 0.6; })), "en14363_track_shift");
  EXPECT_NEAR(shift.value, 30e3, 1);
  EXPECT_NEAR(shift.limit, 0.85 * (10 + 100.0 / 3) * 1e3, 1e-6);
}

// JNR: a 30 ms pulse may reach 0.04/0.03 = 1.33; 1.2 passes, 1.5 exceeds; a 60 ms pulse of 0.9 exceeds 0.8.
TEST(Criteria, JnrDurationRule) {
  const Criterion a = find(evaluate_criteria(series(20, 0.5, pulse(0.2, 0.030, 1.2))), "jnr_qp");
  EXPECT_FALSE(a.exceeded);
  EXPECT_NEAR(a.utilisation, 1.2 / (0.04 / 0.030), 1e-9);
  EXPECT_NEAR(a.limit, 0.04 / 0.030, 1e-9);
  EXPECT_TRUE(find(evaluate_criteria(series(20, 0.5, pulse(0.2, 0.030, 1.5))), "jnr_qp").exceeded);
  const Criterion c = find(evaluate_criteria(series(20, 0.5, pulse(0.2, 0.060, 0.9))), "jnr_qp");
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.limit, 0.8, 1e-12);
  // A run shorter than 50 ms (21 samples): the durations up to its length count, the longer ones hold nothing.
  const Criterion d = find(evaluate_criteria(series(20, 0.020, pulse(0.005, 0.010, 3.0))), "jnr_qp");
  EXPECT_FALSE(d.exceeded);
  EXPECT_NEAR(d.utilisation, 3.0 / (0.04 / 0.010), 1e-9);
}

TEST(Criteria, WheelUnloadingAndCoarseSamples) {
  ForceSeries f = series(20, 0.5, [](double) { return 0.1; });
  f.Q[1][300] = 15e3;  // one sample at 30 % of static: Delta Q / Q0 = 0.7 > 0.6, but not held for 50 ms
  const auto cs = evaluate_criteria(f);
  const Criterion& u = find(cs, "wheel_unloading");
  EXPECT_EQ(u.wheel, 1);
  EXPECT_NEAR(u.value, 0.7, 1e-12);
  EXPECT_TRUE(u.exceeded);
  EXPECT_FALSE(find(cs, "aar_wheel_unloading").exceeded);
  // Samples at 50 Hz cannot carry a 20 or 25 Hz low-pass: those criteria say so instead of a number.
  ForceSeries coarse = series(20, 2.0, [](double) { return 0.1; });
  ForceSeries c2;
  c2.dt = 0.02;
  c2.speed = 20;
  c2.mu = 0.5;
  c2.Q0 = coarse.Q0;
  for (std::size_t i = 0; i < coarse.t.size(); i += 20) {
    c2.t.push_back(coarse.t[i]);
    for (std::size_t k = 0; k < 2; ++k) {
      c2.L[k].push_back(coarse.L[k][i]);
      c2.Q[k].push_back(coarse.Q[k][i]);
      c2.angle[k].push_back(coarse.angle[k][i]);
    }
  }
  const auto cc = evaluate_criteria(c2);
  EXPECT_TRUE(std::isnan(find(cc, "fra_wheel_lv").value));
  EXPECT_NE(find(cc, "en14363_yq").note.find("needs samples at 100 Hz"), std::string::npos)
      << find(cc, "en14363_yq").note;
  EXPECT_FALSE(std::isnan(find(cc, "aar_wheel_lv").value));
}

}  // namespace
}  // namespace wheelset::analysis
