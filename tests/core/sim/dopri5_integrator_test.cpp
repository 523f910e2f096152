// The Dormand-Prince 5(4) integrator: accuracy and order on exponential
// decay, dense output, root location on the interpolant, direction
// filtering, continuing past a root, restarts, stop times and the harmonic
// oscillator's energy.
#include "core/sim/dopri5_integrator.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/core/sim/integrator_test_systems.hpp"

namespace stepsynth {
namespace {

using testing::StepUntilEvent;

/// x'' = -x as (x, v); guard g0 = x (both directions).
class Oscillator final : public OdeSystem {
 public:
  int Rhs(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -y[0];
    return 0;
  }
  int Guards(double, const double* y, double* g) override {
    g[0] = y[0];
    return 0;
  }
};

TEST(Dopri5Integrator, IntegratesExponentialDecayToTolerance) {
  testing::Decay sys;
  Dopri5Integrator dp(1, 3, &sys, Dopri5Options{});
  // No guard crosses before 0.2 (g1 does at 0.25): none fires.
  ASSERT_NO_FATAL_FAILURE(testing::ExpectDecayAndDenseOutput(dp, 0.2, 1e-9));
  EXPECT_EQ(sys.rhs, dp.Stats().rhs_evals);
}

TEST(Dopri5Integrator, ErrorShrinksWithTheTolerance) {
  double previous = 1.0;
  for (double rtol : {1e-4, 1e-7, 1e-10}) {
    testing::Decay sys;
    Dopri5Integrator dp(1, 3, &sys, Dopri5Options{rtol, rtol * 1e-2, 0.05});
    double y = 1.0, t = 0.0;
    dp.Restart(0.0, &y, {0, 0, 0}, 0.2);
    ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
    const double err = std::abs(y - std::exp(-0.2));
    EXPECT_LT(err, 10.0 * rtol) << "rtol " << rtol;
    EXPECT_LE(err, previous);
    previous = err;
  }
}

TEST(Dopri5Integrator, LocatesRootsAccuratelyAndFiltersDirections) {
  testing::Decay sys;
  Dopri5Integrator dp(1, 3, &sys, Dopri5Options{});
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {-1, -1, -1}, 2.0);  // g1 increases at 0.25: hidden
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, std::log(2.0), 1e-9);
  EXPECT_NEAR(y, 0.5, 1e-9);
  EXPECT_EQ(dp.FiredGuards()[0], -1);
  EXPECT_EQ(dp.FiredGuards()[1], 0);
  // Continues from the root without a restart; the fired guard does not refire.
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], 0);
  EXPECT_EQ(dp.FiredGuards()[2], -1);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 2.0);
  EXPECT_NEAR(y, std::exp(-2.0), 1e-9);
}

TEST(Dopri5Integrator, ReportsIncreasingRootsWhenAllowed) {
  testing::Decay sys;
  Dopri5Integrator dp(1, 3, &sys, Dopri5Options{});
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {0, +1, 0}, 2.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.25, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[1], +1);
}

TEST(Dopri5Integrator, OscillatorZeroCrossingsAndEnergy) {
  Oscillator sys;
  Dopri5Integrator dp(2, 1, &sys, Dopri5Options{1e-10, 1e-12, 0.05});
  double y[2] = {1.0, 0.0}, t = 0.0;
  dp.Restart(0.0, y, {0}, 10.0);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(StepUntilEvent(dp, &t, y), StepStatus::kRoot);
    EXPECT_NEAR(t, pi / 2 + k * pi, 1e-8);
    EXPECT_EQ(dp.FiredGuards()[0], k % 2 == 0 ? -1 : +1);
  }
  EXPECT_NEAR(y[0] * y[0] + y[1] * y[1], 1.0, 1e-8);
}

TEST(Dopri5Integrator, SumsCountersOverRestarts) {
  testing::Decay sys;
  Dopri5Integrator dp(1, 3, &sys, Dopri5Options{});
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {0, 0, 0}, 0.1);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  const long first = dp.Stats().steps;
  y = 2.0 * y;  // a reset: the restart starts from the new state
  dp.Restart(t, &y, {0, 0, 0}, 0.2);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  EXPECT_EQ(dp.Stats().restarts, 1);
  EXPECT_GT(dp.Stats().steps, first);
  EXPECT_GE(dp.Stats().rhs_evals, 6 * dp.Stats().steps);
  EXPECT_NEAR(y, 2.0 * std::exp(-0.2), 1e-9);
}

TEST(Dopri5Integrator, NeverStepsPastTheStopOrTheMaxStep) {
  Oscillator sys;
  Dopri5Integrator dp(2, 1, &sys, Dopri5Options{1e-6, 1e-8, 0.01});
  double y[2] = {1.0, 0.0}, t = 0.0;
  dp.Restart(0.0, y, {+1}, 0.37);
  double t_prev = 0.0;
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) {
    s = dp.Step(&t, y);
    EXPECT_LE(t - t_prev, 0.01 + 1e-15);
    t_prev = t;
  }
  EXPECT_EQ(s, StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 0.37);
}

TEST(Dopri5Integrator, DenseOutputOfEveryKindOfStepAndAfterARestart) {
  // The dense output is built on first use: after a plain step (from the
  // buffers the FSAL swap left), after a root (by the root search) and, before
  // any step, it is the restart state.
  Oscillator sys;
  Dopri5Integrator dp(2, 1, &sys, Dopri5Options{1e-10, 1e-12, 0.05});
  double y[2] = {1.0, 0.0}, t = 0.0, yi[2];
  dp.Restart(0.0, y, {0}, 10.0);
  dp.Interpolate(0.0, yi);
  EXPECT_EQ(yi[0], 1.0);
  EXPECT_EQ(yi[1], 0.0);
  const double pi = std::acos(-1.0);
  int roots = 0, steps = 0;
  while (roots < 2) {
    const double t_before = t;
    const StepStatus s = dp.Step(&t, y);
    ASSERT_NE(s, StepStatus::kFailed);
    roots += s == StepStatus::kRoot;
    ++steps;
    for (double f : {0.25, 0.5, 0.9, 1.0}) {
      const double ts = t_before + f * (t - t_before);
      dp.Interpolate(ts, yi);
      EXPECT_NEAR(yi[0], std::cos(ts), 1e-8) << "t = " << ts;
      EXPECT_NEAR(yi[1], -std::sin(ts), 1e-8) << "t = " << ts;
    }
  }
  EXPECT_NEAR(t, 1.5 * pi, 1e-8);
  EXPECT_GT(steps, 2 * roots);  // plain steps were checked, too
  dp.Restart(t, y, {0}, 10.0);
  dp.Interpolate(t, yi);
  EXPECT_EQ(yi[0], y[0]);
  EXPECT_EQ(yi[1], y[1]);
}

/// y' = 1 from y(0) = 0 (so y = t, which every step gets exactly and the
/// steps grow to max_step). Guard 0 = y - 0.3. Guard 1 = 1 or, if `hide`,
/// from the end of the step that holds t = 0.3 on, (t - a)(t - b) with a
/// before 0.3 and b after it, both inside that step: it changes sign inside
/// the step but not over it (its values before are positive either way).
/// Counts the evaluations of every guard and those of some only.
class HiddenCrossing final : public OdeSystem {
 public:
  explicit HiddenCrossing(bool hide) : hide_(hide) {}
  int Rhs(double, const double*, double* ydot) override {
    ydot[0] = 1.0;
    return 0;
  }
  int Guards(double t, const double* y, double* g) override {
    ++every;
    if (hide_ && !placed_ && t > 0.3) {
      a = last_ + 0.5 * (0.3 - last_), b = 0.3 + 0.5 * (t - 0.3);
      placed_ = true;
    }
    if (!placed_) last_ = t;
    g[0] = y[0] - 0.3;
    g[1] = placed_ ? (t - a) * (t - b) : 1.0;
    return 0;
  }
  int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) override {
    ++some;
    for (int i : which) {
      if (i != 0) return Guards(t, y, g);
      g[0] = y[0] - 0.3;
    }
    return 0;
  }
  long every = 0, some = 0;
  double a = 0.0, b = 0.0;

 private:
  bool hide_;
  bool placed_ = false;
  double last_ = 0.0;
};

TEST(Dopri5Integrator, SearchesARootOverTheGuardsThatChangeSignAndEvaluatesEveryGuardAtIt) {
  HiddenCrossing sys(false);
  Dopri5Integrator dp(1, 2, &sys, Dopri5Options{1e-8, 1e-10, 0.5});
  double y = 0.0, t = 0.0;
  dp.Restart(0.0, &y, {+1, -1}, 1.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], +1);
  EXPECT_EQ(dp.FiredGuards()[1], 0);
  EXPECT_GE(sys.some, 1);  // the search's inner points: guard 0 only
  // Every guard at the restart, at each step's end and once at the root.
  EXPECT_EQ(sys.every, dp.Stats().steps + 2);
  EXPECT_EQ(dp.Stats().root_evals, sys.every + sys.some);
}

TEST(Dopri5Integrator, FindsAnEarlierRootOfAGuardThatCrossesAndReturnsWithinTheStep) {
  HiddenCrossing sys(true);
  Dopri5Integrator dp(1, 2, &sys, Dopri5Options{1e-8, 1e-10, 0.5});
  double y = 0.0, t = 0.0;
  dp.Restart(0.0, &y, {+1, -1}, 1.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  ASSERT_GT(sys.a, 0.0);  // the step that holds 0.3 also held a and b
  ASSERT_LT(sys.a, 0.3);
  EXPECT_NEAR(t, sys.a, 1e-12);
  EXPECT_NEAR(y, sys.a, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], 0);
  EXPECT_EQ(dp.FiredGuards()[1], -1);
  // Continuing, guard 0's root at 0.3 comes next.
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], +1);
}

}  // namespace
}  // namespace stepsynth
