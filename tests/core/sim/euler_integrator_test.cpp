// The fixed-step Euler adapter: exact Euler iterates, root location by linear
// interpolation, direction filtering, stop times and counters.
#include "core/sim/euler_integrator.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/core/sim/integrator_test_systems.hpp"

namespace stepsynth {
namespace {

TEST(EulerIntegrator, ReproducesTheEulerIteratesOfExponentialDecay) {
  testing::Decay sys;
  const double h = 1e-2;
  EulerIntegrator e(1, 3, &sys, h);
  double y = 1.0, t = 0.0;
  e.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.2);  // no root before t = 0.2
  for (int n = 1; n <= 20; ++n) {
    ASSERT_NE(e.Step(&t, &y), StepStatus::kFailed);
    EXPECT_NEAR(y, std::pow(1.0 - h, n), 1e-15) << n;  // y_n = (1 - h)^n exactly
  }
  EXPECT_DOUBLE_EQ(t, 0.2);
  EXPECT_EQ(e.Stats().steps, 20);
  EXPECT_EQ(e.Stats().rhs_evals, 20);
}

TEST(EulerIntegrator, LocatesARootByLinearInterpolationWithinTheStep) {
  testing::Decay sys;
  EulerIntegrator e(1, 3, &sys, 0.1);
  double y = 1.0, t = 0.0;
  e.Restart(0.0, &y, {GuardDirection::kFalling, GuardDirection::kRising, GuardDirection::kFalling}, 1.0);
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) s = e.Step(&t, &y);
  ASSERT_EQ(s, StepStatus::kRoot);
  EXPECT_NEAR(t, 0.25, 1e-12);  // g1 = t - 0.25 is linear in t: located exactly
  EXPECT_EQ(e.FiredGuards()[1], +1);
  EXPECT_EQ(e.FiredGuards()[0], 0);
  // Continuing: the fired guard is not reported again; the next is y = 0.5
  // (Euler: 0.9^n crosses 0.5 between n = 6 and 7, located linearly).
  s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) s = e.Step(&t, &y);
  ASSERT_EQ(s, StepStatus::kRoot);
  EXPECT_EQ(e.FiredGuards()[0], -1);
  EXPECT_NEAR(y, 0.5, 1e-12);
  EXPECT_GT(t, 0.6);
  EXPECT_LT(t, 0.7);
}

TEST(EulerIntegrator, IgnoresCrossingsAgainstTheGuardDirection) {
  testing::Decay sys;
  EulerIntegrator e(1, 3, &sys, 0.1);
  double y = 1.0, t = 0.0;
  // g0 decreases and g1 increases: asking for the opposite directions hides both.
  e.Restart(0.0, &y, {GuardDirection::kRising, GuardDirection::kFalling, GuardDirection::kFalling}, 1.0);
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) s = e.Step(&t, &y);
  ASSERT_EQ(s, StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-12);  // only g2 = 0.75 - t (decreasing) counts
  EXPECT_EQ(e.FiredGuards()[2], -1);
}

TEST(EulerIntegrator, NeverReportsAGuardMarkedInactive) {
  testing::Decay sys;
  EulerIntegrator e(1, 3, &sys, 0.1);
  double y = 1.0, t = 0.0;
  e.Restart(0.0, &y, {GuardDirection::kNone, GuardDirection::kNone, GuardDirection::kFalling}, 1.0);  // g1 at 0.25, g0 near ln 2: left out
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) s = e.Step(&t, &y);
  ASSERT_EQ(s, StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-12);
  EXPECT_EQ(e.FiredGuards(), (std::vector<int>{0, 0, -1}));
}

TEST(EulerIntegrator, RestartsAreCounted) {
  testing::Decay sys;
  EulerIntegrator e(1, 3, &sys, 0.1);
  double y = 1.0, t = 0.0;
  e.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.1);
  EXPECT_EQ(e.Step(&t, &y), StepStatus::kReachedStop);
  e.Restart(t, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.2);
  EXPECT_EQ(e.Step(&t, &y), StepStatus::kReachedStop);
  EXPECT_EQ(e.Stats().restarts, 1);
  EXPECT_EQ(e.Stats().steps, 2);
}

}  // namespace
}  // namespace stepsynth
