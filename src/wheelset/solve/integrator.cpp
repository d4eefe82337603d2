#include "wheelset/solve/integrator.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "wheelset/core/error.hpp"

namespace wheelset::solve {

namespace {
// Restarts, each with a tenth of the step, after a failed stage evaluation of an explicit method (advance()).
constexpr int kStageRestarts = 8;
// Error-test failures allowed in one step (ARKODE's default: 7, and the step fails at the seventh). A step that
// reaches a guard of a system whose right-hand side jumps there straddles the jump, and only a step short enough
// for the jump to fit the tolerance passes: before the wheelset's contacts were held on their branches
// (docs/model.md §5.7), one strike of the wheel-load case took 8 tries from a step of ~1 ms down to ~1e-10 s.
constexpr int kMaxErrorTestFailures = 30;
// Retries of one step that OdeSystem::retry_step() takes back (an event stepped over), each with a shorter step.
constexpr int kStepRetries = 10;
// The dense output (output samples and the events' root search): cubic Hermite on the states and derivatives at the
// step's ends, which needs no evaluation of the right-hand side. ARKODE's default for these methods, degree 4,
// evaluates it once more per step with output and, on the paper's 30 m/s run, put samples of long steps off by
// 15 um in y and 881 N in N (docs/model.md §5.7, "Dense output": against a tight reference; 0.66 um with degree 3).
constexpr int kInterpolantDegree = 3;
}  // namespace

Method method_from_name(std::string_view name) {
  if (name == "rkf45") return Method::fehlberg45;
  if (name == "dormand-prince") return Method::dormand_prince;
  if (name == "cash-karp") return Method::cash_karp;
  if (name == "verner") return Method::verner;
  if (name == "sdirk") return Method::sdirk;
  if (name == "esdirk") return Method::esdirk;
  if (name == "auto") return Method::automatic;
  throw InputError(fmt::format(
      "unknown integration method '{}' (known: rkf45, dormand-prince, cash-karp, verner, sdirk, esdirk, auto)", name));
}

std::string_view method_name(Method m) {
  switch (m) {
    case Method::fehlberg45: return "rkf45";
    case Method::dormand_prince: return "dormand-prince";
    case Method::cash_karp: return "cash-karp";
    case Method::verner: return "verner";
    case Method::sdirk: return "sdirk";
    case Method::esdirk: return "esdirk";
    case Method::automatic: return "auto";
  }
  return "?";
}

struct Integrator::Impl {
  OdeSystem& sys;
  IntegratorOptions opt;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr;
  N_Vector last = nullptr, out = nullptr;  // last accepted state; dense output at a requested time
  double t_internal = 0;                   // time of the last accepted internal step
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  bool implicit = false;
  int n = 0;
  // A root found in a step that also passes the requested output time: the output comes first (dense output of
  // that step), the event at the next call.
  bool pending = false;
  double pending_t = 0;
  std::vector<double> pending_x;
  std::vector<int> pending_events;
  // OdeSystem::accepted() asked to stop at t_internal: returned once the output times before it are delivered.
  bool stop_requested = false;
  // The step to restart with after reset(): the last accepted one (0: none yet, ARKODE estimates one). ARKODE's own
  // estimate after a restart is often a small fraction of the steps before (at the wheelset's contact switches
  // 1e-6 s against 1e-4 s), costs evaluations itself, and the steps then take several more steps to grow back.
  double restart_step = 0;
  bool dense_output(double t, std::vector<double>& x) {
    const int flag = implicit ? ARKStepGetDky(mem, t, 0, out) : ERKStepGetDky(mem, t, 0, out);
    if (flag != ARK_SUCCESS) return false;
    const double* yo = N_VGetArrayPointer(out);
    x.assign(yo, yo + n);
    return true;
  }

  explicit Impl(OdeSystem& s, const IntegratorOptions& o) : sys(s), opt(o) {}
  ~Impl() {
    if (mem) implicit ? ARKStepFree(&mem) : ERKStepFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (last) N_VDestroy(last);
    if (out) N_VDestroy(out);
    if (abstol) N_VDestroy(abstol);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int f(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    const double* x = N_VGetArrayPointer(yv);
    double* dx = N_VGetArrayPointer(ydot);
    for (int i = 0; i < self->n; ++i)
      if (!std::isfinite(x[i])) return 1;  // recoverable: a smaller step (ERKStep: advance() restarts)
    return self->sys.rhs(t, x, dx) ? 0 : 1;
  }
  // OdeSystem::max_step as ARKODE's "stability" limit of the next step (with a CFL fraction of 1; 0: none).
  static int step_limit(N_Vector yv, realtype t, realtype* hstab, void* user) {
    *hstab = static_cast<Impl*>(user)->sys.max_step(t, N_VGetArrayPointer(yv));
    return 0;
  }
  // A first step h within the system's limit at (t, y) (0: ARKODE's own estimate, small, is left alone).
  double within_limit(double h) {
    const double limit = h > 0 ? sys.max_step(t_internal, N_VGetArrayPointer(y)) : 0.0;
    return limit > 0 && h > limit ? limit : h;
  }
  static int g(realtype t, N_Vector yv, realtype* gout, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->sys.events(t, N_VGetArrayPointer(yv), gout);
    return 0;
  }
  // ARKODE prints warnings/errors itself by default; we report them through AdvanceResult instead.
  static void silent(int, const char*, const char*, char*, void*) {}
};

Integrator::Integrator(OdeSystem& system, const IntegratorOptions& options, double t0, const std::vector<double>& x0)
    : impl_(std::make_unique<Impl>(system, options)) {
  Impl& m = *impl_;
  m.n = system.size();
  WHEELSET_ASSERT(static_cast<int>(x0.size()) == m.n);
  require_positive(options.rtol, "integration relative tolerance", "");
  if (!options.atol.empty() && static_cast<int>(options.atol.size()) != m.n)
    throw InputError(fmt::format("absolute tolerances: {} values for {} states", options.atol.size(), m.n));
  for (double a : options.atol) require_positive(a, "integration absolute tolerance", "");
  require_non_negative(options.initial_step, "initial step", "s");
  require_non_negative(options.max_step, "maximum step", "s");

  if (SUNContext_Create(nullptr, &m.ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  m.y = N_VNew_Serial(m.n, m.ctx);
  m.abstol = N_VNew_Serial(m.n, m.ctx);
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(m.y));
  m.last = N_VClone(m.y);
  m.out = N_VClone(m.y);
  N_VScale(1.0, m.y, m.last);
  m.t_internal = t0;
  double* at = N_VGetArrayPointer(m.abstol);
  for (int i = 0; i < m.n; ++i) at[i] = options.atol.empty() ? 1e-9 : options.atol[i];

  m.implicit = options.method == Method::sdirk || options.method == Method::esdirk;
  if (m.implicit) {
    m.mem = ARKStepCreate(nullptr, &Impl::f, t0, m.y, m.ctx);
    ARKStepSetTableNum(m.mem, options.method == Method::sdirk ? ARKODE_SDIRK_5_3_4 : ARKODE_ARK436L2SA_DIRK_6_3_4,
                       ARKODE_ERK_NONE);
    m.A = SUNDenseMatrix(m.n, m.n, m.ctx);
    m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
    ARKStepSetLinearSolver(m.mem, m.LS, m.A);
    // The Newton matrix I - gamma J rebuilt at every step (the Jacobian itself is kept while it serves; a dense LU
    // of at most 13 x 13). ARKODE's default, every 20 steps unless gamma moves by 20 %, let stage solves with a
    // stale gamma pass the convergence test inexact: on x'' = -4x over 3 s at rtol 1e-8 ESDIRK ended 4.9e-4 off
    // (SDIRK 5(4) 4.4e-5); rebuilt, 4.5e-8 and 1.3e-9 in as many steps (test
    // Integrator.ImplicitMethodsMeetTheirToleranceOnAnOscillator).
    ARKStepSetLSetupFrequency(m.mem, 1);
    ARKStepSetUserData(m.mem, &m);
    ARKStepSVtolerances(m.mem, options.rtol, m.abstol);
    ARKStepSetMaxNumSteps(m.mem, options.max_steps);
    ARKStepSetMaxErrTestFails(m.mem, kMaxErrorTestFailures);
    ARKStepSetErrHandlerFn(m.mem, &Impl::silent, nullptr);
    if (const double h0 = m.within_limit(options.initial_step); h0 > 0) ARKStepSetInitStep(m.mem, h0);
    if (options.max_step > 0) ARKStepSetMaxStep(m.mem, options.max_step);
    ARKStepSetStabilityFn(m.mem, &Impl::step_limit, &m);
    ARKStepSetCFLFraction(m.mem, 1.0);
    ARKStepSetInterpolantDegree(m.mem, kInterpolantDegree);
    if (system.num_events() > 0) {
      ARKStepRootInit(m.mem, system.num_events(), &Impl::g);
      ARKStepSetNoInactiveRootWarn(m.mem);
    }
  } else {
    m.mem = ERKStepCreate(&Impl::f, t0, m.y, m.ctx);
    const ARKODE_ERKTableID table = options.method == Method::fehlberg45       ? ARKODE_FEHLBERG_6_4_5
                                    : options.method == Method::dormand_prince ? ARKODE_DORMAND_PRINCE_7_4_5
                                    : options.method == Method::verner         ? ARKODE_VERNER_8_5_6
                                                                               : ARKODE_CASH_KARP_6_4_5;  // or auto
    ERKStepSetTableNum(m.mem, table);
    ERKStepSetUserData(m.mem, &m);
    ERKStepSVtolerances(m.mem, options.rtol, m.abstol);
    ERKStepSetMaxNumSteps(m.mem, options.max_steps);
    ERKStepSetMaxErrTestFails(m.mem, kMaxErrorTestFailures);
    ERKStepSetErrHandlerFn(m.mem, &Impl::silent, nullptr);
    if (const double h0 = m.within_limit(options.initial_step); h0 > 0) ERKStepSetInitStep(m.mem, h0);
    if (options.max_step > 0) ERKStepSetMaxStep(m.mem, options.max_step);
    ERKStepSetStabilityFn(m.mem, &Impl::step_limit, &m);
    ERKStepSetCFLFraction(m.mem, 1.0);
    ERKStepSetInterpolantDegree(m.mem, kInterpolantDegree);
    if (system.num_events() > 0) {
      ERKStepRootInit(m.mem, system.num_events(), &Impl::g);
      ERKStepSetNoInactiveRootWarn(m.mem);
    }
  }
  if (!m.mem) throw std::runtime_error("ARKODE memory allocation failed");
}

Integrator::~Integrator() = default;

AdvanceResult Integrator::advance(double tout, std::vector<double>& x) {
  // One internal step at a time, so that after a failure the last accepted state is still at hand (ERKStep has no
  // accessor for it); output times are reached by ARKODE's dense output, so they never shorten the steps.
  Impl& m = *impl_;
  AdvanceResult r;
  if (m.pending) {
    if (tout < m.pending_t && m.dense_output(tout, x)) {
      r.t = tout;
      return r;
    }
    m.pending = false;
    r.status = AdvanceStatus::event;
    r.t = m.pending_t;
    x = m.pending_x;
    r.events = m.pending_events;
    reset(r.t, x);
    return r;
  }
  // From the last accepted state again, first trying step h.
  auto restart_from_last = [&](double h) {
    const double* yl = N_VGetArrayPointer(m.last);
    m.restart_step = h;
    reset(m.t_internal, std::vector<double>(yl, yl + m.n));
  };
  long steps = 0;
  int restarts = 0;  // consecutive restarts after a failed stage evaluation (explicit methods)
  int retries = 0;   // consecutive retries of a step taken back (OdeSystem::retry_step)
  for (;;) {
    if (m.t_internal >= tout) {
      r.t = tout;
      if (!m.dense_output(tout, x)) {
        const double* yo = N_VGetArrayPointer(m.y);
        x.assign(yo, yo + m.n);
        r.t = m.t_internal;
      }
      return r;
    }
    if (m.stop_requested) {
      r.status = AdvanceStatus::stopped;
      break;
    }
    if (++steps > m.opt.max_steps) {
      r.status = AdvanceStatus::failure;
      r.message = fmt::format("ARKODE stopped at t = {:.9g} s: more than {} steps before t = {:.9g} s", m.t_internal,
                              m.opt.max_steps, tout);
      break;
    }
    realtype t = 0;
    const int flag = m.implicit ? ARKStepEvolve(m.mem, tout, m.y, &t, ARK_ONE_STEP)
                                : ERKStepEvolve(m.mem, tout, m.y, &t, ARK_ONE_STEP);
    if (flag == ARK_SUCCESS || flag == ARK_TSTOP_RETURN || flag == ARK_ROOT_RETURN) {
      double h = 0;
      if ((m.implicit ? ARKStepGetLastStep(m.mem, &h) : ERKStepGetLastStep(m.mem, &h)) == ARK_SUCCESS && h > 0)
        m.restart_step = h;
    }
    if (flag == ARK_UNREC_RHSFUNC_ERR && !m.implicit && restarts < kStageRestarts && m.restart_step > 0) {
      // ERKStep takes a failed stage evaluation (a recoverable return) as the end of the integration, where
      // ARKStep's implicit stages retry with a smaller step: restart from the last accepted state with a tenth of
      // the last step (a stage that left the model's domain, e.g. deep into a rail after a long step in flight).
      ++restarts;
      restart_from_last(m.restart_step / 10);
      continue;
    }
    restarts = 0;
    if (flag == ARK_SUCCESS || flag == ARK_TSTOP_RETURN) {
      if (retries < kStepRetries) {
        if (const double h = m.sys.retry_step(t, N_VGetArrayPointer(m.y)); h > 0) {
          ++retries;  // taken back: from the step's start, the last accepted state, with the step asked for
          restart_from_last(h);
          continue;
        }
      }
      retries = 0;
      m.t_internal = t;
      N_VScale(1.0, m.y, m.last);
      m.stop_requested = !m.sys.accepted(t, N_VGetArrayPointer(m.y));
      continue;
    }
    if (flag == ARK_ROOT_RETURN) {
      // y holds the state at the root; the internal state is past it and is reset by the caller if needed.
      const double* yv = N_VGetArrayPointer(m.y);
      std::vector<int> events(static_cast<std::size_t>(m.sys.num_events()), 0);
      if (m.implicit) ARKStepGetRootInfo(m.mem, events.data()); else ERKStepGetRootInfo(m.mem, events.data());
      if (t > tout && m.dense_output(tout, x)) {  // the output time lies before the root: deliver it first
        m.pending = true;
        m.pending_t = t;
        m.pending_x.assign(yv, yv + m.n);
        m.pending_events = std::move(events);
        r.t = tout;
        return r;
      }
      r.status = AdvanceStatus::event;
      r.t = t;
      x.assign(yv, yv + m.n);
      r.events = std::move(events);
      reset(t, x);
      return r;
    }
    r.status = AdvanceStatus::failure;
    // ARKODE returns the flag name in memory the caller frees.
    char* name = m.implicit ? ARKStepGetReturnFlagName(flag) : ERKStepGetReturnFlagName(flag);
    r.message = fmt::format("ARKODE stopped at t = {:.9g} s with {} ({})", m.t_internal, name ? name : "?", flag);
    std::free(name);
    if (flag == ARK_ERR_FAILURE || flag == ARK_CONV_FAILURE)
      r.message += ": the step size collapsed (the solution may be blowing up)";
    if (flag == ARK_REPTD_RHSFUNC_ERR || flag == ARK_UNREC_RHSFUNC_ERR || flag == ARK_RHSFUNC_FAIL ||
        flag == ARK_FIRST_RHSFUNC_ERR)
      r.message += fmt::format(
          ": the model could not be evaluated (non-finite state or a failed normal-force iteration){}",
          restarts > 0 ? fmt::format(", also after {} restarts with steps down to {:.3g} s", restarts, m.restart_step)
                       : "");
    break;
  }
  const double* yl = N_VGetArrayPointer(m.last);
  x.assign(yl, yl + m.n);
  r.t = m.t_internal;
  return r;
}

void Integrator::reset(double t, const std::vector<double>& x) {
  Impl& m = *impl_;
  m.pending = false;
  m.stop_requested = false;
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(m.y));
  N_VScale(1.0, m.y, m.last);
  m.t_internal = t;
  const double h0 = m.within_limit(m.restart_step);
  if (m.implicit) {
    ARKStepReset(m.mem, t, m.y);
    if (h0 > 0) ARKStepSetInitStep(m.mem, h0);
  } else {
    ERKStepReset(m.mem, t, m.y);
    if (h0 > 0) ERKStepSetInitStep(m.mem, h0);
  }
}

IntegratorCounts Integrator::counts() const {
  const Impl& m = *impl_;
  IntegratorCounts c;
  long nfe = 0, nfi = 0;
  if (m.implicit) {
    ARKStepGetNumSteps(m.mem, &c.steps);
    ARKStepGetNumRhsEvals(m.mem, &nfe, &nfi);
    c.rhs_evaluations = nfe + nfi;
    ARKStepGetNumErrTestFails(m.mem, &c.failed_steps);
  } else {
    ERKStepGetNumSteps(m.mem, &c.steps);
    ERKStepGetNumRhsEvals(m.mem, &c.rhs_evaluations);
    ERKStepGetNumErrTestFails(m.mem, &c.failed_steps);
  }
  return c;
}

}  // namespace wheelset::solve
