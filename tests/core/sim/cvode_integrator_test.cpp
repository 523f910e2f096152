// The CVODE adapter: accuracy on exponential decay, root location, direction
// filtering, dense output, restart counters and guards left exactly at zero.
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
  cv.Restart(0.0, &y, {GuardDirection::kFalling, GuardDirection::kFalling, GuardDirection::kFalling}, 2.0);  // g1 increases: hidden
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
  cv.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.1);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kReachedStop);
  const long first = cv.Stats().steps;
  cv.Restart(t, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.2);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kReachedStop);
  EXPECT_EQ(cv.Stats().restarts, 1);
  EXPECT_GT(cv.Stats().steps, first);
  EXPECT_GE(cv.Stats().rhs_evals, cv.Stats().steps);
  EXPECT_NEAR(y, std::exp(-0.2), 1e-7);
}

/// y' = -y with g0 = y - 0.5 (root at ln 2) and g1 = 1 until t = 0.3, then
/// exactly 0 for ever: like the gap of a wheel left resting exactly on a
/// surface it does not touch, a guard that reaches zero and stays there.
class StuckAtZero final : public OdeSystem {
 public:
  int Rhs(double, const double* y, double* ydot) override {
    ydot[0] = -y[0];
    return 0;
  }
  int Guards(double t, const double* y, double* g) override {
    g[0] = y[0] - 0.5;
    g[1] = t < 0.3 ? 1.0 : 0.0;
    return 0;
  }
};

// CVODE reports the zero of g1 as a root; at the next step cvRcheck2 finds g1
// zero at the root and a round-off later and stops ("Root found at and very
// near t", CV_ILL_INPUT). The adapter restarts there once, CVODE then
// deactivates g1 while it stays at zero, and g0's root is still found.
TEST(CvodeIntegrator, AGuardThatStaysExactlyAtZeroAfterItsRootDoesNotStopTheRun) {
  StuckAtZero sys;
  CvodeIntegrator cv(1, 2, &sys, CvodeOptions{});
  double y = 1.0, t = 0.0;
  cv.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth}, 2.0);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kRoot);
  EXPECT_GE(t, 0.3) << "an exact zero at a step's end is reported there";
  EXPECT_LT(t, std::log(2.0));
  EXPECT_NE(cv.FiredGuards()[1], 0);
  const StepStatus next = StepUntilEvent(cv, &t, &y);
  ASSERT_EQ(next, StepStatus::kRoot) << cv.error();
  EXPECT_NEAR(t, std::log(2.0), 1e-7);
  EXPECT_EQ(cv.FiredGuards()[0], -1);
  EXPECT_EQ(cv.close_root_restarts(), 1);
  EXPECT_EQ(cv.Stats().restarts, 1) << "counted as a restart";
  EXPECT_NEAR(y, 0.5, 1e-7);
  ASSERT_EQ(StepUntilEvent(cv, &t, &y), StepStatus::kReachedStop) << cv.error();
  EXPECT_NEAR(y, std::exp(-2.0), 1e-7);
}

}  // namespace
}  // namespace stepsynth
