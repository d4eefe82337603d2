#include "wheelset/geometry/contact_search.hpp"

#include "wheelset/geometry/side_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"

namespace wheelset::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<Side, 2> kSides{Side::left, Side::right};

// Where the contact angle delta(x) first reaches `threshold` between a (below it, delta(a) = da) and b (at or
// above, delta(b) = db), to 1e-10 m: Brent's method on delta - threshold (a NaN, a failed solve, counts as below).
// Its interpolation converges in a few solves where delta is smooth (bisection from half a millimetre takes 23);
// across a contact jump its bracket closes on the jump as bisection's would, no faster (25 solves on the paper's
// jump: flange_onset finds a jump by the second contact's separation instead).
template <class Delta>
double onset_between(Delta&& delta, double a, double b, double da, double db, double threshold) {
  auto g = [&](double x) {
    const double d = delta(x);
    return std::isnan(d) ? -threshold : d - threshold;
  };
  const auto r = core::brent(g, a, b, da - threshold, db - threshold, 1e-10, 60);
  return r.bracketed ? r.x : 0.5 * (a + b);
}

/// Gap of one wheel and its derivatives at axial coordinate Y, pose (y, h = 0, phi), psi = 0.
struct Gap {
  bool valid = false;
  double G = kInf, GY = 0, GYY = 0;
  double Gy = 0, Gphi = 0;                   // first partials (G_h = 1)
  double Gyy = 0, Gyphi = 0, Gphiphi = 0;    // second partials in q = (y, h, phi)
  double GYy = 0, GYphi = 0;                 // mixed with Y
  double Py = 0, PyY = 0, Pyphi = 0;         // contact point lateral position and its partials
  WheelEval w;
  RailEval r;
};

/// A candidate contact (a local minimum of the gap) on one wheel.
struct Cand {
  double Y = 0;
  double G = kInf;
  bool end = false;  // the minimum is at an end of the valid domain (a corner contact)
};

/// Solution at one y (psi = 0) with the active contact of each wheel and the derivative data.
struct Solution {
  double y = 0, h = 0, phi = 0;
  std::array<Cand, 2> active{};
  std::array<Gap, 2> gap{};
  std::array<std::optional<Cand>, 2> second{};
  std::array<Gap, 2> second_gap{};
  // Derivatives along y.
  double h1 = 0, h2 = 0, phi1 = 0, phi2 = 0;
  std::array<double, 2> Y1{};
  bool ok = false;
};

class Searcher {
 public:
  Searcher(const WheelsetTrack& t, const SearchOptions& o) : t_(t), o_(o) {}

  /// cos and sin of a roll (of a yaw), remembered for the next call: a refinement or a scan asks for one angle
  /// again and again (the same numbers as computing them each time).
  struct Trig {
    double c, s;
  };
  Trig cos_sin(double phi) const { return trig_phi_.at(phi); }
  Trig cos_sin_psi(double psi) const { return trig_psi_.at(psi); }

  Gap gap(Side s, double Y, double y, double phi) const {
    Gap g;
    const int i = index(s);
    if (Y < t_.wheel_Y_min(s) || Y > t_.wheel_Y_max(s)) return g;
    const Trig roll = cos_sin(phi);
    const double c = roll.c, sn = roll.s;
    const WheelEval w = t_.wheel(s, Y, wh_[i]);
    const double Py = y + Y * c + w.rho * sn;
    if (!t_.rail_contains(s, Py)) return g;
    const double Pz = Y * sn - w.rho * c;
    const RailEval r = t_.rail(s, Py, rh_[i]);
    g.valid = true;
    g.w = w;
    g.r = r;
    g.Py = Py;
    const double PyY = c + w.d1 * sn, PzY = sn - w.d1 * c;
    const double PyYY = w.d2 * sn, PzYY = -w.d2 * c;
    const double Pyphi = -Y * sn + w.rho * c, Pzphi = Y * c + w.rho * sn;
    const double Pyphiphi = -Pzphi, Pzphiphi = Pyphi;
    const double PyYphi = -sn + w.d1 * c, PzYphi = c + w.d1 * sn;
    g.PyY = PyY;
    g.Pyphi = Pyphi;
    g.G = Pz - r.eta;
    g.GY = PzY - r.d1 * PyY;
    g.GYY = PzYY - r.d2 * PyY * PyY - r.d1 * PyYY;
    g.Gy = -r.d1;
    g.Gphi = Pzphi - r.d1 * Pyphi;
    g.Gyy = -r.d2;
    g.Gyphi = -r.d2 * Pyphi;
    g.Gphiphi = Pzphiphi - r.d2 * Pyphi * Pyphi - r.d1 * Pyphiphi;
    g.GYy = -r.d2 * PyY;
    g.GYphi = PzYphi - r.d2 * PyY * Pyphi - r.d1 * PyYphi;
    return g;
  }

  /// Valid axial range of wheel s at pose (y, phi): wheel domain intersected with P_y inside the rail domain.
  bool valid_range(Side s, double y, double phi, double& lo, double& hi) const {
    const Trig roll = cos_sin(phi);
    const double c = roll.c, sn = roll.s;
    const int i = index(s);
    const double wlo = t_.wheel_Y_min(s), whi = t_.wheel_Y_max(s);
    auto py = [&](double Y) { return y + Y * c + t_.wheel(s, Y, wh_[i]).rho * sn; };
    auto solve_for = [&](double u) {  // P_y(Y) = u (monotone in Y): Newton from a linear guess, else bisection
      double Y = std::clamp((u - y - t_.r0(s) * sn) / c, wlo, whi);
      for (int k = 0; k < 8; ++k) {
        const WheelEval w = t_.wheel(s, Y, wh_[i]);
        const double f = y + Y * c + w.rho * sn - u, df = c + w.d1 * sn;
        if (!(df > 0.1)) break;
        const double Yn = std::clamp(Y - f / df, wlo, whi);
        if (std::abs(Yn - Y) < 1e-13) return Yn;
        Y = Yn;
      }
      double a = wlo, b = whi;
      if (py(a) >= u) return a;
      if (py(b) <= u) return b;
      for (int k = 0; k < 100 && b - a > 1e-13; ++k) {
        const double m = 0.5 * (a + b);
        (py(m) < u ? a : b) = m;
      }
      return 0.5 * (a + b);
    };
    lo = std::max(wlo, solve_for(t_.rail_u_min(s)));
    hi = std::min(whi, solve_for(t_.rail_u_max(s)));
    return hi > lo;
  }

  /// Scan of wheel s at (y, phi): the discrete local minima of the gap, refined, sorted by gap. A discrete minimum
  /// whose refinement bracket holds one of the `known` candidates (local minima already refined at this pose) is
  /// that candidate and is left out.
  void scan(Side s, double y, double phi, std::vector<Cand>& out, const std::vector<Cand>* known = nullptr) {
    out.clear();
    const auto& ws = t_.wheel_samples(s);
    const auto& rs = t_.rail_samples(s);
    const Trig roll = cos_sin(phi);
    const double c = roll.c, sn = roll.s;
    // Wheel samples over the rail (P_y = y + Y c + rho s with rho within r0 - 0.02 .. r0 + 0.06 m), 2 mm margin.
    const double r_lo = t_.r0(s) - 0.02, r_hi = t_.r0(s) + 0.06;
    const double shift_lo = std::min(r_lo * sn, r_hi * sn), shift_hi = std::max(r_lo * sn, r_hi * sn);
    const double Ylo = (t_.rail_u_min(s) - y - shift_hi) / c - 2e-3, Yhi = (t_.rail_u_max(s) - y - shift_lo) / c + 2e-3;
    const auto k0 = static_cast<std::size_t>(std::lower_bound(ws.begin(), ws.end(), Ylo) - ws.begin());
    const auto k1 = static_cast<std::size_t>(std::upper_bound(ws.begin(), ws.end(), Yhi) - ws.begin());
    const std::size_t nw = k1 > k0 ? k1 - k0 : 0;
    wy_.resize(nw);
    wpy_.resize(nw);
    wg_.resize(nw);
    wpz_.resize(nw);
    // The rail under a wheel sample by linear interpolation between the rail samples, as the rail samples below
    // take the wheel between its samples: a scan only locates the discrete minima, which refine() then solves on
    // the exact curves (the interpolation is off by at most ~3 um where the rail head's radius is 10 mm).
    const auto& wr = t_.wheel_sample_rho(s);
    const auto& re = t_.rail_sample_eta(s);
    const std::size_t nr = rs.size();
    std::size_t r = 0;  // rs[r] <= Py < rs[r + 1] for the last sample; the samples' Py rise with Y but need not
    for (std::size_t k = 0; k < nw; ++k) {
      const double Y = ws[k0 + k], rho = wr[k0 + k];
      const double Py = y + Y * c + rho * sn, Pz = Y * sn - rho * c;
      wy_[k] = Y;
      wpy_[k] = Py;
      wpz_[k] = Pz;
      if (!t_.rail_contains(s, Py) || nr < 2) {
        wg_[k] = kInf;
        continue;
      }
      while (r + 2 < nr && rs[r + 1] <= Py) ++r;
      while (r > 0 && rs[r] > Py) --r;
      const double w = std::clamp((Py - rs[r]) / (rs[r + 1] - rs[r]), 0.0, 1.0);
      wg_[k] = Pz - (re[r] + w * (re[r + 1] - re[r]));
    }
    // Rail samples mapped onto the wheel (linear interpolation between wheel samples), merged in Y order.
    my_.clear();
    mg_.clear();
    std::size_t k = 0;
    for (std::size_t j = 0; j < rs.size(); ++j) {
      const double u = rs[j];
      while (k + 1 < nw && wpy_[k + 1] < u) ++k;
      if (k + 1 >= nw || wpy_[k] > u) continue;
      const double w = (u - wpy_[k]) / (wpy_[k + 1] - wpy_[k]);
      if (!(w >= 0 && w <= 1)) continue;
      my_.push_back(wy_[k] + w * (wy_[k + 1] - wy_[k]));
      mg_.push_back(wpz_[k] + w * (wpz_[k + 1] - wpz_[k]) - re[j]);
    }
    sy_.clear();
    sg_.clear();
    std::size_t a = 0, b = 0;
    while (a < wy_.size() || b < my_.size()) {
      if (b >= my_.size() || (a < wy_.size() && wy_[a] <= my_[b])) {
        sy_.push_back(wy_[a]);
        sg_.push_back(wg_[a]);
        ++a;
      } else {
        sy_.push_back(my_[b]);
        sg_.push_back(mg_[b]);
        ++b;
      }
    }
    // Discrete local minima.
    double gmin = kInf;
    for (double g : sg_) gmin = std::min(gmin, g);
    if (!std::isfinite(gmin)) return;
    const double keep = gmin + o_.secondary_window + 2e-4;
    cand_.clear();
    const std::size_t n = sy_.size();
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(sg_[j]) || sg_[j] > keep) continue;
      const double gl = j > 0 ? sg_[j - 1] : kInf, gr = j + 1 < n ? sg_[j + 1] : kInf;
      if (sg_[j] <= gl && sg_[j] <= gr) cand_.push_back(j);
    }
    std::sort(cand_.begin(), cand_.end(), [&](std::size_t p, std::size_t q) { return sg_[p] < sg_[q]; });
    if (cand_.size() > 6) cand_.resize(6);
    const double vlo = t_.wheel_Y_min(s), vhi = t_.wheel_Y_max(s);
    for (std::size_t j : cand_) {
      Cand cd;
      cd.Y = sy_[j];
      const double lo = j > 0 ? std::max(sy_[j - 1], vlo) : vlo;
      const double hi = j + 1 < n ? std::min(sy_[j + 1], vhi) : vhi;
      if (known && std::any_of(known->begin(), known->end(), [&](const Cand& e) {
            return std::isfinite(e.G) && e.Y >= lo && e.Y <= hi;
          }))
        continue;
      refine(s, cd, y, phi, lo, hi);
      if (!std::isfinite(cd.G)) continue;
      bool dup = false;
      for (const auto& e : out)
        if (std::abs(e.Y - cd.Y) < 1e-7) dup = true;
      if (!dup) out.push_back(cd);
    }
    std::sort(out.begin(), out.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
  }

  /// Safeguarded Newton for the minimum of the gap of wheel s on [lo, hi], starting at cd.Y. Ends of the bracket
  /// where the gap is undefined (off the rail or the wheel) are pulled in by bisection; a minimum at such a domain
  /// end is a corner contact (cd.end). If the minimum lies beyond a bracket end that is not a domain end, the
  /// bracket is widened.
  void refine(Side s, Cand& cd, double y, double phi, double lo, double hi) const {
    cd.end = false;
    lo = std::max(lo, t_.wheel_Y_min(s));
    hi = std::min(hi, t_.wheel_Y_max(s));
    if (!(hi >= lo)) {
      cd.G = kInf;
      return;
    }
    double x = std::clamp(cd.Y, lo, hi);
    Gap gx = gap(s, x, y, phi);
    if (!gx.valid) {
      double best = kInf;
      for (int k = 0; k <= 16; ++k) {
        const double t = lo + (hi - lo) * k / 16.0;
        const Gap g = gap(s, t, y, phi);
        if (g.valid && g.G < best) {
          best = g.G;
          x = t;
        }
      }
      if (!std::isfinite(best)) {
        cd.G = kInf;
        return;
      }
    }
    for (int widen = 0; widen < 6; ++widen) {
      double a = lo, b = hi;
      bool a_end = a <= t_.wheel_Y_min(s), b_end = b >= t_.wheel_Y_max(s);
      Gap ga = gap(s, a, y, phi), gb = gap(s, b, y, phi);
      // Where an end has no gap (the rail does not reach below it), bisect towards x for the last point that has.
      auto valid_edge = [&](double bad, double good) {
        for (int k = 0; k < 60 && std::abs(good - bad) > 1e-14; ++k) {
          const double m = 0.5 * (bad + good);
          (gap(s, m, y, phi).valid ? good : bad) = m;
        }
        return good;
      };
      if (!ga.valid) {
        a = valid_edge(a, x);
        ga = gap(s, a, y, phi);
        a_end = true;
      }
      if (!gb.valid) {
        b = valid_edge(b, x);
        gb = gap(s, b, y, phi);
        b_end = true;
      }
      if (!ga.valid || !gb.valid) {
        cd.G = kInf;
        return;
      }
      if (ga.GY < 0 && gb.GY > 0) {
        x = std::clamp(x, a, b);
        for (int it = 0; it < 80; ++it) {
          const Gap g = gap(s, x, y, phi);
          if (!g.valid) {
            x = 0.5 * (a + b);
            continue;
          }
          if (g.GY > 0) b = x;
          else a = x;
          double xn = (g.GYY > 0) ? x - g.GY / g.GYY : 0.5 * (a + b);
          if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
          const bool done = std::abs(xn - x) < 1e-13 || b - a < 1e-13;
          x = xn;
          if (done) break;
        }
        const Gap g = gap(s, x, y, phi);
        cd.Y = x;
        cd.G = g.valid ? g.G : kInf;
        return;
      }
      // Monotone over the bracket (or a maximum inside): the minimum is at an end.
      const bool at_a = ga.G <= gb.G;
      if ((at_a && a_end) || (!at_a && b_end)) {
        cd.Y = at_a ? a : b;
        cd.G = at_a ? ga.G : gb.G;
        cd.end = true;
        return;
      }
      const double w = 2 * (hi - lo) + 1e-5;
      x = at_a ? a : b;
      lo = std::max(t_.wheel_Y_min(s), at_a ? a - w : a);
      hi = std::min(t_.wheel_Y_max(s), at_a ? b : b + w);
    }
    cd.G = kInf;
  }

  /// Local refinement of a known candidate after a change of pose (branch following).
  void follow(Side s, Cand& cd, double y, double phi) const {
    const double w = 1e-3;
    refine(s, cd, y, phi, cd.Y - w, cd.Y + w);
  }

  /// Solves min G_L(phi) = min G_R(phi) for the roll. F(phi) = d_L - d_R is continuous and increasing (raising the
  /// left wheel opens its gap and closes the right one), so Newton steps are safeguarded by a bracket once one is
  /// found (bisection otherwise). With `reselect`, each evaluation takes the lowest candidate per wheel (the active
  /// contact may switch during the iteration); a wheel whose candidates are all lost is rescanned.
  bool newton_phi(double y, double& phi, std::array<std::vector<Cand>, 2>& cands, bool reselect,
                  bool scan_each = false) {
    double lo = -kInf, hi = kInf, Flo = 0, Fhi = 0;
    for (int it = 0; it < 80; ++it) {
      std::array<Gap, 2> g;
      for (Side s : kSides) {
        auto& cs = cands[index(s)];
        for (auto& cd : cs) follow(s, cd, y, phi);
        if (scan_each) {
          scan(s, y, phi, fresh_, &cs);
          for (const auto& f : fresh_) {
            bool known = false;
            for (const auto& e : cs)
              if (std::abs(e.Y - f.Y) < 1e-6) known = true;
            if (!known) cs.push_back(f);
          }
          std::sort(cs.begin(), cs.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
          if (cs.size() > 6) cs.resize(6);
        }
        if (reselect) {
          std::sort(cs.begin(), cs.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
          if (cs.empty() || !std::isfinite(cs[0].G)) {
            scan(s, y, phi, fresh_);
            cs = fresh_;
          }
        }
        if (cs.empty() || !std::isfinite(cs[0].G)) return false;
        g[index(s)] = gap(s, cs[0].Y, y, phi);
        if (!g[index(s)].valid) return false;
      }
      const double F = g[0].G - g[1].G, dF = g[0].Gphi - g[1].Gphi;
      if (std::abs(F) < 1e-14) return true;
      if (F < 0) {
        lo = phi;
        Flo = F;
      } else {
        hi = phi;
        Fhi = F;
      }
      double next = dF > 1e-9 ? phi - F / dF : kNaN;
      const bool bracketed = std::isfinite(lo) && std::isfinite(hi);
      if (bracketed) {
        if (!(next > lo && next < hi)) {
          // Secant on the bracket (regula falsi with bisection safeguard).
          next = lo - Flo * (hi - lo) / (Fhi - Flo);
          if (!(next > lo && next < hi) || it % 4 == 3) next = 0.5 * (lo + hi);
        }
        if (hi - lo < 1e-15) return std::abs(F) < 1e-10;
      } else {
        if (!std::isfinite(next)) next = phi + (F < 0 ? 0.01 : -0.01);
        next = std::clamp(next, phi - 0.02, phi + 0.02);
      }
      if (std::abs(next - phi) < 1e-16) return std::abs(F) < 1e-10;
      phi = next;
    }
    return false;
  }

  /// Scans both wheels at (y, phi) and merges new minima into the candidate lists. Returns true if a new
  /// candidate is lower than the current best of its wheel.
  bool scan_merge(double y, double phi, std::array<std::vector<Cand>, 2>& cands) {
    bool lower = false;
    for (Side s : kSides) {
      auto& cs = cands[index(s)];
      scan(s, y, phi, fresh_, &cs);
      const double best = cs.empty() ? kInf : cs[0].G;
      for (const auto& f : fresh_) {
        bool known = false;
        for (const auto& e : cs)
          if (std::abs(e.Y - f.Y) < 1e-6) known = true;
        if (!known) {
          cs.push_back(f);
          if (f.G < best - 1e-12) lower = true;
        }
      }
      std::sort(cs.begin(), cs.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
      if (cs.size() > 6) cs.resize(6);
      if (cs.empty())
        throw InputError(fmt::format("at y = {} mm the {} wheel ('{}') and the {} rail ('{}') do not overlap "
                                     "laterally: the profiles never touch (check the gauge, the flange-back spacing "
                                     "and the profile orientation)",
                                     format_value(y * 1e3), to_string(s), t_.input().wheel[index(s)].name(),
                                     to_string(s), t_.input().rail[index(s)].name()));
    }
    return lower;
  }

  /// Global solution at y (psi = 0). With `prev` (a solution at a nearby y) its contacts seed the candidate lists
  /// and one verification scan at the converged roll guarantees the global minimum; otherwise the search starts
  /// with a scan.
  Solution solve_global(double y, double phi_guess, const Solution* prev = nullptr) {
    Solution sol;
    sol.y = y;
    double phi = phi_guess;
    std::array<std::vector<Cand>, 2> cands;
    if (prev && prev->ok) {
      for (Side s : kSides) {
        const int i = index(s);
        Cand c = prev->active[i];
        c.Y += prev->Y1[i] * (y - prev->y);
        cands[i].push_back(c);
        if (prev->second[i]) cands[i].push_back(*prev->second[i]);
      }
    } else {
      scan_merge(y, phi, cands);
    }
    // Continuation: follow the known contacts, then verify with one scan; from scratch (or when the verification
    // finds a lower minimum) rescan at every roll iterate, which makes the roll equation continuous.
    bool converged = false;
    bool scan_each = !(prev && prev->ok);
    for (int outer = 0; outer < 4; ++outer) {
      if (!newton_phi(y, phi, cands, true, scan_each)) {
        if (!scan_each) {
          scan_each = true;
          phi = phi_guess;
          continue;
        }
        if (phi_guess != 0 && outer < 2) {
          phi = 0;
          continue;
        }
        return sol;
      }
      if (!scan_merge(y, phi, cands)) {
        converged = true;
        break;
      }
      scan_each = true;
    }
    if (!converged) return sol;
    for (Side s : kSides)
      for (auto& cd : cands[index(s)]) follow(s, cd, y, phi);
    for (auto& cs : cands) std::sort(cs.begin(), cs.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
    sol.phi = phi;
    for (Side s : kSides) {
      const auto& cs = cands[index(s)];
      sol.active[index(s)] = cs[0];
      // Second candidate: the lowest one separated from the active contact.
      for (std::size_t k = 1; k < cs.size(); ++k) {
        if (std::abs(cs[k].Y - cs[0].Y) > o_.jump_separation && cs[k].G - cs[0].G <= o_.secondary_window) {
          sol.second[index(s)] = cs[k];
          break;
        }
      }
    }
    sol.h = -sol.active[0].G;
    finish(sol);
    return sol;
  }

  /// Branch-following solution at y from the contacts of `from`.
  Solution solve_follow(const Solution& from, double y) {
    Solution sol;
    sol.y = y;
    double phi = from.phi + from.phi1 * (y - from.y);
    std::array<std::vector<Cand>, 2> cands;
    for (Side s : kSides) {
      Cand c = from.active[index(s)];
      c.Y += from.Y1[index(s)] * (y - from.y);
      cands[index(s)] = {c};
    }
    if (!newton_phi(y, phi, cands, false)) return sol;
    sol.phi = phi;
    for (Side s : kSides) sol.active[index(s)] = cands[index(s)][0];
    for (Side s : kSides)
      if (from.second[index(s)]) {
        Cand c = *from.second[index(s)];
        follow(s, c, y, phi);
        if (std::isfinite(c.G)) sol.second[index(s)] = c;
      }
    sol.h = -sol.active[0].G;
    finish(sol);
    return sol;
  }

  /// Fills gaps, derivatives along y and the second-candidate gaps (relative to h).
  void finish(Solution& sol) const {
    for (Side s : kSides) {
      const int i = index(s);
      sol.gap[i] = gap(s, sol.active[i].Y, sol.y, sol.phi);
      if (sol.second[i]) {
        sol.second_gap[i] = gap(s, sol.second[i]->Y, sol.y, sol.phi);
        sol.second[i]->G = sol.second_gap[i].G + sol.h;  // gap with the wheelset at its height
      }
    }
    const Gap& L = sol.gap[0];
    const Gap& R = sol.gap[1];
    if (!L.valid || !R.valid) return;
    // [1 GphiL; 1 GphiR][h'; phi'] = [-GyL; -GyR]
    const double det = R.Gphi - L.Gphi;
    if (std::abs(det) < 1e-12) return;
    sol.phi1 = (-R.Gy + L.Gy) / det;
    sol.h1 = -L.Gy - L.Gphi * sol.phi1;
    std::array<double, 2> Q{};
    for (Side s : kSides) {
      const Gap& g = sol.gap[index(s)];
      const double mix = g.GYy + g.GYphi * sol.phi1;
      double q = g.Gyy + 2 * g.Gyphi * sol.phi1 + g.Gphiphi * sol.phi1 * sol.phi1;
      if (!sol.active[index(s)].end && g.GYY > 0) {
        q -= mix * mix / g.GYY;
        sol.Y1[index(s)] = -mix / g.GYY;
      } else {
        sol.Y1[index(s)] = 0;
      }
      Q[index(s)] = q;
    }
    sol.phi2 = (-Q[1] + Q[0]) / det;
    sol.h2 = -Q[0] - L.Gphi * sol.phi2;
    sol.ok = true;
  }

  // ---- yawed wheelset (exact 3-D), branch following ----------------------------------------------------------

  struct Gap3 {
    bool valid = false;
    double G = kInf, GY = 0, Gt = 0, GYY = 0, GYt = 0, Gtt = 0, Gphi = 0, rho = 0;
  };

  Gap3 gap3(Side s, double Y, double th, double y, double phi, double psi) const {
    Gap3 g;
    const int i = index(s);
    if (Y < t_.wheel_Y_min(s) || Y > t_.wheel_Y_max(s)) return g;
    const Trig roll = cos_sin(phi);
    const double cf = roll.c, sf = roll.s;
    const Trig yaw = cos_sin_psi(psi);
    const double cp = yaw.c, sp = yaw.s;
    const double ct = std::cos(th), st = std::sin(th);
    const WheelEval w = t_.wheel(s, Y, wh_[i]);
    const double A = st * sp + ct * sf * cp, At = ct * sp - st * sf * cp;
    const double py = y + Y * cf * cp + w.rho * A;
    if (!t_.rail_contains(s, py)) return g;
    const double pz = Y * sf - w.rho * ct * cf;
    const RailEval r = t_.rail(s, py, rh_[i]);
    const double pyY = cf * cp + w.d1 * A, pyt = w.rho * At, pyYY = w.d2 * A, pyYt = w.d1 * At, pytt = -w.rho * A;
    const double pzY = sf - w.d1 * ct * cf, pzt = w.rho * st * cf, pzYY = -w.d2 * ct * cf, pzYt = w.d1 * st * cf,
                 pztt = w.rho * ct * cf;
    const double pyphi = -Y * sf * cp + w.rho * ct * cf * cp, pzphi = Y * cf + w.rho * ct * sf;
    g.valid = true;
    g.rho = w.rho;
    g.G = pz - r.eta;
    g.GY = pzY - r.d1 * pyY;
    g.Gt = pzt - r.d1 * pyt;
    g.GYY = pzYY - r.d2 * pyY * pyY - r.d1 * pyYY;
    g.GYt = pzYt - r.d2 * pyY * pyt - r.d1 * pyYt;
    g.Gtt = pztt - r.d2 * pyt * pyt - r.d1 * pytt;
    g.Gphi = pzphi - r.d1 * pyphi;
    return g;
  }

  /// Local 2-D Newton minimisation over (Y, theta), with backtracking so that a step never leaves the rail or
  /// increases the gap (a knife edge makes the Hessian very ill-conditioned).
  bool min3(Side s, double& Y, double& th, double y, double phi, double psi, Gap3& out, double u_target) const {
    // Start on the rail: move Y so that the wheel point lies over the previous contact position u_target.
    {
      const int i = index(s);
      const Trig roll = cos_sin(phi);
      const double cf = roll.c, sf = roll.s;
      const Trig yaw = cos_sin_psi(psi);
      const double cp = yaw.c, sp = yaw.s;
      for (int k = 0; k < 4; ++k) {
        const WheelEval w = t_.wheel(s, Y, wh_[i]);
        const double A = std::sin(th) * sp + std::cos(th) * sf * cp;
        const double py = y + Y * cf * cp + w.rho * A, pyY = cf * cp + w.d1 * A;
        if (pyY <= 0) break;
        Y -= (py - u_target) / pyY;
      }
    }
    Gap3 g = gap3(s, Y, th, y, phi, psi);
    if (!g.valid) return false;
    for (int it = 0; it < 80; ++it) {
      const double det = g.GYY * g.Gtt - g.GYt * g.GYt;
      double dY, dt;
      if (g.GYY > 0 && g.Gtt > 0 && det > 1e-12 * g.GYY * g.Gtt) {
        dY = -(g.Gtt * g.GY - g.GYt * g.Gt) / det;
        dt = -(g.GYY * g.Gt - g.GYt * g.GY) / det;
      } else {
        dY = g.GYY > 0 ? -g.GY / g.GYY : -std::copysign(1e-5, g.GY);
        dt = g.Gtt > 0 ? -g.Gt / g.Gtt : 0;
      }
      dY = std::clamp(dY, -2e-3, 2e-3);
      dt = std::clamp(dt, -0.05, 0.05);
      double lam = 1;
      Gap3 gn;
      for (int k = 0; k < 40; ++k, lam *= 0.5) {
        gn = gap3(s, Y + lam * dY, th + lam * dt, y, phi, psi);
        if (gn.valid && gn.G <= g.G + 1e-16) break;
      }
      if (!gn.valid) break;
      Y += lam * dY;
      th += lam * dt;
      g = gn;
      if (std::abs(lam * dY) < 1e-14 && std::abs(lam * dt) < 1e-13) break;
    }
    out = g;
    return g.valid;
  }

  /// Yawed pose following the branch of `base` (psi = 0 solution at the same y), starting from `near` (the pose at
  /// a smaller yaw psi_near, extrapolated: phi and Y are even in psi, theta odd) where given.
  YawedState solve_yawed(const Solution& base, double psi, const YawedState* near = nullptr,
                         double psi_near = 0) const {
    YawedState st;
    double phi = base.phi;
    std::array<double, 2> Y{base.active[0].Y, base.active[1].Y}, th{};
    for (Side s : kSides) {
      const Gap& g = base.gap[index(s)];
      // First-order lead: tan(theta) ~ eta' psi (the rail slope at the contact).
      th[index(s)] = std::atan(g.r.d1 * std::sin(psi));
    }
    if (near && near->converged) {
      const double q = psi / psi_near, q2 = q * q;
      phi += q2 * (near->phi - base.phi);
      for (int i = 0; i < 2; ++i) {
        Y[i] += q2 * (near->Y[i] - Y[i]);
        th[i] = q * near->theta[i];
      }
    }
    std::array<Gap3, 2> g3;
    for (int it = 0; it < 40; ++it) {
      for (Side s : kSides)
        if (!min3(s, Y[index(s)], th[index(s)], base.y, phi, psi, g3[index(s)], base.gap[index(s)].Py)) return st;
      const double F = g3[0].G - g3[1].G, dF = g3[0].Gphi - g3[1].Gphi;
      if (std::abs(F) < 1e-14) {
        st.converged = true;
        break;
      }
      if (!(std::abs(dF) > 1e-9)) return st;
      const double d = std::clamp(-F / dF, -0.02, 0.02);
      phi += d;
      if (std::abs(d) < 1e-15) {
        st.converged = true;
        break;
      }
    }
    if (!st.converged) return st;
    for (Side s : kSides)
      if (!min3(s, Y[index(s)], th[index(s)], base.y, phi, psi, g3[index(s)], base.gap[index(s)].Py)) {
        st.converged = false;
        return st;
      }
    st.phi = phi;
    st.z = -g3[0].G - t_.r0_mean();
    st.theta = th;
    st.r = {g3[0].rho, g3[1].rho};
    st.Y = Y;
    return st;
  }

  /// z_psipsi, phi_psipsi and r_psipsi of both contacts at the solution (Richardson on steps h, 2h); NaN if the
  /// yawed solve fails.
  struct YawTerms {
    double z2 = kNaN, phi2 = kNaN;
    std::array<double, 2> r2{kNaN, kNaN};
  };
  YawTerms yaw_terms(const Solution& base) const {
    YawTerms out;
    const double hs = o_.yaw_step;
    const YawedState a = solve_yawed(base, hs), b = solve_yawed(base, 2 * hs, &a, hs);
    if (!a.converged || !b.converged) return out;
    auto rich = [&](double v0, double v1, double v2) { return (16 * (v1 - v0) - (v2 - v0)) / (6 * hs * hs); };
    out.z2 = rich(base.h - t_.r0_mean(), a.z, b.z);
    out.phi2 = rich(base.phi, a.phi, b.phi);
    for (int i = 0; i < 2; ++i) out.r2[i] = rich(base.gap[i].w.rho, a.r[i], b.r[i]);
    return out;
  }

  // ---- conversion to the table's records -----------------------------------------------------------------------

  ContactPoint contact_point(Side s, const Gap& g, double Y, double Y1, double phi1) const {
    ContactPoint c;
    const double sg = side_sign(s);
    c.r = g.w.rho;
    c.delta = std::atan(-sg * g.w.d1);
    c.a = sg * Y;
    c.dr_dy = g.w.d1 * Y1;
    c.ddelta_dy = -sg * g.w.d2 / (1 + g.w.d1 * g.w.d1) * Y1;
    c.da_dy = sg * Y1;
    c.y_rail = g.Py;
    c.rail_local = t_.rail_local(s, g.Py);
    c.wheel_local = t_.wheel_t(s, Y);
    c.k_wheel = -g.w.d2 / std::pow(1 + g.w.d1 * g.w.d1, 1.5);
    c.k_rail = -g.r.d2 / std::pow(1 + g.r.d1 * g.r.d1, 1.5);
    c.A = std::cos(c.delta) / (2 * c.r);
    c.B = 0.5 * (c.k_wheel + c.k_rail);
    c.zone = c.delta >= o_.flange_angle_threshold ? Zone::flange : Zone::tread;
    (void)phi1;
    return c;
  }

  TablePoint record(const Solution& sol) const {
    TablePoint p;
    p.y = sol.y;
    const double r0 = t_.r0_mean();
    p.z = {sol.h - r0, sol.h1, sol.h2};
    p.phi = {sol.phi, sol.phi1, sol.phi2};
    YawTerms yt;
    if (o_.yaw_terms) {
      yt = yaw_terms(sol);
      p.z_psipsi = yt.z2;
      p.phi_psipsi = yt.phi2;
    }
    for (Side s : kSides) {
      const int i = index(s);
      auto& wc = p.wheel[i];
      wc.count = 1;
      wc.contact[0] = contact_point(s, sol.gap[i], sol.active[i].Y, sol.Y1[i], sol.phi1);
      wc.contact[0].gap = 0;
      wc.contact[0].r_psipsi = o_.yaw_terms ? yt.r2[i] : 0.0;
      if (sol.second[i] && sol.second_gap[i].valid) {
        wc.count = 2;
        wc.contact[1] = contact_point(s, sol.second_gap[i], sol.second[i]->Y, 0.0, sol.phi1);
        wc.contact[1].gap = std::max(0.0, sol.second[i]->G);
        wc.contact[1].dr_dy = wc.contact[1].ddelta_dy = wc.contact[1].da_dy = kNaN;
      }
    }
    return p;
  }

  // ---- one wheel on one rail at zero roll (side tables) ----------------------------------------------------------

  struct SideSol {
    double u = 0, h = 0, h1 = 0, h2 = 0, Y1 = 0;
    Cand active;
    std::optional<Cand> second;
    Gap gap, second_gap;
    bool ok = false;
  };

  SideSol solve_side(Side s, double u, const SideSol* prev) {
    SideSol sol;
    sol.u = u;
    std::vector<Cand> cs;
    if (prev && prev->ok) {
      Cand c = prev->active;
      c.Y += prev->Y1 * (u - prev->u);
      cs.push_back(c);
      if (prev->second) cs.push_back(*prev->second);
      for (auto& cd : cs) follow(s, cd, u, 0.0);
    }
    scan(s, u, 0.0, fresh_, &cs);
    for (const auto& f : fresh_) {
      bool known = false;
      for (const auto& e : cs)
        if (std::abs(e.Y - f.Y) < 1e-6) known = true;
      if (!known) cs.push_back(f);
    }
    std::sort(cs.begin(), cs.end(), [](const Cand& p, const Cand& q) { return p.G < q.G; });
    if (cs.empty() || !std::isfinite(cs[0].G)) return sol;
    sol.active = cs[0];
    for (std::size_t k = 1; k < cs.size(); ++k)
      if (std::abs(cs[k].Y - cs[0].Y) > o_.jump_separation && cs[k].G - cs[0].G <= o_.secondary_window) {
        sol.second = cs[k];
        break;
      }
    finish_side(s, sol);
    return sol;
  }

  void finish_side(Side s, SideSol& sol) const {
    sol.gap = gap(s, sol.active.Y, sol.u, 0.0);
    if (!sol.gap.valid) return;
    const Gap& g = sol.gap;
    sol.h = -g.G;
    sol.h1 = -g.Gy;
    double q = g.Gyy;
    if (!sol.active.end && g.GYY > 0) {
      q -= g.GYy * g.GYy / g.GYY;
      sol.Y1 = -g.GYy / g.GYY;
    }
    sol.h2 = -q;
    if (sol.second) {
      sol.second_gap = gap(s, sol.second->Y, sol.u, 0.0);
      sol.second->G = sol.second_gap.G + sol.h;
    }
    sol.ok = true;
  }

  bool side_jumped(Side s, const SideSol& from, const SideSol& to) const {
    double d = kInf;
    for (double wt : {1.0, 0.0}) {
      Cand c = from.active;
      c.Y += wt * from.Y1 * (to.u - from.u);
      follow(s, c, to.u, 0.0);
      if (std::isfinite(c.G)) d = std::min(d, std::abs(c.Y - to.active.Y));
    }
    return d > o_.jump_separation;
  }

  SidePoint side_record(Side s, const SideSol& sol) const {
    SidePoint p;
    p.u = sol.u;
    p.h = {sol.h, sol.h1, sol.h2};
    auto& wc = p.contacts;
    wc.count = 1;
    wc.contact[0] = contact_point(s, sol.gap, sol.active.Y, sol.Y1, 0.0);
    if (sol.second && sol.second_gap.valid) {
      wc.count = 2;
      wc.contact[1] = contact_point(s, sol.second_gap, sol.second->Y, 0.0, 0.0);
      wc.contact[1].gap = std::max(0.0, sol.second->G);
    }
    return p;
  }

  const WheelsetTrack& track() const { return t_; }
  const SearchOptions& options() const { return o_; }

 private:
  const WheelsetTrack& t_;
  SearchOptions o_;
  mutable std::array<profile::CurveHint, 2> wh_{}, rh_{};
  struct CachedTrig {
    double angle = kNaN;
    Trig cs{1, 0};
    Trig at(double a) {
      if (a != angle) {
        angle = a;
        cs = {std::cos(a), std::sin(a)};
      }
      return cs;
    }
  };
  mutable CachedTrig trig_phi_, trig_psi_;
  std::vector<double> wy_, wpy_, wpz_, wg_, my_, mg_, sy_, sg_;
  std::vector<std::size_t> cand_;
  std::vector<Cand> fresh_;
};

void check_options(const SearchOptions& o) {
  if (!(o.y_min < 0 && o.y_max > 0))
    throw InputError(fmt::format("the table range must contain y = 0, got [{}, {}] m", format_value(o.y_min),
                                 format_value(o.y_max)));
  if (!(o.step > 0 && o.step <= 1e-3))
    throw InputError(fmt::format("the table step must be in (0, 0.001] m, got {} m", format_value(o.step)));
  require_positive(o.two_point_tolerance, "two-point tolerance", "m");
  require_positive(o.secondary_window, "secondary-contact window", "m");
  require_positive(o.jump_separation, "jump separation", "m");
  require_open_interval(o.flange_angle_threshold, 0, 1.5, "flange angle threshold", "rad");
  if (o.yaw_terms) require_open_interval(o.yaw_step, 0, 0.05, "yaw difference step", "rad");
}

/// Did the active contact of the flanging wheel pass the flange crown?
bool past_crown(const WheelsetTrack& t, Side s, double Y) {
  const double c = t.flange_crown_Y(s);
  // The flange is on the inner side: smaller |Y|.
  return side_sign(s) * (Y - c) < 0;
}

struct Walk {
  std::vector<std::vector<TablePoint>> branches;  // in walking order (|y| increasing)
  std::vector<std::pair<Side, double>> jumps;
  double climb_y = kNaN;
  Side climb_side = Side::left;
  std::string end_reason;
};

// The wheel whose contact jumped from `from` to `to` (-1: none). A jump: the previous contact, followed to the new
// pose, is no longer the active one (it is another local minimum more than jump_separation away). A contact that
// merely moves fast (conformal profiles) is followed into the same minimum and is not a jump.
int jumped_wheel(Searcher& S, const Solution& from, const Solution& to) {
  const SearchOptions& o = S.options();
  int wheel = -1;
  for (Side s : kSides) {
    const int i = index(s);
    // Cheap test first: the new contact is where the previous one was predicted to move.
    if (std::abs(to.active[i].Y - from.active[i].Y - from.Y1[i] * (to.y - from.y)) < 0.5 * o.jump_separation)
      continue;
    double d = kInf;
    for (double wt : {1.0, 0.0}) {  // from the predicted and from the old position
      Cand c = from.active[i];
      c.Y += wt * from.Y1[i] * (to.y - from.y);
      S.follow(s, c, to.y, to.phi);
      if (std::isfinite(c.G)) d = std::min(d, std::abs(c.Y - to.active[i].Y));
    }
    if (d > o.jump_separation) wheel = i;
  }
  return wheel;
}

// The two limits of a jump between prev and sol (bisection on "follows the previous branch"), both at the jump's
// y; ok = false in either when the jump cannot be resolved.
struct Jump {
  Solution left, right;  // the limits on the branch before and after
  double y = 0;
};
Jump locate_jump(Searcher& S, const Solution& prev, const Solution& sol) {
  double a = prev.y, b = sol.y;
  Solution sa = prev, sb = sol;
  for (int it = 0; it < 60 && std::abs(b - a) > 1e-11; ++it) {
    const double m = 0.5 * (a + b);
    const Solution sm = S.solve_global(m, sa.phi + sa.phi1 * (m - sa.y), &sa);
    if (!sm.ok) break;
    if (jumped_wheel(S, sa, sm) < 0) {
      a = m;
      sa = sm;
    } else {
      b = m;
      sb = sm;
    }
  }
  const double ys = 0.5 * (a + b);
  // The bracketing global solutions (|b - a| <= 1e-11 m, so their poses agree to that times the slope) put at ys;
  // if the bisection stopped early, follow them to ys.
  if (std::abs(b - a) <= 1e-10) {
    sa.y = sb.y = ys;
    S.finish(sa);
    S.finish(sb);
    return {sa, sb, ys};
  }
  return {S.solve_follow(sa, ys), S.solve_follow(sb, ys), ys};
}

// Where the flanging wheel's contact passes its flange crown, between prev (before) and y (past): bisection.
// ok = false when the contact there cannot be followed; then prev's side of the bracket is the answer.
Solution locate_climb(Searcher& S, const Solution& prev, double y, Side flange_side) {
  double a = prev.y, b = y;
  Solution sa = prev;
  for (int it = 0; it < 60 && std::abs(b - a) > 1e-11; ++it) {
    const double m = 0.5 * (a + b);
    const Solution sm = S.solve_follow(sa, m);
    if (!sm.ok || past_crown(S.track(), flange_side, sm.active[index(flange_side)].Y)) {
      b = m;
      continue;
    }
    a = m;
    sa = sm;
  }
  Solution sc = S.solve_follow(sa, 0.5 * (a + b));
  if (!sc.ok) sc.y = sa.y;
  return sc;
}

// Walks the table from `start` in direction dir (+1 left, -1 right) to y_end in steps of the option's step,
// splitting branches at contact jumps and stopping at a climb limit, a profile end or a failed search.
Walk walk(Searcher& S, const Solution& start, int dir, double y_end) {
  const SearchOptions& o = S.options();
  Walk w;
  w.branches.emplace_back();
  w.branches.back().push_back(S.record(start));
  // A point closer than min_gap to the branch's last one would make an interval that short: the Hermite second
  // derivatives there, and the spline of the yaw terms around it, are round-off over its length squared. A jump
  // found just past a grid point (the jump end) replaces that grid point; a grid point just past a branch's
  // first point (a jump start) is left out.
  const double min_gap = 1e-3 * o.step;
  auto push = [&](const Solution& s, bool jump_end) {
    std::vector<TablePoint>& b = w.branches.back();
    if (std::abs(s.y - b.back().y) < min_gap) {
      if (!jump_end) return;
      if (b.size() > 1) b.pop_back();
    }
    b.push_back(S.record(s));
  };
  Solution prev = start;
  const Side flange_side = dir > 0 ? Side::left : Side::right;
  int jumps_here = 0;
  for (long k = 1;; ++k) {
    double y = dir * static_cast<double>(k) * o.step;
    const bool last = dir * (y - y_end) >= -1e-15;
    if (last) y = y_end;
    Solution sol = S.solve_global(y, prev.phi + prev.phi1 * (y - prev.y), &prev);
    if (!sol.ok) {
      w.end_reason = fmt::format("the contact search failed at y = {} mm", format_value(y * 1e3));
      break;
    }
    // Contact at a profile end: stop before it.
    if (sol.active[0].end || sol.active[1].end) {
      w.end_reason = fmt::format("a contact reaches the end of a profile at y = {} mm", format_value(y * 1e3));
      break;
    }
    if (jumped_wheel(S, prev, sol) >= 0 && jumps_here < 50) {
      ++jumps_here;
      auto [left, right, ys] = locate_jump(S, prev, sol);
      if (!left.ok || !right.ok) {
        w.end_reason = fmt::format("a contact jump near y = {} mm could not be resolved", format_value(ys * 1e3));
        break;
      }
      // Both contacts of the jumping wheel at the two-point position. None: not a jump after all (a fast but
      // continuous move that the step could not follow), and the branch goes on.
      bool real = false;
      for (Side s : kSides) {
        const int i = index(s);
        if (std::abs(left.active[i].Y - right.active[i].Y) > o.jump_separation) {
          real = true;
          left.second[i] = right.active[i];
          right.second[i] = left.active[i];
          S.finish(left);
          S.finish(right);
          w.jumps.emplace_back(s, ys);
        }
      }
      if (real) {
        push(left, true);
        w.branches.emplace_back();
        w.branches.back().push_back(S.record(right));
        prev = right;
        --k;  // the grid point y is still to come, on the new branch
        continue;
      }
    } else if (o.stop_at_climb_limit && past_crown(S.track(), flange_side, sol.active[index(flange_side)].Y)) {
      const Solution sc = locate_climb(S, prev, y, flange_side);
      if (sc.ok) push(sc, true);
      w.climb_y = sc.y;
      w.climb_side = flange_side;
      w.end_reason = fmt::format("climb limit: the {} contact reaches the flange crown", to_string(flange_side));
      break;
    }
    push(sol, false);
    prev = sol;
    if (last) {
      w.end_reason = "end of the requested range";
      break;
    }
  }
  return w;
}

}  // namespace

ContactState solve_contact(const WheelsetTrack& track, double y, const SearchOptions& options) {
  Searcher S(track, options);
  const Solution s = S.solve_global(y, 0.0);
  if (!s.ok) throw InputError(fmt::format("no contact solution at y = {} m", format_value(y)));
  const TablePoint p = S.record(s);
  ContactState st;
  st.y = y;
  st.z = p.z.f;
  st.phi = p.phi.f;
  st.wheel = p.wheel;
  return st;
}

YawedState solve_yawed(const WheelsetTrack& track, double y, double psi, const SearchOptions& options) {
  Searcher S(track, options);
  const Solution s = S.solve_global(y, 0.0);
  if (!s.ok) return {};
  return S.solve_yawed(s, psi);
}

ContactTable build_contact_table(const WheelsetTrack& track, const SearchOptions& options) {
  check_options(options);
  Searcher S(track, options);
  const Solution start = S.solve_global(0.0, 0.0);
  if (!start.ok) throw InputError("no rigid contact solution for the centred wheelset (y = 0)");
  // Impossible set-ups.
  {
    const TablePoint p = S.record(start);
    const auto& L = p.wheel[0].contact[0];
    const auto& R = p.wheel[1].contact[0];
    if (L.zone == Zone::flange && R.zone == Zone::flange)
      throw InputError(fmt::format(
          "the gauge is too narrow for this wheelset: at y = 0 both wheels touch on the flange (contact angles {:.3g} "
          "and {:.3g} deg); increase the gauge or reduce the flange-back spacing ({})",
          L.delta * 180 / std::numbers::pi, R.delta * 180 / std::numbers::pi, track.describe()));
    const double dz = start.h - track.r0_mean();
    if (dz > 0.01 && (L.delta < 0.35 || R.delta < 0.35) &&
        (std::abs(L.wheel_local - track.input().wheel[0].flange_back()) < 0.04 ||
         std::abs(R.wheel_local - track.input().wheel[1].flange_back()) < 0.04))
      throw InputError(fmt::format(
          "the gauge is too narrow for this wheelset: centred, it rides {} mm high on its flanges (contact {} mm and "
          "{} mm from the taping lines); increase the gauge or reduce the flange-back spacing ({})",
          format_value(dz * 1e3), format_value(L.wheel_local * 1e3), format_value(R.wheel_local * 1e3),
          track.describe()));
    if (std::abs(dz) > 0.02)
      throw InputError(fmt::format("the centred wheelset sits {} mm from its nominal height: the profiles are "
                                   "misplaced (check the taping line, the rail placement and z directions)",
                                   format_value(dz * 1e3)));
  }
  const Walk up = walk(S, start, +1, options.y_max);
  const Walk down = walk(S, start, -1, options.y_min);
  // Assemble in increasing y: down branches reversed, then up.
  std::vector<std::vector<TablePoint>> br;
  for (auto it = down.branches.rbegin(); it != down.branches.rend(); ++it) {
    std::vector<TablePoint> b(it->rbegin(), it->rend());
    br.push_back(std::move(b));
  }
  // Merge the branch containing y = 0 (last of down, first of up).
  {
    auto& mid = br.back();
    const auto& first_up = up.branches.front();
    mid.insert(mid.end(), first_up.begin() + 1, first_up.end());
    for (std::size_t k = 1; k < up.branches.size(); ++k) br.push_back(up.branches[k]);
  }
  // Drop degenerate branches (a single point, e.g. two jumps within one step).
  std::vector<std::vector<TablePoint>> clean;
  for (auto& b : br)
    if (b.size() >= 2) clean.push_back(std::move(b));
  if (clean.empty()) throw InputError("the contact table is empty");

  TableEvents ev;
  ev.end_reason_max = up.end_reason;
  ev.end_reason_min = down.end_reason;
  for (const auto& [s, y] : up.jumps) ev.side[index(s)].jump_y.push_back(y);
  for (const auto& [s, y] : down.jumps) ev.side[index(s)].jump_y.push_back(y);
  for (auto& se : ev.side) std::sort(se.jump_y.begin(), se.jump_y.end());
  if (std::isfinite(up.climb_y)) ev.side[index(up.climb_side)].climb_limit_y = up.climb_y;
  if (std::isfinite(down.climb_y)) ev.side[index(down.climb_side)].climb_limit_y = down.climb_y;

  // Flange onset and maximum contact angle per side, from the table points (walking outwards from y = 0).
  for (Side s : kSides) {
    const int i = index(s);
    const int dir = s == Side::left ? 1 : -1;
    std::vector<const TablePoint*> pts;
    for (const auto& b : clean)
      for (const auto& p : b)
        if (dir * p.y >= 0) pts.push_back(&p);
    std::sort(pts.begin(), pts.end(), [&](const TablePoint* a, const TablePoint* b) { return dir * a->y < dir * b->y; });
    double best = -kInf;
    for (const auto* p : pts) best = std::max(best, p->wheel[i].contact[0].delta);
    if (!pts.empty()) {
      ev.side[i].max_contact_angle = best;
      for (const auto* p : pts)
        if (p->wheel[i].contact[0].delta >= best - 1e-4) {
          ev.side[i].max_contact_angle_y = p->y;
          break;
        }
    }
    // Onset: first point with delta >= threshold, refined by bisection within a branch (or the jump position).
    const TablePoint* before = nullptr;
    for (const auto* p : pts) {
      if (p->wheel[i].contact[0].delta >= options.flange_angle_threshold) {
        double onset = p->y;
        if (before) {
          // A jump between `before` and p on this wheel?
          bool jumped = false;
          for (double yj : ev.side[i].jump_y)
            if (dir * yj >= dir * before->y - 1e-12 && dir * yj <= dir * p->y + 1e-12) {
              onset = yj;
              jumped = true;
            }
          if (!jumped) {
            auto delta = [&](double y) {
              const Solution sm = S.solve_global(y, 0.5 * (before->phi.f + p->phi.f));
              return sm.ok ? std::atan(-side_sign(s) * sm.gap[i].w.d1) : kNaN;
            };
            onset = onset_between(delta, before->y, p->y, before->wheel[i].contact[0].delta,
                                  p->wheel[i].contact[0].delta, options.flange_angle_threshold);
          }
        }
        ev.side[i].flange_onset_y = onset;
        break;
      }
      before = p;
    }
  }

  TableInfo info;
  info.two_point_tolerance = options.two_point_tolerance;
  info.flange_angle_threshold = options.flange_angle_threshold;
  info.r0 = track.r0_mean();
  info.has_yaw = options.yaw_terms;
  info.has_curvatures = true;
  info.description = track.describe();
  return ContactTable(std::move(clean), std::move(ev), std::move(info));
}

std::array<double, 2> flange_onset(const WheelsetTrack& track, const SearchOptions& options, double y_limit,
                                   std::array<double, 2> march_from) {
  Searcher S(track, options);
  const double thr = options.flange_angle_threshold, pitch = 0.5e-3;
  std::array<double, 2> out{kNaN, kNaN};
  for (Side s : kSides) {
    const int i = index(s);
    const double dir = side_sign(s);
    // Each solve continues from the previous one (its contacts seed the search, one scan verifies the minimum, a
    // lower one found restarts it from scans).
    Solution last;
    auto solve = [&](double y) {  // at |y| = y on this side
      const Solution sol = S.solve_global(dir * y, last.ok ? last.phi : 0.0, last.ok ? &last : nullptr);
      if (sol.ok) last = sol;
      return sol;
    };
    auto delta = [&](const Solution& sol) { return sol.ok ? std::atan(-dir * sol.gap[i].w.d1) : kNaN; };
    // The other contact's gap above the rail while the first carries the wheel below the threshold angle, minus it
    // once a contact at or above it carries: continuous through a jump to the flange, zero at its two-point
    // position. NaN without a second contact.
    auto separation = [&](const Solution& sol) {
      if (!sol.ok || !sol.second[i]) return kNaN;
      const double g = sol.second[i]->G;  // after finish(): relative to the seated wheelset
      return delta(sol) < thr ? g : -g;
    };
    // Coarse march from `start` to the first step at or above the threshold angle (b; a and sa the step before).
    double a = 0, b = kNaN;
    Solution sa, sb;
    auto march = [&](double start) {
      last = {};
      a = start;
      b = kNaN;
      sa = solve(a);
      if (!(delta(sa) < thr)) return;
      for (double y = a + pitch; y <= y_limit + 1e-12; y += pitch) {
        const Solution sol = solve(y);
        if (!sol.ok) return;
        if (delta(sol) >= thr) {
          b = y;
          sb = sol;
          return;
        }
        a = y;
        sa = sol;
      }
    };
    // From march_from, and from the centre where the wheel is not below the threshold angle there (on its flange,
    // or past it) or no crossing follows.
    const double from = std::floor(std::max(march_from[i], 0.0) / pitch) * pitch;
    march(from);
    if (std::isnan(b) && from > 0) march(0.0);
    if (std::isnan(b)) {
      if (a == 0 && sa.ok && !(delta(sa) < thr)) out[i] = 0;  // on its flange already when centred
      continue;
    }
    // A jump to the flange: the root of the separation (smooth on either side, where Brent's interpolation
    // converges in a few solves; delta itself jumps there). A jump that lands below the threshold angle leaves the
    // rest of the rise to the search on delta.
    const double ja = separation(sa), jb = separation(sb);
    if (ja > 0 && jb < 0) {
      auto g = [&](double y) {
        const double v = separation(solve(y));
        return std::isnan(v) ? ja : v;  // no second contact: taken as before the jump
      };
      const double x = core::brent(g, a, b, ja, jb, 1e-10, 60).x, past = std::min(x + 1e-10, b);
      const Solution sp = solve(past);
      if (delta(sp) >= thr) {
        out[i] = dir * x;
        continue;
      }
      if (sp.ok) {
        a = past;
        sa = sp;
      }
    }
    out[i] = dir * onset_between([&](double y) { return delta(solve(y)); }, a, b, delta(sa), delta(sb), thr);
  }
  return out;
}

ClearanceResult spacing_for_clearance(const SetupInput& input, double clearance, const SearchOptions& options) {
  require_positive(clearance, "flange clearance", "m");
  ClearanceResult res;
  // g(B) = clearance(B) - target decreases with the spacing B. A spacing for which the centred wheelset already
  // touches on its flanges (or cannot be placed) has clearance 0; one whose onset lies beyond the search limit has
  // at least that limit.
  const double y_limit = std::max(0.03, 3 * clearance);
  // The spacings evaluated with their onsets (the root's are reported). A change of the spacing by dB moves each
  // wheel by dB / 2 against its rail, so the next march starts 1 mm more than that short of the last onset instead
  // of at the centre (the march verifies that the wheel is below the flange angle there, or starts again from the
  // centre).
  std::vector<std::pair<double, std::array<double, 2>>> seen;
  auto onset_error = [&](double spacing, std::array<double, 2>& on) {
    SetupInput in = input;
    in.flange_back_spacing = spacing;
    ++res.evaluations;
    std::array<double, 2> from{0.0, 0.0};
    if (!seen.empty()) {
      const auto& [last_spacing, last_on] = seen.back();
      for (int i = 0; i < 2; ++i)
        if (std::isfinite(last_on[i])) from[i] = std::abs(last_on[i]) - 0.5 * std::abs(spacing - last_spacing) - 1e-3;
    }
    try {
      const WheelsetTrack t(in);
      on = flange_onset(t, options, y_limit, from);
    } catch (const InputError&) {
      on = {0.0, 0.0};
      return -clearance;
    }
    seen.emplace_back(spacing, on);
    const double l = std::isnan(on[0]) ? y_limit : on[0], r = std::isnan(on[1]) ? y_limit : -on[1];
    return 0.5 * (l + r) - clearance;
  };
  // Each wheel moves by half a change of the spacing, so g falls with a slope near -1/2 (the roll that comes with
  // the displacement changes it a little: -0.48 for a cone on knife edges). From the starting spacing a step of
  // 2.5 g (the secant of slope -1/2, a quarter beyond) brackets the root at once unless the slope is far from -1/2;
  // otherwise the step doubles. Then Brent's method, whose interpolation on a near-linear g needs few more
  // evaluations (measured: 6 in all on the paper's set-up, against 9 from a fixed bracket of +-10 mm before).
  std::array<double, 2> on{};
  double a = input.flange_back_spacing, fa = onset_error(a, on);
  if (fa == 0) {
    res.flange_back_spacing = a;
    res.clearance_left = on[0];
    res.clearance_right = -on[1];
    return res;
  }
  double step = std::clamp(2.5 * fa, -0.02, 0.02);
  if (std::abs(step) < 1e-6) step = fa > 0 ? 1e-6 : -1e-6;
  double b = a + step, fb = onset_error(b, on);
  for (int k = 0; k < 8 && (fa > 0) == (fb > 0); ++k) {
    a = b;
    fa = fb;
    step *= 2;
    b = a + step;
    fb = onset_error(b, on);
  }
  if (a > b) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  if ((fa > 0) == (fb > 0))
    throw InputError(fmt::format("no flange-back spacing within {} .. {} mm gives a flange clearance of {} mm",
                                 format_value(a * 1e3), format_value(b * 1e3), format_value(clearance * 1e3)));
  const auto r = core::brent([&](double sp) { return onset_error(sp, on); }, a, b, fa, fb, 1e-9, 60);
  if (!r.converged)
    throw InputError(fmt::format("the search for the flange-back spacing giving {} mm of flange clearance did not "
                                 "converge",
                                 format_value(clearance * 1e3)));
  const auto at_root = std::find_if(seen.begin(), seen.end(), [&](const auto& e) { return e.first == r.x; });
  if (at_root != seen.end()) on = at_root->second;
  else (void)onset_error(r.x, on);
  res.flange_back_spacing = r.x;
  res.clearance_left = on[0];
  res.clearance_right = -on[1];
  return res;
}

SideTable build_side_table(const WheelsetTrack& track, Side side, const SearchOptions& options) {
  check_options(options);
  Searcher S(track, options);
  const auto start = S.solve_side(side, 0.0, nullptr);
  if (!start.ok)
    throw InputError(fmt::format("the {} wheel does not touch its rail at u = 0", to_string(side)));
  const double sg = side_sign(side);
  auto walk_side = [&](int dir, double u_end) {
    std::vector<std::vector<SidePoint>> br(1);
    br.back().push_back(S.side_record(side, start));
    auto prev = start;
    for (long k = 1;; ++k) {
      double u = dir * static_cast<double>(k) * options.step;
      const bool last = dir * (u - u_end) >= -1e-15;
      if (last) u = u_end;
      const auto sol = S.solve_side(side, u, &prev);
      if (!sol.ok || sol.active.end) break;
      if (S.side_jumped(side, prev, sol)) {
        double a = prev.u, b = u;
        auto sa = prev, sb = sol;
        for (int it = 0; it < 60 && std::abs(b - a) > 1e-11; ++it) {
          const double m = 0.5 * (a + b);
          const auto sm = S.solve_side(side, m, nullptr);
          if (!sm.ok) break;
          if (!S.side_jumped(side, sa, sm)) {
            a = m;
            sa = sm;
          } else {
            b = m;
            sb = sm;
          }
        }
        const double us = 0.5 * (a + b);
        sa.u = sb.u = us;
        sa.second = sb.active;
        sb.second = sa.active;
        S.finish_side(side, sa);
        S.finish_side(side, sb);
        if (std::abs(sa.active.Y - sb.active.Y) > options.jump_separation) {
          br.back().push_back(S.side_record(side, sa));
          br.emplace_back();
          br.back().push_back(S.side_record(side, sb));
          prev = sb;
          if (sa.ok && sb.ok) continue;
        }
      }
      if (options.stop_at_climb_limit && dir * sg > 0 && past_crown(track, side, sol.active.Y)) break;
      br.back().push_back(S.side_record(side, sol));
      prev = sol;
      if (last) break;
    }
    return br;
  };
  auto up = walk_side(+1, options.y_max), down = walk_side(-1, options.y_min);
  std::vector<std::vector<SidePoint>> out;
  for (auto it = down.rbegin(); it != down.rend(); ++it) out.emplace_back(it->rbegin(), it->rend());
  out.back().insert(out.back().end(), up.front().begin() + 1, up.front().end());
  for (std::size_t k = 1; k < up.size(); ++k) out.push_back(up[k]);
  std::vector<std::vector<SidePoint>> clean;
  for (auto& b : out)
    if (b.size() >= 2) clean.push_back(std::move(b));
  return SideTable(side, std::move(clean));
}

}  // namespace wheelset::geometry
