// The Dormand-Prince 5(4) integrator: accuracy and order on exponential
// decay, dense output, root location on the interpolant, direction
// filtering, continuing past a root, restarts, stop times and the harmonic
// oscillator's energy.
#include "core/sim/dopri5_integrator.hpp"

#include <cmath>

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

}  // namespace
}  // namespace stepsynth
