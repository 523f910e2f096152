// The crossing test every integrator shares (core/sim/integrator.hpp).
#include "core/sim/integrator.hpp"

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using enum GuardDirection;

TEST(Integrator, EachDirectionCountsItsOwnCrossingsOnly) {
  EXPECT_TRUE(Crosses(kRising, -1.0, 1.0));
  EXPECT_TRUE(Crosses(kRising, -1.0, 0.0)) << "reaching zero is a crossing";
  EXPECT_FALSE(Crosses(kRising, 1.0, -1.0));
  EXPECT_TRUE(Crosses(kFalling, 1.0, -1.0));
  EXPECT_TRUE(Crosses(kFalling, 1.0, 0.0));
  EXPECT_FALSE(Crosses(kFalling, -1.0, 1.0));
  EXPECT_TRUE(Crosses(kBoth, -1.0, 1.0));
  EXPECT_TRUE(Crosses(kBoth, 1.0, -1.0));
  EXPECT_FALSE(Crosses(kBoth, 1.0, 2.0));
  EXPECT_FALSE(Crosses(kBoth, -1.0, -2.0));
}

TEST(Integrator, AGuardAtZeroOrMarkedNoneNeverCrosses) {
  for (GuardDirection d : {kNone, kRising, kFalling, kBoth}) {
    EXPECT_FALSE(Crosses(d, 0.0, 1.0)) << "a guard sitting at its zero fired already";
    EXPECT_FALSE(Crosses(d, 0.0, -1.0));
  }
  EXPECT_FALSE(Crosses(kNone, -1.0, 1.0));
  EXPECT_FALSE(Crosses(kNone, 1.0, -1.0));
}

TEST(Integrator, TheSignOfAFiringDirectionGivesItsType) {
  EXPECT_EQ(DirectionOfSign(+1), kRising);
  EXPECT_EQ(DirectionOfSign(-1), kFalling);
  EXPECT_EQ(DirectionOfSign(0), kBoth);
}

}  // namespace
}  // namespace stepsynth
