// The drive input: a piecewise-linear acceleration of the driven axle.
#include "core/scenario/profile.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Knot = AccelerationProfile::Knot;

/// The thesis's final profile (Appendix B: time_list / accel_list).
AccelerationProfile Thesis() {
  return AccelerationProfile({{0.0, 3.65}, {0.63, 3.65}, {0.631, -4.8}, {0.94, -4.8}, {0.941, 0.0}});
}

std::string ErrorOf(std::vector<Knot> knots) {
  try {
    AccelerationProfile p(std::move(knots));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(Profile, DefaultHasNoKnotsAndNoDrive) {
  const AccelerationProfile p;
  EXPECT_TRUE(p.knots().empty());
  EXPECT_EQ(p.Acceleration(0.5), 0.0);
  EXPECT_EQ(p.VelocityChange(0.5), 0.0);
  EXPECT_EQ(p.PeakAbsAcceleration(), 0.0);
}

TEST(Profile, NeedsAtLeastOneKnot) {
  EXPECT_NE(ErrorOf({}).find("at least one knot"), std::string::npos);
}

TEST(Profile, TimesMustIncreaseStrictly) {
  const std::string equal = ErrorOf({{0.0, 1.0}, {0.5, 1.0}, {0.5, 2.0}});
  EXPECT_NE(equal.find("profile.knots[2]"), std::string::npos) << equal;
  EXPECT_NE(equal.find("strictly increasing"), std::string::npos) << equal;
  const std::string decreasing = ErrorOf({{0.0, 1.0}, {-0.1, 1.0}});
  EXPECT_NE(decreasing.find("profile.knots[1]"), std::string::npos) << decreasing;
}

TEST(Profile, ValuesMustBeFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(ErrorOf({{0.0, 1.0}, {1.0, nan}}).find("profile.knots[1]"), std::string::npos);
  EXPECT_NE(ErrorOf({{inf, 1.0}}).find("finite"), std::string::npos);
}

TEST(Profile, InterpolatesLinearlyBetweenKnots) {
  const AccelerationProfile p({{0.0, 0.0}, {1.0, 2.0}, {3.0, -2.0}});
  EXPECT_DOUBLE_EQ(p.Acceleration(0.0), 0.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.25), 0.5);
  EXPECT_DOUBLE_EQ(p.Acceleration(1.0), 2.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(2.0), 0.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(2.5), -1.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(3.0), -2.0);
}

TEST(Profile, TheLookupFromAHintIsBitIdenticalWhereverTheHintPoints) {
  // The simulator's hot path keeps a hint into the knots; a stale, wrong or
  // out-of-range hint must still give exactly the plain lookup's value.
  const AccelerationProfile p = Thesis();
  const double times[] = {-1.0, 0.0, 1e-9, 0.3, 0.63, 0.6305, 0.631, 0.7, 0.94, 0.9405, 0.941, 2.0,
                          0.6299999999, 0.0001, 0.94099999};
  for (std::size_t start_hint : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{99}}) {
    std::size_t hint = start_hint;
    for (double t : times) {
      const double from_hint = p.Acceleration(t, &hint);
      EXPECT_EQ(from_hint, p.Acceleration(t)) << "t = " << t << ", hint started at " << start_hint;
    }
  }
  std::size_t hint = 0;
  EXPECT_EQ(AccelerationProfile().Acceleration(0.5, &hint), 0.0);  // no knots: no drive
}

TEST(Profile, HoldsTheEndValuesOutsideTheKnots) {
  const AccelerationProfile p({{0.5, 1.0}, {1.0, 3.0}});
  EXPECT_DOUBLE_EQ(p.Acceleration(-10.0), 1.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.0), 1.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(7.0), 3.0);
}

TEST(Profile, SingleKnotIsConstant) {
  const AccelerationProfile p({{0.3, -1.5}});
  EXPECT_DOUBLE_EQ(p.Acceleration(0.0), -1.5);
  EXPECT_DOUBLE_EQ(p.Acceleration(10.0), -1.5);
  EXPECT_DOUBLE_EQ(p.VelocityChange(2.0), -3.0);
}

TEST(Profile, ThesisProfileValues) {
  const AccelerationProfile p = Thesis();
  EXPECT_DOUBLE_EQ(p.Acceleration(0.3), 3.65);
  EXPECT_NEAR(p.Acceleration(0.6305), 0.5 * (3.65 - 4.8), 1e-9);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.8), -4.8);
  EXPECT_DOUBLE_EQ(p.Acceleration(2.0), 0.0);
  EXPECT_DOUBLE_EQ(p.PeakAbsAcceleration(), 4.8);
}

TEST(Profile, VelocityChangeIsTheExactIntegral) {
  const AccelerationProfile p = Thesis();
  EXPECT_DOUBLE_EQ(p.VelocityChange(0.0), 0.0);
  EXPECT_DOUBLE_EQ(p.VelocityChange(0.5), 3.65 * 0.5);
  // Trapezoid areas of each piece.
  const double at_end = 3.65 * 0.63 + 0.5 * (3.65 - 4.8) * 0.001 - 4.8 * (0.94 - 0.631) +
                        0.5 * (-4.8) * 0.001;
  EXPECT_NEAR(p.VelocityChange(0.941), at_end, 1e-12);
  EXPECT_NEAR(p.VelocityChange(5.0), at_end, 1e-12);
  // Inside a ramp: quadratic.
  const AccelerationProfile ramp({{0.0, 0.0}, {2.0, 4.0}});
  EXPECT_DOUBLE_EQ(ramp.VelocityChange(1.0), 1.0);   // t^2
  EXPECT_DOUBLE_EQ(ramp.VelocityChange(3.0), 8.0);   // 4 + 4*1
}

TEST(Profile, VelocityChangeBeforeTheFirstKnotUsesTheHeldValue) {
  const AccelerationProfile p({{1.0, 2.0}, {2.0, 2.0}});
  EXPECT_DOUBLE_EQ(p.VelocityChange(0.5), 1.0);
  EXPECT_DOUBLE_EQ(p.VelocityChange(-1.0), -2.0);
}

TEST(Profile, VelocityChangeMatchesNumericalIntegration) {
  const AccelerationProfile p({{0.0, 1.0}, {0.2, -3.0}, {0.5, 2.0}, {0.9, 0.5}});
  const int n = 100000;
  const double t_end = 1.2;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * t_end / n;
    sum += p.Acceleration(t) * t_end / n;
  }
  EXPECT_NEAR(p.VelocityChange(t_end), sum, 1e-8);
}

TEST(Profile, BreakpointsAreTheKnotsStrictlyInside) {
  const AccelerationProfile p = Thesis();
  EXPECT_EQ(p.BreakpointsBetween(0.0, 0.941), (std::vector<double>{0.63, 0.631, 0.94}));
  EXPECT_EQ(p.BreakpointsBetween(0.63, 0.94), (std::vector<double>{0.631}));
  EXPECT_EQ(p.BreakpointsBetween(-1.0, 10.0),
            (std::vector<double>{0.0, 0.63, 0.631, 0.94, 0.941}));
  EXPECT_TRUE(p.BreakpointsBetween(1.0, 2.0).empty());
}

TEST(Profile, TemplateReproducesTheThesisKnots) {
  const AccelerationProfile p = AccelerationProfile::FromTemplate(3.65, 0.63, -4.8, 0.31, 0.0);
  const auto& k = p.knots();
  ASSERT_EQ(k.size(), 5u);
  const double t[] = {0.0, 0.63, 0.631, 0.94, 0.941};
  const double a[] = {3.65, 3.65, -4.8, -4.8, 0.0};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(k[i].time_s, t[i], 1e-12) << i;
    EXPECT_EQ(k[i].accel_mps2, a[i]) << i;
  }
  EXPECT_DOUBLE_EQ(p.Acceleration(0.3), 3.65);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.8), -4.8);
  EXPECT_DOUBLE_EQ(p.Acceleration(1.5), 0.0);
}

TEST(Profile, TemplateRampTimeAndAfterValue) {
  const AccelerationProfile p = AccelerationProfile::FromTemplate(2.0, 0.5, -3.0, 0.4, 1.0, 0.1);
  EXPECT_NEAR(p.Acceleration(0.55), -0.5, 1e-12);  // halfway down the ramp 2 -> -3
  EXPECT_NEAR(p.Acceleration(0.95), -1.0, 1e-12);  // halfway up the ramp -3 -> 1
  EXPECT_DOUBLE_EQ(p.Acceleration(3.0), 1.0);
}

TEST(Profile, TemplateRejectsImpossibleTimes) {
  EXPECT_THROW(AccelerationProfile::FromTemplate(1, 0.0, -1, 0.3, 0), std::invalid_argument);
  EXPECT_THROW(AccelerationProfile::FromTemplate(1, 0.5, -1, 0.0005, 0), std::invalid_argument);
  EXPECT_THROW(AccelerationProfile::FromTemplate(1, 0.5, -1, 0.3, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(AccelerationProfile::FromTemplate(std::nan(""), 0.5, -1, 0.3, 0),
               std::invalid_argument);
}

// The speed of Acceleration() on long profiles (binary search over the knots)
// is measured in bench/profile_bench.cpp, not asserted here.

}  // namespace
}  // namespace stepsynth
