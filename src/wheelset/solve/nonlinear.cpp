#include "wheelset/solve/nonlinear.hpp"

#include <fmt/format.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "wheelset/core/error.hpp"

namespace wheelset::solve {

const char* to_string(SolverTermination t) {
  switch (t) {
    case SolverTermination::converged: return "converged";
    case SolverTermination::max_iterations: return "max_iterations";
    case SolverTermination::stalled: return "stalled";
    case SolverTermination::evaluation_failed: return "evaluation_failed";
    case SolverTermination::no_root: return "no_root";
  }
  return "?";
}

namespace {

// What KINSOL's callbacks need: the residual, the differencing steps, the counts, and whether the Jacobian's
// differences failed (KINSOL reports that only as a failed linear-solver set-up).
struct Problem {
  Problem(const Residual& f, const NewtonOptions& o, int size) : F(f), opt(o), n(size) {}
  const Residual& F;
  const NewtonOptions& opt;
  int n = 0;
  int evaluations = 0;
  bool jacobian_failed = false;
  bool sys_valid = false;  // r is F(u) of the last system evaluation (not the Jacobian's)
  Eigen::VectorXd u, r;

  bool eval(const Eigen::VectorXd& at, Eigen::VectorXd& out) {
    ++evaluations;
    return F(at, out) && out.size() == n && out.allFinite();
  }
  static int sys(N_Vector uv, N_Vector fv, void* user) {
    auto& p = *static_cast<Problem*>(user);
    const Eigen::Map<const Eigen::VectorXd> u(N_VGetArrayPointer(uv), p.n);
    if (!(p.sys_valid && p.u == u)) {  // (KINSOL's first call is at the guess, evaluated already)
      p.u = u;
      p.sys_valid = p.eval(p.u, p.r);
      if (!p.sys_valid) return 1;  // recoverable: the line search shortens the step
    }
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(fv), p.n) = p.r;
    return 0;
  }
  static int jac(N_Vector uv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
    auto& p = *static_cast<Problem*>(user);
    const Eigen::Map<const Eigen::VectorXd> u0(N_VGetArrayPointer(uv), p.n);
    Eigen::VectorXd up, um, rp, rm;
    for (int j = 0; j < p.n; ++j) {
      up = um = u0;
      const double h = p.opt.step(j);
      up(j) += h;
      um(j) -= h;
      if (!p.eval(up, rp) || !p.eval(um, rm)) {
        p.jacobian_failed = true;
        return -1;
      }
      for (int i = 0; i < p.n; ++i) SM_ELEMENT_D(J, i, j) = (rp(i) - rm(i)) / (2 * h);
    }
    return 0;
  }
  static void silent(int, const char*, const char*, char*, void*) {}
};

void check(int flag, const char* what);

// KINSOL's objects for systems of n unknowns, made once per thread and size and reused by every solve (KINSol may be
// called again with a new guess; each call starts its counts afresh). Making them per solve (a context, three
// vectors, a matrix, a linear solver, KINSOL's memory with its own dozen vectors) cost 8 % of a critical-speed
// search (~50 equilibria of a few iterations each). A solve inside a residual (nested) gets objects of its own.
struct Kinsol {
  bool busy = false;
  SUNContext ctx = nullptr;
  N_Vector u = nullptr, scale_u = nullptr, scale_f = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  explicit Kinsol(int n) {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    u = N_VNew_Serial(n, ctx);
    scale_u = N_VClone(u);
    scale_f = N_VClone(u);
    N_VConst(1.0, scale_f);  // the tolerance is on F itself
    A = SUNDenseMatrix(n, n, ctx);
    LS = SUNLinSol_Dense(u, A, ctx);
    mem = KINCreate(ctx);
    if (!mem || !A || !LS) throw std::runtime_error("KINSOL: out of memory");
    check(KINInit(mem, &Problem::sys, u), "KINInit");
    check(KINSetErrHandlerFn(mem, &Problem::silent, nullptr), "KINSetErrHandlerFn");
    check(KINSetLinearSolver(mem, LS, A), "KINSetLinearSolver");
    check(KINSetJacFn(mem, &Problem::jac), "KINSetJacFn");
    check(KINSetMaxSetupCalls(mem, 1), "KINSetMaxSetupCalls");  // a fresh Jacobian at every iteration
    // No cap on the Newton step: KINSOL's default, 1000 |u0| in the scaled norm, is one differencing step when
    // u0 = 0 (u is scaled by those steps); the line search alone guards the step, as in a plain damped Newton.
    check(KINSetMaxNewtonStep(mem, 1e300), "KINSetMaxNewtonStep");
  }
  Kinsol(const Kinsol&) = delete;
  Kinsol& operator=(const Kinsol&) = delete;
  ~Kinsol() {
    if (mem) KINFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector v : {u, scale_u, scale_f})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// The objects of one solve: this thread's cached ones for the size, or (nested) new ones; returned when done.
class KinsolLease {
 public:
  explicit KinsolLease(int n) {
    thread_local std::map<int, std::unique_ptr<Kinsol>> cache;
    std::unique_ptr<Kinsol>& cached = cache[n];
    if (!cached) cached = std::make_unique<Kinsol>(n);
    if (cached->busy) own_ = std::make_unique<Kinsol>(n);
    k_ = own_ ? own_.get() : cached.get();
    k_->busy = true;
  }
  ~KinsolLease() { k_->busy = false; }
  KinsolLease(const KinsolLease&) = delete;
  KinsolLease& operator=(const KinsolLease&) = delete;
  Kinsol& operator*() const { return *k_; }

 private:
  std::unique_ptr<Kinsol> own_;
  Kinsol* k_ = nullptr;
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("KINSOL set-up failed in {} ({})", what, flag));
}

}  // namespace

SolverSummary solve_nonlinear(const Residual& F, Eigen::VectorXd& u, const NewtonOptions& options) {
  const int n = static_cast<int>(u.size());
  WHEELSET_ASSERT(n > 0 && options.step.size() == n && (options.step.array() > 0).all());
  require_positive(options.tolerance, "non-linear solver tolerance", "");
  if (options.max_iterations < 1) throw InputError("non-linear solver iteration cap must be >= 1");
  Problem p(F, options, n);
  SolverSummary s;
  auto finish = [&](SolverTermination t, std::string message) {
    s.termination = t;
    s.message = std::move(message);
    s.evaluations = p.evaluations;
    return s;
  };

  // A guess that already solves the system needs no KINSOL call (a continuation's exact guess, a symmetric case).
  p.u = u;
  p.sys_valid = p.eval(u, p.r);
  if (p.sys_valid && p.r.cwiseAbs().maxCoeff() < options.tolerance) {
    s.residual = p.r.cwiseAbs().maxCoeff();
    return finish(SolverTermination::converged, "converged at the initial guess");
  }

  const KinsolLease lease(n);
  Kinsol& k = *lease;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(k.u), n) = u;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(k.scale_u), n) = options.step.cwiseInverse();
  check(KINSetUserData(k.mem, &p), "KINSetUserData");
  check(KINSetFuncNormTol(k.mem, options.tolerance), "KINSetFuncNormTol");
  check(KINSetNumMaxIters(k.mem, options.max_iterations), "KINSetNumMaxIters");

  const int flag = KINSol(k.mem, k.u, KIN_LINESEARCH, k.scale_u, k.scale_f);
  long iterations = 0;
  KINGetNumNonlinSolvIters(k.mem, &iterations);
  s.iterations = static_cast<int>(iterations);
  u = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(k.u), n);
  // The residual at the returned u, by the caller's own measure (KINSOL's step-tolerance stop is not a solution):
  // the last system evaluation's when it was at u (KINSOL's last accepted iterate), else a new one.
  if (!(p.sys_valid && p.u == u)) p.sys_valid = p.eval(u, p.r);
  s.residual = p.sys_valid ? p.r.cwiseAbs().maxCoeff() : std::numeric_limits<double>::quiet_NaN();
  if (s.residual < options.tolerance)
    return finish(SolverTermination::converged, fmt::format("converged in {} iterations", s.iterations));
  if (p.jacobian_failed || flag == KIN_FIRST_SYSFUNC_ERR || flag == KIN_REPTD_SYSFUNC_ERR ||
      flag == KIN_SYSFUNC_FAIL || !std::isfinite(s.residual))
    return finish(SolverTermination::evaluation_failed,
                  p.jacobian_failed ? "the equations cannot be evaluated next to an iterate (for the Jacobian)"
                                    : "the equations cannot be evaluated at an iterate");
  if (flag == KIN_MAXITER_REACHED)
    return finish(SolverTermination::max_iterations,
                  fmt::format("not converged in {} iterations (max |F| = {:.3g})", s.iterations, s.residual));
  return finish(SolverTermination::stalled,
                fmt::format("stalled after {} iterations: no step reduces the residual (max |F| = {:.3g}, KINSOL "
                            "flag {})", s.iterations, s.residual, flag));
}

}  // namespace wheelset::solve
