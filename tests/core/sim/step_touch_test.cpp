// How each wheel crossed the step, read off the event log: the deepest kind
// of touch (clear < corner < face < foot) per wheel.
#include "core/sim/step_touch.hpp"

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

Event At(EventKind kind, Side side, Phase from, Phase to) {
  Event e;
  e.kind = kind;
  e.side = side;
  e.from = from;
  e.to = to;
  return e;
}

Phase Wheels(Surface rear, Surface front) {
  Phase p;
  p.rear = rear;
  p.front = front;
  return p;
}

TEST(StepTouches, NoEventsMeansBothWheelsClear) {
  const StepTouches t = ClassifyStepTouches({});
  EXPECT_TRUE(t.Clear());
  EXPECT_EQ(ToString(t.front), "clear");
}

TEST(StepTouches, LandingOnTheTopOrTheGroundIsNoTouch) {
  const StepTouches t = ClassifyStepTouches(
      {At(EventKind::kLiftoff, Side::kFront, Wheels(Surface::kGround, Surface::kGround), Wheels(Surface::kGround, Surface::kNone)),
       At(EventKind::kLandingTop, Side::kFront, Wheels(Surface::kGround, Surface::kNone), Wheels(Surface::kGround, Surface::kTop)),
       At(EventKind::kLandingTop, Side::kRear, Wheels(Surface::kNone, Surface::kTop), Wheels(Surface::kTop, Surface::kTop))});
  EXPECT_TRUE(t.Clear());
}

TEST(StepTouches, ABounceOffTheCornerIsACornerTouchThoughNoPhaseHoldsIt) {
  // The impact leaves the front wheel in the air: only the event's kind says it touched.
  const Phase airborne_front = Wheels(Surface::kGround, Surface::kNone);
  const StepTouches t = ClassifyStepTouches({At(EventKind::kLandingCorner, Side::kFront, airborne_front, airborne_front)});
  EXPECT_EQ(t.front, StepTouch::kCorner);
  EXPECT_EQ(t.rear, StepTouch::kClear);
  EXPECT_FALSE(t.Clear());
}

TEST(StepTouches, TheDeepestTouchOfEachWheelIsKept) {
  // Rear: into the foot (wedged), up the face, onto the corner, over it: foot.
  const StepTouches t = ClassifyStepTouches(
      {At(EventKind::kWedged, Side::kRear, Wheels(Surface::kGround, Surface::kTop), Wheels(Surface::kFoot, Surface::kTop)),
       At(EventKind::kFootToFace, Side::kRear, Wheels(Surface::kFoot, Surface::kTop), Wheels(Surface::kFace, Surface::kTop)),
       At(EventKind::kFaceToCorner, Side::kRear, Wheels(Surface::kFace, Surface::kTop), Wheels(Surface::kCorner, Surface::kTop)),
       At(EventKind::kRolledOver, Side::kRear, Wheels(Surface::kCorner, Surface::kTop), Wheels(Surface::kTop, Surface::kTop))});
  EXPECT_EQ(t.rear, StepTouch::kFoot);
  EXPECT_EQ(t.front, StepTouch::kClear);
  // Front: up the face from a face impact, then the corner: face.
  const StepTouches f = ClassifyStepTouches(
      {At(EventKind::kLandingFace, Side::kFront, Wheels(Surface::kGround, Surface::kNone), Wheels(Surface::kGround, Surface::kFace)),
       At(EventKind::kFaceToCorner, Side::kFront, Wheels(Surface::kGround, Surface::kFace), Wheels(Surface::kGround, Surface::kCorner))});
  EXPECT_EQ(f.front, StepTouch::kFace);
  EXPECT_EQ(f.rear, StepTouch::kClear);
}

TEST(StepTouches, OfRealRuns) {
  // The climbing example flies both wheels clear of the corner onto the top.
  const Result clear = Simulate(testing::Climber());
  ASSERT_EQ(clear.outcome, Outcome::kClimbed) << clear.FullReport();
  EXPECT_TRUE(ClassifyStepTouches(clear.events).Clear()) << clear.FullReport();
  // On a step 2 cm higher the rear-driven climber's front wheel lands on the corner and stops there.
  Scenario higher = testing::Climber(/*brake_time=*/0.15);
  higher.step.height_m += 0.02;
  higher.robot.drive = DriveLayout::kRear;
  const Result blocked = Simulate(higher);
  ASSERT_EQ(blocked.outcome, Outcome::kFrontBlocked) << blocked.FullReport();
  EXPECT_EQ(ClassifyStepTouches(blocked.events).front, StepTouch::kCorner) << blocked.FullReport();
}

}  // namespace
}  // namespace stepsynth
