// Specification of the rest criterion behind `climbed` (core/model/rest_criterion.hpp).
#include "core/model/rest_criterion.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

Scenario OnTheTop() {
  Scenario sc;
  // Accelerate to 0.5 s, brake to 1 s, then nothing.
  sc.profile = AccelerationProfile({{0.0, 2.0}, {0.5, 2.0}, {0.501, -2.0}, {1.0, -2.0}, {1.001, 0.0}});
  return sc;
}

Phase Top() {
  Phase p;
  p.rear = p.front = Surface::kTop;
  return p;
}

TEST(DriveFinished, OnlyOnceNoAccelerationIsLeftInTheProfile) {
  const Scenario sc = OnTheTop();
  EXPECT_FALSE(DriveFinished(sc.profile, 0.2));
  EXPECT_FALSE(DriveFinished(sc.profile, 0.9));
  EXPECT_TRUE(DriveFinished(sc.profile, 1.001));
  EXPECT_TRUE(DriveFinished(sc.profile, 5.0));
  // A profile that ends accelerating never finishes.
  EXPECT_FALSE(DriveFinished(AccelerationProfile({{0.0, 0.0}, {1.0, 1.0}}), 10.0));
  EXPECT_TRUE(DriveFinished(AccelerationProfile(), 0.0));
}

TEST(SliderSwing, IsTheAmplitudeOfTheFreeOscillationAboutEquilibrium) {
  Slider sl;
  sl.mass_kg = 1.0, sl.stiffness_npm = 100.0;
  // Level rail: delta = A cos(w t) has delta^2 + delta_dot^2 / w^2 = A^2.
  const double w = 10.0, A = 0.02, t = 0.37;
  EXPECT_NEAR(SliderSwing(sl, 0.0, A * std::cos(w * t), -A * w * std::sin(w * t)), A, 1e-15);
  // Pitched rail: the equilibrium moves back by m g sin(theta) / k.
  const double theta = 0.1, eq = 9.80665 * std::sin(theta) / 100.0;
  EXPECT_NEAR(SliderSwing(sl, theta, eq, 0.0), 0.0, 1e-15);
  sl.locked = true;
  EXPECT_EQ(SliderSwing(sl, 0.0, 0.05, 1.0), 0.0);
}

TEST(CheckAtRest, EveryConditionIsNeeded) {
  const Scenario sc = OnTheTop();
  const bool done = DriveFinished(sc.profile, 2.0);
  EXPECT_TRUE(CheckAtRest(sc, Top(), done, 0.0, 0.0, 0.001, 0.001).at_rest);
  Phase straddle;
  straddle.front = Surface::kTop;
  EXPECT_EQ(CheckAtRest(sc, straddle, done, 0.0, 0.0, 0.0, 0.0).unmet, "not both wheels on the step top");
  EXPECT_EQ(CheckAtRest(sc, Top(), DriveFinished(sc.profile, 0.7), 0.0, 0.0, 0.0, 0.0).unmet, "the drive profile still accelerates");
  EXPECT_FALSE(CheckAtRest(sc, Top(), done, 0.05, 0.0, 0.0, 0.0).at_rest);   // pitch above 1 deg
  EXPECT_FALSE(CheckAtRest(sc, Top(), done, 0.0, 0.1, 0.0, 0.0).at_rest);    // pitch rate above 0.05 rad/s
  EXPECT_FALSE(CheckAtRest(sc, Top(), done, 0.0, 0.0, 0.0, 0.02).at_rest);   // slider speed above 0.01 m/s
  EXPECT_FALSE(CheckAtRest(sc, Top(), done, 0.0, 0.0, 0.02, 0.0).at_rest);   // slider swing above 5 mm
  Scenario loose = sc;
  loose.simulation.rest_slider_swing_m = 0.03;
  EXPECT_TRUE(CheckAtRest(loose, Top(), done, 0.0, 0.0, 0.02, 0.0).at_rest);
}

}  // namespace
}  // namespace stepsynth
