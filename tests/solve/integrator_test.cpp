#include "wheelset/solve/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wheelset/core/error.hpp"

namespace wheelset::solve {
namespace {

// x'' = -w^2 x, with an event at x = 0.
struct Oscillator : OdeSystem {
  double w = 2.0;
  int size() const override { return 2; }
  bool rhs(double, const double* x, double* d) override {
    d[0] = x[1];
    d[1] = -w * w * x[0];
    return true;
  }
  int num_events() const override { return 1; }
  void events(double, const double* x, double* g) override { g[0] = x[0]; }
};

TEST(Integrator, EveryMethodIntegratesAnOscillatorToItsTolerance) {
  for (Method m : {Method::fehlberg45, Method::dormand_prince, Method::cash_karp, Method::verner, Method::sdirk,
                   Method::esdirk}) {
    Oscillator o;
    o.w = 2.0;
    struct NoEvents : Oscillator {
      int num_events() const override { return 0; }
    } sys;
    IntegratorOptions opt;
    opt.method = m;
    opt.rtol = 1e-10;
    opt.atol = {1e-12, 1e-12};
    Integrator in(sys, opt, 0.0, {1.0, 0.0});
    std::vector<double> x;
    const AdvanceResult r = in.advance(3.0, x);
    ASSERT_EQ(r.status, AdvanceStatus::reached) << method_name(m) << r.message;
    EXPECT_NEAR(x[0], std::cos(6.0), 1e-7) << method_name(m);
    EXPECT_NEAR(x[1], -2 * std::sin(6.0), 2e-7) << method_name(m);
    EXPECT_GT(in.counts().rhs_evaluations, 0);
  }
}

TEST(Integrator, LocatesEventsInsteadOfSteppingOverThem) {
  Oscillator sys;
  IntegratorOptions opt;
  opt.rtol = 1e-8;
  Integrator in(sys, opt, 0.0, {1.0, 0.0});
  std::vector<double> x;
  AdvanceResult r = in.advance(10.0, x);
  ASSERT_EQ(r.status, AdvanceStatus::event);
  EXPECT_NEAR(r.t, std::numbers::pi / 4, 1e-8);  // cos(2t) = 0
  EXPECT_EQ(r.events[0], -1);
  r = in.advance(10.0, x);
  ASSERT_EQ(r.status, AdvanceStatus::event);
  EXPECT_NEAR(r.t, 3 * std::numbers::pi / 4, 1e-8);
  EXPECT_EQ(r.events[0], +1);
}

TEST(Integrator, OutputTimesBeforeAnEventInTheSameStepComeFirst) {
  // Dense outputs every 0.01 s with steps much longer than that: the step that holds the root at pi/4 also holds
  // output times before it. Those must be returned first, from that step's dense output (before the fix they were
  // skipped and later extrapolated backwards from the restarted integrator, after the event).
  Oscillator sys;
  IntegratorOptions opt;
  opt.rtol = 1e-6;  // steps of about 0.1 s
  opt.atol = {1e-9, 1e-9};
  Integrator in(sys, opt, 0.0, {1.0, 0.0});
  std::vector<double> x;
  double t_last = 0;
  int outputs = 0, events = 0;
  for (int k = 1; k <= 100;) {
    const double tout = 0.01 * k;
    const AdvanceResult r = in.advance(tout, x);
    ASSERT_NE(r.status, AdvanceStatus::failure) << r.message;
    EXPECT_GE(r.t, t_last);  // time never runs backwards
    t_last = r.t;
    if (r.status == AdvanceStatus::event) {
      ++events;
      EXPECT_NEAR(r.t, std::numbers::pi / 4, 1e-6);
      in.reset(r.t, x);  // as the simulation does after handling an event
      continue;
    }
    EXPECT_NEAR(r.t, tout, 1e-12);
    EXPECT_NEAR(x[0], std::cos(2 * tout), 1e-5) << tout;
    ++outputs;
    ++k;
  }
  EXPECT_EQ(events, 1);
  EXPECT_EQ(outputs, 100);
}

TEST(Integrator, AModelThatCannotBeEvaluatedIsAReportedFailureKeepingTheLastState) {
  struct Blowup : OdeSystem {
    int size() const override { return 1; }
    bool rhs(double t, const double* x, double* d) override {
      d[0] = x[0] * x[0];  // x = 1/(1 - t): blows up at t = 1
      return t < 0.9;
    }
  } sys;
  Integrator in(sys, {}, 0.0, {1.0});
  std::vector<double> x;
  const AdvanceResult r = in.advance(2.0, x);
  EXPECT_EQ(r.status, AdvanceStatus::failure);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LT(r.t, 0.9 + 1e-9);
  EXPECT_NEAR(x[0], 1 / (1 - r.t), 1e-3 * x[0]);
}

// A stage that cannot be evaluated is retried with a smaller step, by every method: ERKStep itself ends the
// integration there, so advance() restarts it from the last accepted state with a tenth of the step (the elastic
// contact's stage deep in a rail after a long step in flight). Here x' = 1, whose steps would grow without bound,
// cannot be evaluated beyond 0.05 s past the last accepted step.
TEST(Integrator, AStageThatCannotBeEvaluatedIsRetriedWithASmallerStep) {
  struct Tethered : OdeSystem {
    double t_accepted = 0;
    int size() const override { return 1; }
    bool rhs(double t, const double*, double* d) override {
      d[0] = 1;
      return t - t_accepted < 0.05;
    }
    bool accepted(double t, const double*) override {
      t_accepted = t;
      return true;
    }
  };
  for (Method method : {Method::fehlberg45, Method::dormand_prince, Method::cash_karp, Method::verner, Method::sdirk,
                        Method::esdirk}) {
    Tethered sys;
    IntegratorOptions o;
    o.method = method;
    o.initial_step = 1e-3;
    Integrator in(sys, o, 0.0, {0.0});
    std::vector<double> x;
    const AdvanceResult r = in.advance(2.0, x);
    ASSERT_EQ(r.status, AdvanceStatus::reached) << method_name(method) << ": " << r.message;
    EXPECT_NEAR(x[0], 2.0, 1e-9) << method_name(method);
  }
}

// The right-hand side jumps where an event function crosses zero (as the wheelset's table did past a contact jump
// before its contacts were held on their branches, docs/model.md §5.7): a step
// that reaches past the guard fails its error test until it is short enough not to (or for the jump to fit the
// tolerance). From 1 nm before the guard with a 10 ms step, that takes more tries than ARKODE's default seven.
// A step that retry_step() takes back is tried again from its start with the step asked for, and only the step
// that stands is shown to accepted().
TEST(Integrator, AStepTakenBackIsTriedAgainFromItsStartWithTheStepAskedFor) {
  struct Retried : OdeSystem {
    std::vector<double> seen, retried;
    int size() const override { return 1; }
    bool rhs(double, const double*, double* d) override {
      d[0] = 1;
      return true;
    }
    double retry_step(double t, const double*) override {
      if (!retried.empty() || !seen.empty()) return 0;
      retried.push_back(t);
      return 0.5 * t;  // the first step, from t = 0, again with half its length
    }
    bool accepted(double t, const double*) override {
      seen.push_back(t);
      return true;
    }
  };
  Retried sys;
  IntegratorOptions o;
  o.initial_step = 1e-3;
  Integrator in(sys, o, 0.0, {0.0});
  std::vector<double> x;
  ASSERT_EQ(in.advance(1.0, x).status, AdvanceStatus::reached);
  ASSERT_EQ(sys.retried.size(), 1u);
  ASSERT_FALSE(sys.seen.empty());
  EXPECT_DOUBLE_EQ(sys.seen.front(), 0.5 * sys.retried.front());
  EXPECT_NEAR(x[0], 1.0, 1e-12);
}

TEST(Integrator, AStepThatStraddlesAJumpOfTheRightHandSideShrinksUntilItsEventIsLocated) {
  struct Guarded : OdeSystem {
    int size() const override { return 1; }
    bool rhs(double, const double* x, double* d) override {
      d[0] = x[0] < 1 ? 1.0 : 1e4;
      return true;
    }
    int num_events() const override { return 1; }
    void events(double, const double* x, double* g) override { g[0] = x[0] - 1; }
  };
  for (Method method : {Method::fehlberg45, Method::dormand_prince, Method::cash_karp, Method::verner}) {
    Guarded sys;
    IntegratorOptions o;
    o.method = method;
    o.rtol = 1e-8;
    o.atol = {1e-10};
    o.initial_step = 1e-2;
    Integrator in(sys, o, 0.0, {1 - 1e-9});
    std::vector<double> x;
    const AdvanceResult r = in.advance(1.0, x);
    ASSERT_EQ(r.status, AdvanceStatus::event) << method_name(method) << ": " << r.message;
    EXPECT_NEAR(r.t, 1e-9, 1e-10) << method_name(method);  // within the straddling step's interpolant
    EXPECT_NEAR(x[0], 1.0, 1e-9) << method_name(method);
  }
}

// Each step's end against the exact solution, for every tolerance: with ARKODE's default Newton matrix (rebuilt
// every 20 steps) stage solves passed inexact, and at rtol 1e-8 ESDIRK ended 4.9e-4 off, SDIRK 4.4e-5 (the error
// estimate, from the same stages, did not see it); the matrix rebuilt at every step: 4.5e-8 and 1.3e-9.
TEST(Integrator, ImplicitMethodsMeetTheirToleranceOnAnOscillator) {
  struct Checked : Oscillator {
    double worst = 0;
    int num_events() const override { return 0; }
    bool accepted(double t, const double* x) override {
      worst = std::max(worst, std::abs(x[0] - std::cos(w * t)));
      return true;
    }
  };
  for (Method m : {Method::sdirk, Method::esdirk})
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      Checked sys;
      sys.w = 2.0;
      IntegratorOptions opt;
      opt.method = m;
      opt.rtol = rtol;
      opt.atol = {1e-2 * rtol, 1e-2 * rtol};
      Integrator in(sys, opt, 0.0, {1.0, 0.0});
      std::vector<double> x;
      ASSERT_EQ(in.advance(3.0, x).status, AdvanceStatus::reached);
      EXPECT_LT(sys.worst, 10 * rtol) << method_name(m) << " at rtol " << rtol;
    }
}

TEST(Integrator, ImplicitMethodsHandleAStiffDecay) {
  struct Stiff : OdeSystem {
    int size() const override { return 1; }
    bool rhs(double t, const double* x, double* d) override {
      d[0] = -1e5 * (x[0] - std::cos(t));
      return true;
    }
  } sys;
  for (Method m : {Method::sdirk, Method::esdirk}) {
    IntegratorOptions opt;
    opt.method = m;
    opt.rtol = 1e-6;
    Integrator in(sys, opt, 0.0, {0.0});
    std::vector<double> x;
    ASSERT_EQ(in.advance(1.0, x).status, AdvanceStatus::reached) << method_name(m);
    EXPECT_NEAR(x[0], std::cos(1.0), 1e-4) << method_name(m);
    EXPECT_LT(in.counts().steps, 2000) << method_name(m);  // an explicit method needs > 1e5 steps for stability
  }
}

TEST(Integrator, BadOptionsAreInputErrors) {
  Oscillator sys;
  IntegratorOptions opt;
  opt.rtol = 0;
  EXPECT_THROW(Integrator(sys, opt, 0, {1, 0}), InputError);
  EXPECT_THROW(method_from_name("euler"), InputError);
  EXPECT_EQ(method_from_name("rkf45"), Method::fehlberg45);
}

}  // namespace
}  // namespace wheelset::solve
