// The CVODE adapter: accuracy on exponential decay, root location, direction
// filtering, dense output and restart counters.
#include "core/sim/cvode_integrator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/sim/integrator_test_systems.hpp"

namespace stepsynth {
namespace {

StepStatus StepUntilEvent(Integrator& in, double* t, double* y) {
  StepStatus s = StepStatus::kStepped;
  for (int i = 0; i < 100000 && s == StepStatus::kStepped; ++i) s = in.Step(t, y);
  return s;
}

TEST(CvodeIntegrator, IntegratesExponentialDecayToTolerance) {
  testing::Decay sys;
  CvodeIntegrator cv(1, 3, &sys, CvodeOptions{});
  double y = 1.0, t = 0.0;
  cv.Restart(0.0, &y, {0, 0, 0}, 0.2);
  double t_before = t;
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) {
    t_before = t;
    s = cv.Step(&t, &y);
  }
  ASSERT_EQ(s, StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 0.2);
  EXPECT_NEAR(y, std::exp(-0.2), 1e-7);
  const double tm = 0.5 * (t_before + t);
  double yi = 0.0;
  cv.Interpolate(tm, &yi);  // dense output inside the last step
  EXPECT_NEAR(yi, std::exp(-tm), 1e-7);
}

TEST(CvodeIntegrator, LocatesRootsAccuratelyAndFiltersDirections) {
  testing::Decay sys;
  CvodeIntegrator cv(1, 3, &sys, CvodeOptions{});
  double y = 1.0, t = 0.0;
  cv.Restart(0.0, &y, {-1, -1, -1}, 2.0);  // g1 increases: hidden
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, std::log(2.0), 1e-7);
  EXPECT_EQ(cv.FiredGuards()[0], -1);
  EXPECT_EQ(cv.FiredGuards()[1], 0);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-9);
  EXPECT_EQ(cv.FiredGuards()[2], -1);
}

TEST(CvodeIntegrator, SumsCountersOverRestarts) {
  testing::Decay sys;
  CvodeIntegrator cv(1, 3, &sys, CvodeOptions{});
  double y = 1.0, t = 0.0;
  cv.Restart(0.0, &y, {0, 0, 0}, 0.1);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kReachedStop);
  const long first = cv.Stats().steps;
  cv.Restart(t, &y, {0, 0, 0}, 0.2);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kReachedStop);
  EXPECT_EQ(cv.Stats().restarts, 1);
  EXPECT_GT(cv.Stats().steps, first);
  EXPECT_GE(cv.Stats().rhs_evals, cv.Stats().steps);
  EXPECT_NEAR(y, std::exp(-0.2), 1e-7);
}

}  // namespace
}  // namespace stepsynth
