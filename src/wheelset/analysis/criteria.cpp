#include "wheelset/analysis/criteria.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wheelset/analysis/signal.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/model.hpp"

namespace wheelset::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFoot = 0.3048;        // [m]
constexpr double kKip = 4448.2216152605;  // [N]
constexpr int kFilterOrder = 4;         // docs/criteria.md: the order the standards leave open

using Signal = std::vector<double>;
using dynamics::nadal_limit;

// The worst utilisation of `signal` against `limit` (both per sample; NaN where not compared) and its exceedance.
void assess(Criterion& c, Signal signal, Signal limit, const ForceSeries& f) {
  double worst = -std::numeric_limits<double>::infinity();
  c.value = c.limit = kNaN;
  c.first_time = c.first_distance = kNaN;
  int exceeded = 0;
  for (std::size_t i = 0; i < signal.size(); ++i) {
    const double v = signal[i], l = limit[i];
    if (!(std::isfinite(v) && std::isfinite(l) && l > 0)) continue;
    if (v / l > worst) {
      worst = v / l;
      c.value = v;
      c.limit = l;
    }
    if (v > l) {
      if (exceeded++ == 0) {
        c.first_time = f.t[i];
        c.first_distance = f.speed * f.t[i];
      }
    }
  }
  c.utilisation = std::isfinite(worst) ? worst : kNaN;
  c.margin = 1 - c.utilisation;
  c.exceeded = exceeded > 0;
  c.time_exceeded = exceeded * f.dt;
  c.distance_exceeded = f.speed * c.time_exceeded;
  if (!std::isfinite(worst) && c.note.empty()) c.note = "never compared (no sample where the rule applies)";
  c.signal = std::move(signal);
  c.limit_signal = std::move(limit);
}

// The worse of a per-wheel criterion's two wheels (the higher utilisation; a wheel never compared loses).
Criterion worse(Criterion a, Criterion b) {
  a.wheel = 0;
  b.wheel = 1;
  if (std::isnan(a.utilisation) || (!std::isnan(b.utilisation) && b.utilisation > a.utilisation)) return b;
  return a;
}

Signal ratio(const Signal& a, const Signal& b) {
  Signal r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = b[i] > 0 ? a[i] / b[i] : kNaN;
  return r;
}

Signal constant(std::size_t n, double v) { return Signal(n, v); }

int samples_of(double duration, double dt) { return std::max(1, static_cast<int>(std::lround(duration / dt))); }

}  // namespace

std::vector<Criterion> evaluate_criteria(const ForceSeries& f, const CriteriaOptions& o) {
  const std::size_t n = f.t.size();
  if (n < 2) throw InputError(fmt::format("the criteria need at least two samples, got {}", n));
  require_positive(f.dt, "criteria sample interval", "s");
  require_positive(f.speed, "criteria speed", "m/s");
  for (int i = 0; i < 2; ++i) {
    require_positive(f.Q0[static_cast<std::size_t>(i)], "static wheel load", "N");
    WHEELSET_ASSERT(f.L[static_cast<std::size_t>(i)].size() == n && f.Q[static_cast<std::size_t>(i)].size() == n &&
                    f.angle[static_cast<std::size_t>(i)].size() == n);
  }
  const double fs = 1 / f.dt;
  const auto& L = f.L;
  const auto& Q = f.Q;
  const std::array<Signal, 2> LV{ratio(L[0], Q[0]), ratio(L[1], Q[1])};
  // Wheel k's unloading 1 - Q/Q0 from its vertical force q (raw or filtered).
  auto unloading_of = [&](const Signal& q, std::size_t k) {
    Signal u(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) u[i] = 1 - q[i] / f.Q0[k];
    return u;
  };
  const std::array<Signal, 2> unloading{unloading_of(Q[0], 0), unloading_of(Q[1], 1)};
  // The net lateral force of the axle on the track (the left wheel pushes its rail left, the right one right).
  Signal net_L(n), axle_Q(n);
  for (std::size_t i = 0; i < n; ++i) {
    net_L[i] = L[0][i] - L[1][i];
    axle_Q[i] = Q[0][i] + Q[1][i];
  }
  std::vector<Criterion> out;
  auto make = [](const char* name, const char* standard, const char* quantity) {
    Criterion c;
    c.name = name;
    c.standard = standard;
    c.quantity = quantity;
    return c;
  };
  // A filtered criterion needs its corner well below the sampling rate; otherwise it is reported as not evaluated.
  auto filter_note = [&](double fc) -> std::string {
    if (fc <= fs / 5) return {};
    return fmt::format("not evaluated: the {:g} Hz low-pass needs samples at {:g} Hz or more (output interval "
                       "{:g} s)",
                       fc, 5 * fc, f.dt);
  };
  auto not_evaluated = [&](Criterion c, const std::string& note) {
    c.note = note;
    c.value = c.limit = c.utilisation = c.margin = c.first_time = c.first_distance = kNaN;
    return c;
  };
  // Nadal's limit where the wheel flanges (tan delta > mu), NaN elsewhere (the rule does not apply on the tread).
  auto nadal_signal = [&](std::size_t k, double mu) {
    Signal lim(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double l = nadal_limit(f.angle[k][i], mu);
      lim[i] = l > 0 ? l : kNaN;
    }
    return lim;
  };

  // Nadal, instantaneous, at the wheel's actual contact angle: with the case's mu and the regulators' 0.5.
  for (const bool regulator : {false, true}) {
    const double mu = regulator ? o.regulator_mu : f.mu;
    std::array<Criterion, 2> w;
    for (std::size_t k = 0; k < 2; ++k) {
      w[k] = make(regulator ? "nadal_regulator" : "nadal", "Nadal (1908)",
                  regulator ? "wheel L/V against Nadal's limit at its contact angle, the regulators' mu"
                            : "wheel L/V against Nadal's limit at its contact angle, the case's mu");
      w[k].note = fmt::format("mu = {:g}; compared where tan(contact angle) > mu (the wheel flanges)", mu);
      assess(w[k], LV[k], nadal_signal(k, mu), f);
    }
    out.push_back(worse(std::move(w[0]), std::move(w[1])));
  }

  // Weinstock: the axle sum of |L/V| against the flanging wheel's Nadal limit plus mu (the other wheel sliding).
  {
    Criterion c = make("weinstock", "Weinstock (1984)", "axle sum of |L/V| against Nadal(flanging wheel) + mu");
    Signal sum(n), lim(n);
    for (std::size_t i = 0; i < n; ++i) {
      sum[i] = std::abs(LV[0][i]) + std::abs(LV[1][i]);
      const std::size_t fl = f.angle[0][i] >= f.angle[1][i] ? 0 : 1;
      const double nad = nadal_limit(f.angle[fl][i], f.mu);
      lim[i] = nad > 0 ? nad + f.mu : kNaN;
    }
    c.note = fmt::format("mu = {:g} on both wheels; compared where a wheel flanges", f.mu);
    assess(c, std::move(sum), std::move(lim), f);
    out.push_back(std::move(c));
  }

  // AAR Chapter XI: wheel L/V held for 50 ms against 1.0; the vertical wheel load held above 10 % of static.
  {
    const int w50 = samples_of(0.05, f.dt);
    std::array<Criterion, 2> lv, q;
    for (std::size_t k = 0; k < 2; ++k) {
      lv[k] = make("aar_wheel_lv", "AAR MSRP C-II Chapter XI", "wheel L/V held for 50 ms");
      assess(lv[k], held_level(LV[k], w50), constant(n, 1.0), f);
      q[k] = make("aar_wheel_unloading", "AAR MSRP C-II Chapter XI",
                  "wheel unloading 1 - Q/Q0 held for 50 ms (vertical load above 10 % of static)");
      assess(q[k], held_level(unloading[k], w50), constant(n, 0.9), f);
    }
    out.push_back(worse(std::move(lv[0]), std::move(lv[1])));
    out.push_back(worse(std::move(q[0]), std::move(q[1])));
  }

  // FRA (49 CFR 238 Appendix C, 213.333): forces low-passed at 25 Hz, each value held over 5 ft of travel; wheel
  // L/V against Nadal with mu 0.5 at the contact angle, net axle L/V against 0.5 + 5/Va (Va the static axle load in
  // kips), the vertical wheel load above 10 % of static.
  {
    Criterion wheel = make("fra_wheel_lv", "FRA 49 CFR 238 App. C / 213.333",
                           "wheel L/V, 25 Hz low-pass, held over 5 ft, against Nadal with mu 0.5");
    Criterion axle = make("fra_axle_lv", "FRA 49 CFR 213.333", "net axle L/V, 25 Hz low-pass, held over 5 ft");
    Criterion vert = make("fra_wheel_unloading", "FRA 49 CFR 238 App. C",
                          "wheel unloading 1 - Q/Q0, 25 Hz low-pass, held over 5 ft (vertical load above 10 % of "
                          "static)");
    if (const std::string note = filter_note(25); !note.empty()) {
      for (Criterion* c : {&wheel, &axle, &vert}) out.push_back(not_evaluated(*c, note));
    } else {
      const LowPass lp(kFilterOrder, 25, fs);
      const int w5ft = samples_of(5 * kFoot / f.speed, f.dt);
      const Signal nl = lp.apply(net_L), aq = lp.apply(axle_Q);
      const double Va = (f.Q0[0] + f.Q0[1]) / kKip;
      Signal net_lv = ratio(nl, aq);
      for (double& v : net_lv) v = std::abs(v);
      assess(axle, held_level(net_lv, w5ft), constant(n, 0.5 + 5 / Va), f);
      axle.note = fmt::format("limit 0.5 + 5/Va with Va = {:.1f} kips", Va);
      std::array<Criterion, 2> wk{wheel, wheel}, vk{vert, vert};
      for (std::size_t k = 0; k < 2; ++k) {
        const Signal qk = lp.apply(Q[k]);
        assess(wk[k], held_level(ratio(lp.apply(L[k]), qk), w5ft), nadal_signal(k, o.regulator_mu), f);
        assess(vk[k], held_level(unloading_of(qk, k), w5ft), constant(n, 0.9), f);
      }
      out.push_back(worse(std::move(wk[0]), std::move(wk[1])));
      out.push_back(std::move(axle));
      out.push_back(worse(std::move(vk[0]), std::move(vk[1])));
    }
  }

  // EN 14363 / UIC 518: forces low-passed at 20 Hz; (Y/Q) of each wheel and the track-shift force sum Y as sliding
  // means over 2 m in steps of 0.5 m; (Y/Q) against 0.8, |sum Y| against alpha (10 + P0/3) kN.
  {
    Criterion yq = make("en14363_yq", "EN 14363 / UIC 518", "wheel (Y/Q), 20 Hz low-pass, 2 m sliding mean");
    Criterion shift = make("en14363_track_shift", "EN 14363 / UIC 518",
                           "track-shift force |sum Y| [N], 20 Hz low-pass, 2 m sliding mean");
    const int w2m = samples_of(2.0 / f.speed, f.dt), step = samples_of(0.5 / f.speed, f.dt);
    if (const std::string note = filter_note(20); !note.empty()) {
      out.push_back(not_evaluated(yq, note));
      out.push_back(not_evaluated(shift, note));
    } else if (w2m > static_cast<int>(n)) {
      const std::string short_run = fmt::format("not evaluated: the run covers {:.3g} m, less than the 2 m window",
                                                f.speed * f.t.back());
      out.push_back(not_evaluated(yq, short_run));
      out.push_back(not_evaluated(shift, short_run));
    } else {
      const LowPass lp(kFilterOrder, 20, fs);
      std::array<Criterion, 2> yk{yq, yq};
      for (std::size_t k = 0; k < 2; ++k)
        assess(yk[k], sliding_mean(ratio(lp.apply(L[k]), lp.apply(Q[k])), w2m, step), constant(n, o.yq_limit), f);
      out.push_back(worse(std::move(yk[0]), std::move(yk[1])));
      Signal sy = sliding_mean(lp.apply(net_L), w2m, step);
      for (double& v : sy) v = std::abs(v);
      const double P0_kN = (f.Q0[0] + f.Q0[1]) / 1e3;
      assess(shift, std::move(sy), constant(n, o.track_shift_alpha * (10 + P0_kN / 3) * 1e3), f);
      shift.note = fmt::format("limit alpha (10 + P0/3) kN with alpha = {:g}, P0 = {:.1f} kN", o.track_shift_alpha,
                               P0_kN);
      out.push_back(std::move(shift));
    }
  }

  // JNR / RTRI: wheel Q/P (L/V) against 0.8 where it is held for 0.05 s or longer, and against 0.04/t where it is
  // held for a shorter time t: the worst, over every duration t up to 0.05 s, of the level held for t against its
  // limit.
  {
    std::array<Criterion, 2> jk;
    const int w50 = samples_of(0.05, f.dt);
    for (std::size_t k = 0; k < 2; ++k) {
      jk[k] = make("jnr_qp", "JNR / RTRI", "wheel Q/P (L/V) held for t, against 0.8 (t >= 0.05 s) or 0.04/t");
      Signal worst_level(n, kNaN), worst_limit(n, kNaN);
      // h is the level held for m samples, held_level(LV, m), from the one for m - 1: the minimum over the m
      // samples to i is that of the m - 1 to i and the m - 1 to i - 1 (one pass a duration, no queue).
      Signal h = LV[k];
      for (int m = 1; m <= w50; ++m) {
        const double t = m * f.dt, lim = t >= 0.05 - 1e-12 ? 0.8 : 0.04 / t;
        const auto mm = static_cast<std::size_t>(m);
        if (mm > n) {
          std::fill(h.begin(), h.end(), kNaN);
        } else if (mm > 1) {
          for (std::size_t i = n - 1; i + 1 >= mm; --i) h[i] = std::min(h[i], h[i - 1]);
          h[mm - 2] = kNaN;
        }
        for (std::size_t i = 0; i < n; ++i)
          if (std::isfinite(h[i]) && (!std::isfinite(worst_level[i]) || h[i] / lim > worst_level[i] / worst_limit[i])) {
            worst_level[i] = h[i];
            worst_limit[i] = lim;
          }
      }
      assess(jk[k], std::move(worst_level), std::move(worst_limit), f);
      jk[k].note = "the limit shown is that of the duration whose held level comes nearest it";
    }
    out.push_back(worse(std::move(jk[0]), std::move(jk[1])));
  }

  // Wheel unloading Delta Q / Q0 against 0.6 (unfiltered).
  {
    std::array<Criterion, 2> uk;
    for (std::size_t k = 0; k < 2; ++k) {
      uk[k] = make("wheel_unloading", "EN 14363 (twist) / JNR", "wheel unloading Delta Q / Q0 = 1 - Q/Q0");
      assess(uk[k], unloading[k], constant(n, 0.6), f);
    }
    out.push_back(worse(std::move(uk[0]), std::move(uk[1])));
  }
  return out;
}

}  // namespace wheelset::analysis
