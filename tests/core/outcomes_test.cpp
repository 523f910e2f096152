// Every terminal outcome of MODEL.md, produced by a crafted scenario and
// recognised; margins continuous across a success/failure border.
#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

using testing::Climber;
using testing::LevelCruise;
using testing::ThesisFinal;

bool HasEvent(const Result& r, const std::string& kind) {
  for (const Event& e : r.events)
    if (ToString(e) == kind) return true;
  return false;
}

TEST(Outcomes, ClimbedWhenBothWheelsReachTheTopAndComeToRest) {
  const Result r = Simulate(Climber());
  ASSERT_EQ(r.outcome, Outcome::kClimbed) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "front_landing_top"));
  EXPECT_TRUE(HasEvent(r, "rear_landing_top"));
  EXPECT_GT(r.margins.climb_margin_m, 0.0);
  EXPECT_GT(r.margins.tip_margin_rad, 0.0);
  EXPECT_GT(r.margins.nose_margin_rad, 0.0);
  // At rest well after reaching the top (the slider swings out first), and
  // the run ends once the rest has been held for the settle time.
  ASSERT_TRUE(r.rest_time_s.has_value());
  EXPECT_GT(*r.rest_time_s, 1.0);
  EXPECT_NEAR(r.end_time_s, *r.rest_time_s + Climber().simulation.settle_time_s, 0.06);
  EXPECT_NE(r.message.find("at rest"), std::string::npos) << r.message;
}

TEST(Outcomes, ReachingTheTopAndThenTippingOverIsNotClimbed) {
  // The first climbing design: both wheels reach the top, then its long third
  // level pitches it up until it tips (issue 9). Under the old rule (climbed
  // 0.5 s after reaching the top) it was `climbed`.
  const Result r = Simulate(testing::FirstClimber());
  EXPECT_TRUE(HasEvent(r, "front_landing_top"));
  EXPECT_TRUE(HasEvent(r, "rear_landing_top"));
  EXPECT_FALSE(r.Climbed()) << r.FullReport();
  EXPECT_TRUE(r.outcome == Outcome::kFlippedBackward || r.outcome == Outcome::kFlippedForward) << r.FullReport();
  EXPECT_FALSE(r.rest_time_s.has_value());
}

TEST(Outcomes, ALongSettleGivesTheSameVerdictOnEveryExample) {
  for (const char* name : {"climbing", "thesis_final", "thesis_prelim"}) {
    const Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name + ".toml");
    Scenario long_settle = sc;
    long_settle.simulation.settle_time_s = 3.0;
    long_settle.simulation.duration_s = 12.0;
    const Result a = Simulate(sc), b = Simulate(long_settle);
    EXPECT_EQ(a.outcome, b.outcome) << name << ": " << a.message << " / " << b.message;
  }
}

TEST(Outcomes, FlippedBackwardUnderHardAcceleration) {
  Scenario sc = ThesisFinal();
  sc.step.height_m = 0.0;
  sc.profile = AccelerationProfile({{0.0, 20.0}});
  sc.simulation.duration_s = 1.0;
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kFlippedBackward) << r.FullReport();
  EXPECT_LE(r.margins.tip_margin_rad, 1e-9);
}

TEST(Outcomes, FlippedForwardUnderHardBrakingFromSpeed) {
  Scenario sc = ThesisFinal();
  sc.step.height_m = 0.0;
  sc.robot.drive = DriveLayout::kAll;
  sc.start_speed_mps = 3.0;
  sc.profile = AccelerationProfile({{0.0, -25.0}});
  sc.simulation.duration_s = 1.0;
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kFlippedForward) << r.FullReport();
  EXPECT_LE(r.margins.nose_margin_rad, 1e-9);
}

// The front wheel, never lifted, rolls into the riser at 1.43 m/s and is
// wedged in the step's foot (issue 26); the robot trips over it and passes the
// nose limit at 1.671 s. Before issue 26 the run ended at the touch
// (front_blocked); MuJoCo (`stepsynth crosscheck`) flips it forward at 1.682 s.
TEST(Outcomes, AFrontWheelDrivenIntoTheRiserWithoutLiftingTripsTheRobotOverIt) {
  Scenario sc = ThesisFinal();
  sc.profile = AccelerationProfile({{0.0, 1.0}});
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kFlippedForward) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "front_wedged"));
  EXPECT_LT(r.margins.front_clearance_m, 0.0);
}

/// The climber with a speed-servo drive (robot.traction = "slip"): the rims
/// keep the profile's speed through impacts and flight, as MuJoCo's velocity
/// actuators do (docs/model.md, section 3).
Scenario ServoClimber(double brake_time) {
  Scenario sc = Climber(brake_time);
  sc.robot.traction = Traction::kSlip;
  return sc;
}

// Braking 0.19 to 0.20 s the pop-up comes late: while the robot pitches down on
// its front wheel (on the top), the rising rear wheel clips the step's corner.
// The corner impulse (up and back, through the wheel centre) slows the robot
// (0.78 -> 0.42 m/s at 0.19 s) and speeds up its nose-down rotation (-2.0 ->
// -4.0 rad/s): MuJoCo's run of the same design shows the same kick (-2.0 ->
// -4.0 rad/s, 0.83 -> 0.57 m/s). Then the drives part: MuJoCo's velocity servo
// catches the profile's speed up again within 40 ms, and that forward
// acceleration of the front pivot pitches the body back until the rear comes
// down on the top (climbed). The default drive (`rolling`) prescribes the
// axle's acceleration, never its speed, so the speed lost in the impact stays
// lost, the rotation carries on past the balance point over the front wheel
// and the robot noses over (flipped_forward). With the speed servo
// (`robot.traction = "slip"`) the rigid model climbs as MuJoCo does.
TEST(Outcomes, RearClippingTheCornerIsKickedOverAndLandsOnTheTopWithASpeedServo) {
  const Result r = Simulate(ServoClimber(/*brake_time=*/0.20));
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "front_landing_top"));
  EXPECT_TRUE(HasEvent(r, "rear_landing_corner"));
  EXPECT_TRUE(HasEvent(r, "front_slip_start"));  // the servo pulls the speed back up
  EXPECT_TRUE(HasEvent(r, "rear_landing_top"));
  EXPECT_LE(r.margins.rear_clearance_m, 1e-9);  // it touched the corner
  // The acceleration-prescribed default loses the impact's speed for good.
  const Result rolling = Simulate(Climber(/*brake_time=*/0.20));
  EXPECT_TRUE(HasEvent(rolling, "rear_landing_corner"));
  EXPECT_EQ(rolling.outcome, Outcome::kFlippedForward) << rolling.FullReport();
}

/// The climber on a step 2 cm higher: its front wheel comes down onto the corner.
Scenario HigherStep(DriveLayout drive) {
  Scenario sc = Climber(/*brake_time=*/0.15);
  sc.step.height_m += 0.02;
  sc.robot.drive = drive;
  return sc;
}

TEST(Outcomes, FrontStoppedAgainstTheCornerIsFrontBlocked) {
  // Rear drive only: nothing pulls the front wheel over the corner.
  const Result r = Simulate(HigherStep(DriveLayout::kRear));
  EXPECT_EQ(r.outcome, Outcome::kFrontBlocked) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "front_landing_corner"));
  EXPECT_TRUE(HasEvent(r, "front_stopped_on_step"));
}

// DISABLED (issue 9, open): written for the climber of the corner branch.
// Measured on today's physics: the front wheel lands on the corner of the
// higher step (0.337 s), rolls over onto the top (0.523 s), and the robot then
// balances on its front wheel with the rear in the air until it noses over
// (flipped_forward at 0.867 s); the speed-servo drive (robot.traction =
// "slip") does the same (0.865 s), and so does MuJoCo (`stepsynth crosscheck`:
// flipped_forward at 1.496 s). The flip is physical for this design: to be
// re-derived with a design whose front wheel rolls over the corner and whose
// rear then comes down.
TEST(Outcomes, DISABLED_FrontRollingOverTheCornerClimbs) {
  // All-wheel drive: the front wheel, driven on the corner, rolls over it.
  const Result r = Simulate(HigherStep(DriveLayout::kAll));
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "front_landing_corner"));
  EXPECT_TRUE(HasEvent(r, "front_rolled_over"));
}

TEST(Outcomes, DopriGivesCvodesVerdictThroughTheFaceToCornerSingularity) {
  // Braking 0.08 s: the rear wheel runs into the riser face and climbs it to
  // the corner's height (rear_face_to_corner). Exactly there the face's normal
  // force and the front wheel's traction are collinear and the face phase's
  // contact solve is singular. DOPRI5 evaluated that right-hand side at the
  // root and ended solver_failure; it now defers it to the restart.
  // TSIT5 shares that event handling.
  Scenario sc = Climber(/*brake_time=*/0.08);
  const Result cvode = Simulate(sc);
  EXPECT_EQ(cvode.outcome, Outcome::kFlippedForward) << cvode.FullReport();
  for (IntegratorKind kind : {IntegratorKind::kDopri5, IntegratorKind::kTsit5}) {
    sc.simulation.integrator = kind;
    const Result rk = Simulate(sc);
    EXPECT_TRUE(HasEvent(rk, "rear_landing_face")) << rk.FullReport();
    bool left_the_face = false;  // CVODE names it rear_face_to_corner, DOPRI5 rear_liftoff (same root)
    for (const Event& e : rk.events) left_the_face |= e.from.rear == Surface::kFace && !e.to.RearTouches();
    EXPECT_TRUE(left_the_face) << rk.FullReport();
    EXPECT_EQ(ToString(rk.outcome), std::string(ToString(cvode.outcome))) << rk.FullReport();
  }
}

TEST(Outcomes, StalledWhenBrakingStopsTheRobotBeforeTheStep) {
  Scenario sc = ThesisFinal();
  sc.profile = AccelerationProfile({{0.0, -1.0}});
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kStalled) << r.FullReport();
}

TEST(Outcomes, FellBackWhenTheRearRisesAboveTheTopButDropsBehindTheRiser) {
  // Found by the random search at 0.7 g: the brake holds the robot straddling
  // the step, the slider pops the rear wheels above the top, and they drop
  // back behind the riser.
  const Result r = Simulate(testing::SearchedDesign(1.8170, 116.525, 1.3428, 3.2368, 11.6510, 0.3973, 0.2929,
                                                    0.7 * 9.80665, 0.2355, 0.4991, 5.7309, 0.1981));
  EXPECT_EQ(r.outcome, Outcome::kFellBack) << r.FullReport();
  EXPECT_TRUE(HasEvent(r, "rear_liftoff"));
  EXPECT_TRUE(HasEvent(r, "rear_landing_ground"));
}

TEST(Outcomes, TimeoutOnLevelGroundWithNothingHappening) {
  Scenario sc = LevelCruise();
  sc.simulation.duration_s = 0.5;
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kTimeout) << r.FullReport();
  EXPECT_DOUBLE_EQ(r.end_time_s, 0.5);
}

TEST(Margins, ClimbMarginChangesSignWithoutAJumpAcrossTheCornerLandingBorder) {
  // Braking 0.19 s: the rear wheels clip the corner (clearance < 0) and, with the
  // speed servo, land on the top (see above); 0.21 s: they clear it. Every
  // braking time between climbs (measured), and the climb margin reaches zero
  // continuously: no step between neighbours much larger than the typical step.
  std::vector<double> margin;
  std::vector<Outcome> outcome;
  const int n = 21;
  for (int i = 0; i < n; ++i) {
    const double brake = 0.19 + 0.02 * i / (n - 1);
    const Result r = Simulate(ServoClimber(brake));
    margin.push_back(r.margins.climb_margin_m);
    outcome.push_back(r.outcome);
  }
  EXPECT_LT(margin.front(), 0.0);
  EXPECT_GT(margin.back(), 0.0);
  for (int i = 0; i < n; ++i) EXPECT_EQ(outcome[i], Outcome::kClimbed) << "braking " << 0.19 + 0.02 * i / (n - 1);
  double largest = 0.0, total = 0.0;
  for (int i = 1; i < n; ++i) {
    largest = std::max(largest, std::abs(margin[i] - margin[i - 1]));
    total += std::abs(margin[i] - margin[i - 1]);
  }
  EXPECT_GT(total, 0.0);
  EXPECT_LT(largest, 1e-3) << "more than 1 mm between braking times 1 ms apart";
  // On the touching side the margin is the touch margin (docs/model.md,
  // section 5): negative and still moving with the design, not a plateau at 0
  // that a search could not climb off.
  std::vector<double> touching;
  for (double m : margin)
    if (m < 0.0) touching.push_back(m);
  ASSERT_GE(touching.size(), 3u);
  for (std::size_t i = 1; i < touching.size(); ++i) EXPECT_NE(touching[i], touching[i - 1]);
  EXPECT_LT(touching.front(), -1e-4);
}

}  // namespace
}  // namespace stepsynth
