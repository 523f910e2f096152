// Which sampled climbs count: the design questions' default counts a climb
// whose front wheel clears the corner or grazes it by at most 2 mm, whatever
// the rear wheel did.
#include "robust/climb_counting.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace stepsynth::robust {
namespace {

Margins WithClearances(double front_m, double rear_m) {
  Margins m;
  m.front_clearance_m = front_m;
  m.rear_clearance_m = rear_m;
  m.climb_margin_m = std::min(front_m, rear_m);
  return m;
}

TEST(ClimbCounting, ByDefaultEveryClimbCountsAndNoFailureDoes) {
  const ClimbCounting every;
  EXPECT_EQ(every.Describe(), "every climb");
  EXPECT_TRUE(every.Counts(true, WithClearances(-0.04, -0.04)));
  EXPECT_FALSE(every.Counts(false, WithClearances(0.01, 0.01)));
  // An unknown margin (the thesis model's clearances) does not matter to a condition that is off.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(every.Counts(true, WithClearances(nan, nan)));
}

TEST(ClimbCounting, TheDesignQuestionsLookAtTheFrontWheelOnly) {
  const ClimbCounting c = DefaultClimbCounting();
  EXPECT_EQ(c.Describe(), "front clearance >= -2.00 mm");
  EXPECT_TRUE(c.Counts(true, WithClearances(0.004, 0.010)));     // clear crossing
  EXPECT_TRUE(c.Counts(true, WithClearances(-0.0019, 0.010)));   // a graze of the corner
  EXPECT_FALSE(c.Counts(true, WithClearances(-0.0021, 0.010)));  // a front landing deep on the corner
  EXPECT_TRUE(c.Counts(true, WithClearances(0.003, -0.0413)));   // the rear wedged at the foot, then up the face
  EXPECT_FALSE(c.Counts(false, WithClearances(0.003, 0.003)));
  EXPECT_FALSE(c.Counts(true, WithClearances(std::nan(""), 0.01)));  // an unknown front clearance cannot meet it
}

TEST(ClimbCounting, BothConditionsTogether) {
  ClimbCounting c = DefaultClimbCounting();
  c.min_climb_margin_m = 0.0;
  EXPECT_EQ(c.Describe(), "climb margin >= +0.00 mm and front clearance >= -2.00 mm");
  EXPECT_FALSE(c.Counts(true, WithClearances(0.004, -0.001)));
  EXPECT_TRUE(c.Counts(true, WithClearances(0.004, 0.001)));
}

TEST(ClimbCounting, Json) {
  const nlohmann::json j = ClimbCountingToJson(DefaultClimbCounting());
  EXPECT_EQ(j["rule"], "front clearance >= -2.00 mm");
  EXPECT_TRUE(j["min_climb_margin"].is_null());
  EXPECT_DOUBLE_EQ(j["min_front_clearance"].get<double>(), -0.002);
}

}  // namespace
}  // namespace stepsynth::robust
