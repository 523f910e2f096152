// Specification of the compliant corner landing's events in a run
// (core/sim/rigid_compliant_resets.cpp, the guards compliant_release,
// compliant_roll_over and compliant_below_top of rigid_guards.cpp): a front
// wheel that lands on the corner during a pop-up meets the tyre's force
// instead of the plastic impact, and the run goes on after the tyre leaves
// the corner; the default is the impact.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

/// examples/climbing.toml with a profile under which the front wheel comes
/// down on the step's corner from the air (rigid_guards_test.cpp's hop).
Scenario CompliantBorderDesign() {
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.step.gap_m = 0.38289992913835014;
  sc.robot.tire_friction = 0.9403893759127075;
  sc.profile = AccelerationProfile({{0.0, 6.938295167884596}, {0.2661765087068137, 6.938295167884596},
                                    {0.2671765087068137, -6.6725765985861365}, {0.4886798463304508, -6.6725765985861365},
                                    {0.4896798463304508, 4.83595404739971}, {0.6775327692286885, 4.83595404739971},
                                    {0.6785327692286885, 0.0}});
  sc.simulation.sample_rate_hz = 0.0;
  return sc;
}

/// The thesis's base robot's [robot] table with the drive `drive` ("rear" or
/// "all"), as the agreement benchmark's border designs give it.
std::string ThesisBaseRobotToml(const std::string& drive) {
  return "[robot]\nmass = \"4 lb\"\nwheelbase = \"6.75 in\"\nwheel_radius = \"1.5 in\"\n"
         "cog = [\"3.25 in\", \"3 in\"]\nheight = \"5 in\"\ndrive = \"" + drive + "\"\ntire_friction = 1.0\n";
}

std::vector<Event>::const_iterator FirstFrontCornerLanding(const Result& r) {
  return std::find_if(r.events.begin(), r.events.end(),
                      [](const Event& e) { return e.Is(EventKind::kLandingCorner, Side::kFront); });
}

/// `sc` run by each integrator (CVODE, DOPRI5, TSIT5), each through its
/// front's first landing on the corner: `check(kind, result, landing)` on
/// every run, and their climb margins held to CVODE's within 1e-5 m.
template <class Check>
void EveryIntegratorThroughTheLanding(Scenario sc, Check check) {
  std::vector<double> margins;
  for (IntegratorKind kind : {IntegratorKind::kCvode, IntegratorKind::kDopri5, IntegratorKind::kTsit5}) {
    sc.simulation.integrator = kind;
    const Result r = Simulate(sc);
    ASSERT_NE(r.outcome, Outcome::kSolverFailure) << ToString(kind) << "\n" << r.FullReport();
    const auto landing = FirstFrontCornerLanding(r);
    ASSERT_NE(landing, r.events.end()) << ToString(kind) << "\n" << r.FullReport();
    check(kind, r, landing);
    margins.push_back(r.margins.climb_margin_m);
  }
  EXPECT_NEAR(margins[1], margins[0], 1e-5) << "DOPRI5 against CVODE";
  EXPECT_NEAR(margins[2], margins[0], 1e-5) << "TSIT5 against CVODE";
}

TEST(RigidCompliantResets, TheDefaultCornerLandingIsThePlasticImpact) {
  const Result r = Simulate(CompliantBorderDesign());
  const auto landing = FirstFrontCornerLanding(r);
  ASSERT_NE(landing, r.events.end()) << r.FullReport();
  EXPECT_GT(landing->energy_loss_j, 0.0);
  EXPECT_EQ(landing->to.compliant, CompliantCorner::kNone);
  EXPECT_TRUE(std::none_of(r.events.begin(), r.events.end(),
                           [](const Event& e) { return e.kind == EventKind::kCornerRelease; }));
}

TEST(RigidCompliantResets, ACompliantLandingCarriesTheWheelUntilItsTyreLeavesTheCornerWithEveryIntegrator) {
  Scenario sc = CompliantBorderDesign();
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  EveryIntegratorThroughTheLanding(sc, [](IntegratorKind kind, const Result& r, std::vector<Event>::const_iterator landing) {
    EXPECT_EQ(landing->energy_loss_j, 0.0) << "no impulse";
    EXPECT_EQ(landing->to.compliant, CompliantCorner::kFront);
    EXPECT_EQ(landing->to.front, Surface::kNone) << "the wheel is no rigid contact while its tyre is pressed in";
    // MuJoCo's tyre (the same K and damping) leaves the corner after 5-11 ms
    // (docs/physics-crosscheck.md); this one too.
    const auto release = std::find_if(landing, r.events.end(), [](const Event& e) {
      return e.Is(EventKind::kCornerRelease, Side::kFront) || e.Is(EventKind::kLandingTop, Side::kFront);
    });
    ASSERT_NE(release, r.events.end()) << ToString(kind) << "\n" << r.FullReport();
    EXPECT_GT(release->t_s - landing->t_s, 0.002) << ToString(kind);
    EXPECT_LT(release->t_s - landing->t_s, 0.02) << ToString(kind);
    EXPECT_EQ(release->to.compliant, CompliantCorner::kNone);
  });
}

// A tyre that reaches the riser line while still pressed into the corner is
// over the top: the rigid landing on the top takes over (compliant_roll_over),
// an impact on the normal velocity left into the top.
TEST(RigidCompliantResets, ATyreThatReachesTheRiserLineHandsOverToTheLandingOnTheTop) {
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.step.gap_m = 0.40;  // the front comes down just before the riser line
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  sc.simulation.sample_rate_hz = 0.0;
  for (IntegratorKind kind : {IntegratorKind::kCvode, IntegratorKind::kTsit5}) {
    sc.simulation.integrator = kind;
    const Result r = Simulate(sc);
    ASSERT_NE(r.outcome, Outcome::kSolverFailure) << ToString(kind) << "\n" << r.FullReport();
    const auto landing = FirstFrontCornerLanding(r);
    ASSERT_NE(landing, r.events.end()) << ToString(kind) << "\n" << r.FullReport();
    ASSERT_EQ(landing->to.compliant, CompliantCorner::kFront);
    const auto next = std::find_if(landing + 1, r.events.end(), [](const Event& e) {
      return e.side == Side::kFront && (e.kind == EventKind::kLandingTop || e.kind == EventKind::kCornerRelease);
    });
    ASSERT_NE(next, r.events.end()) << ToString(kind);
    EXPECT_EQ(next->kind, EventKind::kLandingTop) << ToString(kind) << "\n" << r.FullReport();
    EXPECT_EQ(next->from.compliant, CompliantCorner::kNone) << "the mark is gone before the top's impact";
    EXPECT_EQ(next->to.front, Surface::kTop);
    EXPECT_GT(next->energy_loss_j, 0.0) << "the impact on the normal velocity left";
    EXPECT_LT(next->t_s - landing->t_s, 0.005) << ToString(kind);
  }
}

// A tyre whose centre comes down to the corner's height while still pressed
// in meets the riser face: the rigid face landing takes over
// (compliant_below_top). Border design #83 of the agreement benchmark (seed
// 1: the thesis base robot, rear drive) with the 5 ms speed servo.
TEST(RigidCompliantResets, ATyreThatComesDownToTheCornersHeightHandsOverToTheFace) {
  const Scenario sc = ParseScenarioToml("name = \"climbing\"\n" + ThesisBaseRobotToml("rear") + R"([slider]
mass = "2.568201596740663 lb"
stiffness = 139.49693715470048
damping = 1.763
rail_friction = 0.005
rest = "8.573860304634133 in"
height = "7.889524817209997 in"
rail = ["-6 in", "12 in"]
locked = false
[step]
height = "1.625 in"
gap = 0.44921875
[profile]
start_speed = 0.098
accel = 7.166230642797844
accel_time = 0.2671514151249293
brake = 7.010055871758451
brake_time = 0.17199762400901364
after = 4.564830331058888
after_time = 0.17106272911640785
[simulation]
sample_rate = 0
corner_landing = "compliant"
[drivetrain]
servo_time_constant = 0.005
)");
  const Result r = Simulate(sc);
  ASSERT_NE(r.outcome, Outcome::kSolverFailure) << r.FullReport();
  const auto face = std::find_if(r.events.begin(), r.events.end(),
                                 [](const Event& e) { return e.Is(EventKind::kLandingFace, Side::kFront); });
  ASSERT_NE(face, r.events.end()) << r.FullReport();
  ASSERT_NE(face, r.events.begin());
  const Event& before = *(face - 1);
  EXPECT_EQ(before.to.compliant, CompliantCorner::kFront) << "the tyre was on the corner up to the face\n"
                                                           << r.FullReport();
  EXPECT_EQ(face->from.compliant, CompliantCorner::kNone);
  EXPECT_EQ(face->to.front, Surface::kFace);
}

// A sample inside the contact reads the tyre's force as the wheel's load (the
// contact solve has the wheel in the air, its load 0 there).
TEST(RigidCompliantResets, TheSampledLoadOfTheWheelOnTheTyreIsTheTyresForce) {
  Scenario sc = CompliantBorderDesign();
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  sc.simulation.sample_rate_hz = 20000.0;
  sc.simulation.duration_s = 0.45;
  const Result r = Simulate(sc);
  const auto landing = FirstFrontCornerLanding(r);
  ASSERT_NE(landing, r.events.end()) << r.FullReport();
  int pressed = 0;
  for (const Sample& s : r.trajectory) {
    if (s.phase.compliant != CompliantCorner::kFront) continue;
    EXPECT_GE(s.front_load_n, 0.0) << s.t_s;
    pressed += s.front_load_n > 0.0;
  }
  EXPECT_GT(pressed, 20) << "samples with the tyre's force on the front wheel";
}


/// Border design #6 of the agreement benchmark (seed 1: the thesis base
/// robot, all-wheel drive) with the compliant landing and the 5 ms servo.
Scenario AllWheelServoBorderDesign() {
  return ParseScenarioToml("name = \"climbing\"\n" + ThesisBaseRobotToml("all") + R"([slider]
mass = "2.166317012321956 lb"
stiffness = 120.36158293833634
damping = 1.763
rail_friction = 0.005
rest = "8.372924056199622 in"
height = "10.595845604447247 in"
rail = ["-6 in", "12 in"]
locked = false
[step]
height = "1.625 in"
gap = 0.37015624999999996
[profile]
start_speed = 0.098
accel = 6.1649288934650395
accel_time = 0.2908185826094346
brake = 7.231589609178061
brake_time = 0.21222816044248063
after = 4.16179924406803
after_time = 0.23804756142543068
[simulation]
duration = 1.5
sample_rate = 20000
corner_landing = "compliant"
[drivetrain]
servo_time_constant = 0.005
)");
}

// With all-wheel drive and the speed servo the front tyre on the corner is
// driven by its own axle's servo (core/model/compliant_corner.hpp): border
// design #6 of the agreement benchmark (seed 1: the thesis base robot,
// all-wheel drive). Its rear wheel leaves the floor during the front's
// contact, and the motor still works through the front tyre there (where
// the rims at the ground wheel's speed passed nothing); the three
// integrators agree on the run through the clamp at mu N.
TEST(RigidCompliantResets, WithAllWheelDriveAndTheServoTheFrontTyreIsDrivenAfterTheRearLeavesWithEveryIntegrator) {
  EveryIntegratorThroughTheLanding(AllWheelServoBorderDesign(), [](IntegratorKind kind, const Result& r,
                                                                  std::vector<Event>::const_iterator landing) {
    ASSERT_EQ(landing->to.compliant, CompliantCorner::kFront) << ToString(kind);
    // Samples with the front on its tyre and the rear in the air: the drive's
    // work still changes there, by the front motor's F_t (v_t + r theta').
    double work_airborne = 0.0;
    int airborne = 0;
    const Sample* last = nullptr;
    for (const Sample& s : r.trajectory) {
      const bool on_tyre_alone = s.phase.compliant == CompliantCorner::kFront && !s.phase.RearTouches() &&
                                 s.front_load_n > 0.0;
      if (on_tyre_alone && last && last->phase == s.phase) {
        work_airborne += s.drive_work_j - last->drive_work_j;
        ++airborne;
      }
      last = &s;
    }
    EXPECT_GT(airborne, 10) << ToString(kind) << ": samples with the rear in the air and the front on its tyre";
    EXPECT_GT(std::abs(work_airborne), 1e-3) << ToString(kind);
  });
}

// The motor's torque a driven tyre on the corner passes shows in the samples
// and the peaks (the wheel is in the air in the rigid contacts there, so the
// ground traction alone would say 0): r F_t, within r mu N of the tyre's load.
TEST(RigidCompliantResets, TheSampledTorqueOfADrivenWheelOnItsTyreIsItsMotorsAndWithinFriction) {
  const Scenario sc = AllWheelServoBorderDesign();
  const Result r = Simulate(sc);
  const double radius = sc.robot.wheel_radius_m, mu = sc.robot.tire_friction;
  int driven = 0;
  double largest = 0.0;
  for (const Sample& s : r.trajectory) {
    if (s.phase.compliant != CompliantCorner::kFront || s.phase.RearTouches() || !(s.front_load_n > 0.0)) continue;
    EXPECT_LE(std::abs(s.front_torque_nm), radius * mu * s.front_load_n * (1.0 + 1e-12) + 1e-12) << s.t_s;
    driven += std::abs(s.front_torque_nm) > 1e-3;
    largest = std::max(largest, std::abs(s.front_torque_nm));
  }
  EXPECT_GT(driven, 10) << "samples with the rear in the air and the front motor working through its tyre";
  EXPECT_GE(r.peaks.front_torque_max_nm, largest);
}

}  // namespace
}  // namespace stepsynth
