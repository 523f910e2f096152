// A failed run's margin of its failure is negative, always
// (core/sim/failure_margins.hpp), in both model families, and climbs keep
// their margins.
#include "core/sim/failure_margins.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

TEST(FailureMargins, AFlipAtTheTipLimitHasANegativeTipMargin) {
  for (const ModelFamily family : {ModelFamily::kRigid, ModelFamily::kThesis}) {
    Scenario s = testing::Climber();
    s.simulation.model = family;
    s.initial.theta_rad = 79.99 * M_PI / 180.0;  // just inside the 80 deg limit
    if (family == ModelFamily::kThesis) s.initial.theta_rad = 79.0 * M_PI / 180.0;
    s.simulation.sample_rate_hz = 0.0;
    const Result r = Simulate(s);
    ASSERT_EQ(r.outcome, Outcome::kFlippedBackward) << r.message;
    EXPECT_LT(r.margins.tip_margin_rad, -1e-7) << static_cast<int>(family);
  }
}

TEST(FailureMargins, ACentreOfMassFarBehindTheRearAxleFlipsWithANegativeTipMargin) {
  Scenario s = testing::Climber();
  s.robot.cog_x_m = -0.3;
  s.slider.rest_m = -0.1;
  s.slider.rail_min_m = -0.2;
  s.simulation.sample_rate_hz = 0.0;
  const Result r = Simulate(s);
  ASSERT_EQ(r.outcome, Outcome::kFlippedBackward) << r.message;
  EXPECT_LT(r.margins.tip_margin_rad, -1e-7);
}

TEST(FailureMargins, ARobotThatNeverMovesStallsWithANegativeClimbMargin) {
  Scenario s = testing::Climber();
  s.start_speed_mps = 0.0;
  s.profile = AccelerationProfile();
  s.simulation.sample_rate_hz = 0.0;
  const Result r = Simulate(s);
  ASSERT_EQ(r.outcome, Outcome::kStalled) << r.message;
  EXPECT_LT(r.margins.front_clearance_m, -0.1);  // it stopped that far from the corner
  EXPECT_EQ(r.margins.climb_margin_m, std::min(r.margins.front_clearance_m, r.margins.rear_clearance_m));
}

TEST(FailureMargins, EachFailureMakesItsOwnMarginNegativeAndKeepsANegativeOne) {
  const Margins ok{0.01, 0.01, 0.02, 0.5, 0.5, 0.01, 0.2};
  struct Case {
    Outcome outcome;
    bool front_on_top;
    double Margins::*member;
  };
  for (const Case& c : {Case{Outcome::kFlippedBackward, false, &Margins::tip_margin_rad},
                        Case{Outcome::kFlippedForward, true, &Margins::nose_margin_rad},
                        Case{Outcome::kFrontBlocked, false, &Margins::front_clearance_m},
                        Case{Outcome::kRearBlocked, true, &Margins::rear_clearance_m},
                        Case{Outcome::kFellBack, true, &Margins::rear_clearance_m},
                        Case{Outcome::kStalled, false, &Margins::front_clearance_m},
                        Case{Outcome::kStalled, true, &Margins::rear_clearance_m}}) {
    Margins m = ok;
    MarkFailedMargins(c.outcome, c.front_on_top, m);
    EXPECT_LT(m.*c.member, -1e-7) << ToString(c.outcome);
    EXPECT_EQ(m.climb_margin_m, std::min(m.front_clearance_m, m.rear_clearance_m));
    Margins negative = ok;
    negative.*c.member = -0.25;
    MarkFailedMargins(c.outcome, c.front_on_top, negative);
    EXPECT_EQ(negative.*c.member, -0.25) << ToString(c.outcome);
  }
  for (const Outcome o : {Outcome::kClimbed, Outcome::kTimeout, Outcome::kAirborne}) {
    Margins m = ok;
    MarkFailedMargins(o, true, m);
    EXPECT_EQ(m.tip_margin_rad, ok.tip_margin_rad);
    EXPECT_EQ(m.climb_margin_m, ok.climb_margin_m);
  }
}

}  // namespace
}  // namespace stepsynth
