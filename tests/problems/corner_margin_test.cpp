// The synthesis's climb margin continued below 0 for a climb over the corner.
#include "problems/corner_margin.hpp"

#include <gtest/gtest.h>

namespace stepsynth::problems {
namespace {

Scenario Flat() {
  Scenario sc;
  sc.robot.wheelbase_m = 0.2;
  return sc;
}

/// A run of `n` samples moving 1 cm per sample; front clearance `front(i)`, rear 5 cm.
template <typename F>
Result CraftedRun(int n, F front) {
  Result r;
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.t_s = 0.01 * i;
    s.x_m = 0.01 * i;
    s.front_clearance_m = front(i);
    s.rear_clearance_m = 0.05;
    r.trajectory.push_back(s);
  }
  r.margins.front_clearance_m = 1e9;
  r.margins.rear_clearance_m = 0.05;
  for (const Sample& s : r.trajectory) r.margins.front_clearance_m = std::min(r.margins.front_clearance_m, s.front_clearance_m);
  r.margins.climb_margin_m = std::min(r.margins.front_clearance_m, r.margins.rear_clearance_m);
  return r;
}

TEST(CornerMargin, AWheelThatNeverTouchedKeepsItsClearance) {
  const Result r = CraftedRun(10, [](int i) { return 0.003 + 0.001 * std::abs(i - 5); });
  EXPECT_DOUBLE_EQ(CornerAwareClimbMargin(r, Flat()), 0.003);
}

TEST(CornerMargin, RollingOnTheCornerScoresMinusTheWeightedTravel) {
  // Touching for samples 3..6: three steps of 1 cm while touching.
  const Result r = CraftedRun(10, [](int i) { return i >= 3 && i <= 6 ? 0.0 : 0.02; });
  EXPECT_NEAR(CornerAwareClimbMargin(r, Flat()), -kCornerTravelWeight * 0.03, 1e-12);
}

TEST(CornerMargin, LessRollingIsBetterAndAGrazeIsZero) {
  const Result longer = CraftedRun(10, [](int i) { return i >= 2 && i <= 7 ? 0.0 : 0.02; });
  const Result shorter = CraftedRun(10, [](int i) { return i >= 4 && i <= 5 ? 0.0 : 0.02; });
  const Result graze = CraftedRun(10, [](int i) { return i == 5 ? 0.0 : 0.02; });
  EXPECT_LT(CornerAwareClimbMargin(longer, Flat()), CornerAwareClimbMargin(shorter, Flat()));
  EXPECT_LT(CornerAwareClimbMargin(shorter, Flat()), 0.0);
  EXPECT_DOUBLE_EQ(CornerAwareClimbMargin(graze, Flat()), 0.0);
}

TEST(CornerMargin, WithoutSamplesItIsTheRunsMargin) {
  Result r;
  r.margins.climb_margin_m = 0.004;
  EXPECT_DOUBLE_EQ(CornerAwareClimbMargin(r, Flat()), 0.004);
}

}  // namespace
}  // namespace stepsynth::problems
