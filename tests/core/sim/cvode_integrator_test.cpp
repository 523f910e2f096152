// The CVODE adapter: accuracy on exponential decay, root location, direction
// filtering, dense output and restart counters.
#include "core/sim/cvode_integrator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/sim/integrator_test_systems.hpp"

namespace stepsynth {
namespace {

using testing::StepUntilEvent;

TEST(CvodeIntegrator, IntegratesExponentialDecayToTolerance) {
  testing::Decay sys;
  CvodeIntegrator cv(1, 3, &sys, CvodeOptions{});
  ASSERT_NO_FATAL_FAILURE(testing::ExpectDecayAndDenseOutput(cv, 0.2, 1e-7));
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
