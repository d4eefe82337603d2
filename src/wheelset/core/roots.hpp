#pragma once
// Scalar root finding: Brent's method (R. P. Brent, "Algorithms for Minimization without Derivatives", 1973,
// ch. 4: bisection + secant + inverse quadratic interpolation, guaranteed convergence on a sign change).
// Not converging is a result, not an exception.

#include <cmath>
#include <limits>

namespace wheelset::core {

struct RootResult {
  double x = std::numeric_limits<double>::quiet_NaN();  ///< the root (best estimate)
  double fx = std::numeric_limits<double>::quiet_NaN();
  int evaluations = 0;
  bool converged = false;  ///< |bracket| <= tol or f(x) == 0
  bool bracketed = false;  ///< f(a), f(b) had opposite signs (otherwise nothing was done)
};

/// Root of f on [a, b] where fa = f(a) and fb = f(b) have opposite signs (or one is zero), known already (they
/// count as evaluations). tol: absolute tolerance on x.
template <class F>
RootResult brent(F&& f, double a, double b, double fa, double fb, double tol, int max_evaluations = 100) {
  RootResult res;
  res.evaluations = 2;
  if (fa == 0) return {a, fa, res.evaluations, true, true};
  if (fb == 0) return {b, fb, res.evaluations, true, true};
  if ((fa > 0) == (fb > 0) || !std::isfinite(fa) || !std::isfinite(fb)) {
    res.x = std::abs(fa) < std::abs(fb) ? a : b;
    res.fx = std::abs(fa) < std::abs(fb) ? fa : fb;
    return res;
  }
  res.bracketed = true;
  double c = a, fc = fa, d = b - a, e = d;
  while (res.evaluations < max_evaluations) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const double tol1 = 2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0) {
      res.x = b;
      res.fx = fb;
      res.converged = true;
      return res;
    }
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2 * xm * s;
        q = 1 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2 * xm * qq * (qq - r) - (b - a) * (r - 1));
        q = (qq - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < std::min(3 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : (xm > 0 ? tol1 : -tol1);
    fb = f(b);
    ++res.evaluations;
  }
  res.x = b;
  res.fx = fb;
  return res;
}

/// Root of f on [a, b] where f(a) and f(b) have opposite signs (or one is zero). tol: absolute tolerance on x.
template <class F>
RootResult brent(F&& f, double a, double b, double tol, int max_evaluations = 100) {
  const double fa = f(a), fb = f(b);
  return brent(f, a, b, fa, fb, tol, max_evaluations);
}

/// Root of a piecewise-smooth scalar function by Newton's method made safe with bisection (the idea of
/// Numerical Recipes' rtsafe): f(x, df) returns f and sets df = f'(x). Every point seen with f < 0 or f > 0
/// narrows a bracket; once there is one, a Newton step that leaves it, or that did not halve |f|, is replaced by
/// bisection; before there is one, a step without a usable derivative expands by doubling from `step`. Converges
/// on any sign change, also across kinks where plain Newton cycles. tol: absolute tolerance on x.
template <class F>
RootResult safeguarded_newton(F&& f, double x0, double step, double tol, int max_evaluations = 100) {
  RootResult res;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;  // points with f < 0 and f > 0
  double x = x0, f_prev = std::numeric_limits<double>::infinity();
  while (res.evaluations < max_evaluations) {
    double df = 0;
    const double fx = f(x, df);
    ++res.evaluations;
    if (!std::isfinite(fx)) return res;
    if (std::abs(fx) < std::abs(res.fx) || std::isnan(res.fx)) {
      res.x = x;
      res.fx = fx;
    }
    if (fx == 0) {
      res.converged = true;
      return res;
    }
    (fx < 0 ? lo : hi) = x;
    const bool bracket = !std::isnan(lo) && !std::isnan(hi);
    res.bracketed = res.bracketed || bracket;
    double xn = x - fx / df;
    const bool newton_ok = std::isfinite(xn) && df != 0;
    if (bracket) {
      const bool inside = newton_ok && (xn - lo) * (xn - hi) < 0;
      if (!inside || std::abs(fx) > 0.5 * std::abs(f_prev)) xn = 0.5 * (lo + hi);
      if (std::abs(hi - lo) <= tol) {
        res.converged = true;
        return res;
      }
    } else if (!newton_ok) {
      xn = x - (fx > 0 ? step : -step);
      step *= 2;
    }
    f_prev = fx;
    if (std::abs(xn - x) <= tol) {  // the last step is taken (res.fx is that of the point before it)
      res.x = xn;
      res.converged = true;
      return res;
    }
    x = xn;
  }
  return res;
}

}  // namespace wheelset::core
