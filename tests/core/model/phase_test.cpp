// Phase names: the strings the JSON, CSV and reports carry.
#include "core/model/phase.hpp"

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

Phase Make(Surface rear, Surface front, SliderState slider = SliderState::kFree, Skid skid = Skid::kNone) {
  Phase p;
  p.rear = rear, p.front = front, p.slider = slider, p.skid = skid;
  return p;
}

TEST(Phase, NamesOfTheContactSets) {
  EXPECT_EQ(Make(Surface::kGround, Surface::kGround).Name(), "BOTH_DOWN");
  EXPECT_EQ(Make(Surface::kGround, Surface::kNone).Name(), "REAR_PIVOT");
  EXPECT_EQ(Make(Surface::kNone, Surface::kTop).Name(), "FRONT_PIVOT");
  EXPECT_EQ(Make(Surface::kGround, Surface::kTop).Name(), "STRADDLE");
  EXPECT_EQ(Make(Surface::kTop, Surface::kTop).Name(), "TOP");
  EXPECT_EQ(Make(Surface::kNone, Surface::kNone).Name(), "AIRBORNE");
  EXPECT_EQ(Make(Surface::kTop, Surface::kGround).Name(), "INVALID");
}

TEST(Phase, SuffixesForStopsAndSkids) {
  EXPECT_EQ(Make(Surface::kGround, Surface::kNone, SliderState::kAtRearStop).Name(), "REAR_PIVOT+REAR_STOP");
  EXPECT_EQ(Make(Surface::kGround, Surface::kGround, SliderState::kAtFrontStop).Name(), "BOTH_DOWN+FRONT_STOP");
  EXPECT_EQ(Make(Surface::kGround, Surface::kTop, SliderState::kFree, Skid::kRear).Name(), "STRADDLE+REAR_SKID");
  EXPECT_EQ(Make(Surface::kGround, Surface::kTop, SliderState::kAtRearStop, Skid::kRear).ContactName(), "STRADDLE");
  EXPECT_EQ(Make(Surface::kGround, Surface::kTop, SliderState::kLocked).Name(), "STRADDLE");
  EXPECT_EQ(Make(Surface::kGround, Surface::kNone).ContactCount(), 1);
}

}  // namespace
}  // namespace stepsynth
