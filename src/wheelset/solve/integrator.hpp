#pragma once
// Time integration of an ODE system with SUNDIALS ARKODE (6.4): explicit Runge-Kutta (ERKStep; default the
// Cash-Karp 4(5) table, ARKODE_CASH_KARP_6_4_5) or diagonally implicit Runge-Kutta (ARKStep with a dense Newton
// solver, for stiff flexible-rail cases), with root finding for events. Failures are results, not exceptions
// (advance() returns a status and the state reached).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::solve {

/// An ODE dx/dt = f(t, x) with optional event functions g_k(t, x) whose zero crossings are located.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  /// Evaluates f. Returns false when the state is outside the model's domain (e.g. non-finite, an iteration did
  /// not converge); the integrator then retries with a smaller step and fails if that does not help.
  /// f must be a function of (t, x) from one Integrator::reset to the next: the integrator reuses the last value
  /// when asked for the same (t, x) again.
  virtual bool rhs(double t, const double* x, double* dxdt) = 0;
  virtual int num_events() const { return 0; }
  /// Evaluates the event functions g[0..num_events()).
  virtual void events(double /*t*/, const double* /*x*/, double* /*g*/) {}
  /// Called after every accepted internal step with the state at its end (not at a step that holds a root: the
  /// caller sees the root's state in the AdvanceResult). Returning false asks advance() to stop there
  /// (AdvanceStatus::stopped), after the output times before it are delivered.
  virtual bool accepted(double /*t*/, const double* /*x*/) { return true; }
  /// Called after every accepted internal step, before accepted(), with the state at its end: a step h > 0 takes
  /// the step back and tries it again from its start with step h (an event the step stepped over, its function
  /// crossing zero and back within it; up to 10 times in a row). 0: the step stands.
  virtual double retry_step(double /*t*/, const double* /*x*/) { return 0; }
  /// The longest step the system allows from (t, x) [s], beside IntegratorOptions::max_step: for what the error
  /// test does not see (a prescribed input that acts on no state). 0: no limit. Asked before every step (ARKODE's
  /// stability function) and at every restart.
  virtual double max_step(double /*t*/, const double* /*x*/) { return 0; }
};

enum class Method {
  fehlberg45,      ///< explicit Runge-Kutta-Fehlberg 4(5) (the paper's method)
  dormand_prince,  ///< explicit Dormand-Prince 5(4)
  cash_karp,       ///< explicit Cash-Karp 4(5): the fewest evaluations at equal accuracy where not stiff (§5.7)
  verner,          ///< explicit Verner 6(5)
  sdirk,           ///< implicit SDIRK 5(4) (ARKODE_SDIRK_5_3_4), dense Newton
  esdirk,          ///< implicit ESDIRK 4(3) (ARKODE_ARK436L2SA_DIRK_6_3_4, L-stable), dense Newton: for stiff cases
  automatic,       ///< "auto": chosen by the simulators from the run's stiffness (solve/method_choice.hpp,
                   ///< docs/model.md §5.7 "Stiff runs"); an Integrator given it uses cash_karp
};
/// "rkf45" | "dormand-prince" | "cash-karp" | "verner" | "sdirk" | "esdirk" | "auto". Throws InputError listing
/// the names.
Method method_from_name(std::string_view name);
std::string_view method_name(Method m);

struct IntegratorOptions {
  Method method = Method::cash_karp;
  double rtol = 1e-6;                ///< relative tolerance [-], > 0
  std::vector<double> atol;          ///< absolute tolerance per state (units of the state); empty: 1e-9 for all
  double initial_step = 0;           ///< first step [s]; 0 lets ARKODE choose (after a reset: see reset())
  double max_step = 0;               ///< largest step [s]; 0 = unlimited
  long max_steps = 2'000'000;        ///< steps allowed per call of advance() before failing
};

enum class AdvanceStatus { reached, event, failure, stopped };

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::reached;
  double t = 0;                 ///< time reached [s] (stopped: the end of the step after which accepted() said stop)
  std::vector<int> events;      ///< at an event: for each event function, 0 (none), +1 (rising), -1 (falling)
  std::string message;          ///< for failure: the reason, in words
};

struct IntegratorCounts {
  long steps = 0, rhs_evaluations = 0, failed_steps = 0;
};

class Integrator {
 public:
  /// Sets up the integrator at (t0, x0). Throws InputError for invalid options.
  Integrator(OdeSystem& system, const IntegratorOptions& options, double t0, const std::vector<double>& x0);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Integrates towards tout; stops early at an event or failure. x receives the state at the time reached.
  AdvanceResult advance(double tout, std::vector<double>& x);
  /// Restarts from (t, x) (after an event that changed the model, e.g. a contact switch): forgets the step history
  /// (ARKODE evaluates the right-hand side at (t, x) afresh); the first step tried is the last accepted one
  /// (ARKODE's error test takes it or shrinks it).
  void reset(double t, const std::vector<double>& x);
  IntegratorCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wheelset::solve
