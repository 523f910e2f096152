// mujoco/mujoco_run: MuJoCo's run of the thesis robot's wheelie on flat
// ground agrees with the rigid model (issue 9: 1.5 deg in peak pitch, 30 ms
// in its time), and a steady cruise stays down and on its speed.
#include "mujoco/mujoco_run.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rest_criterion.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "mujoco/crosscheck.hpp"

namespace stepsynth::mujoco {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// examples/thesis_final.toml (the thesis profile) on flat ground.
Scenario FlatThesisFinal(double duration_s) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml");
  s.step.height_m = 0.0;
  s.simulation.duration_s = duration_s;
  return s;
}

TEST(MujocoRun, ThesisWheelieOnFlatGroundAgreesWithTheRigidModel) {
  const Scenario s = FlatThesisFinal(1.0);  // the wheelie peaks at about 0.7 s
  const Result rigid = Simulate(s);
  const MujocoRun mj = RunMujoco(s);
  EXPECT_EQ(mj.warnings, 0) << mj.warning_summary;
  EXPECT_EQ(mj.outcome, rigid.outcome);
  ASSERT_GT(rigid.peaks.theta_max_rad, 10.0 * kDeg);  // a real wheelie, not a twitch
  EXPECT_NEAR(mj.peaks.theta_max_rad, rigid.peaks.theta_max_rad, 1.5 * kDeg);
  EXPECT_NEAR(mj.peaks.theta_max_time_s, rigid.peaks.theta_max_time_s, 0.030);
  ASSERT_TRUE(mj.events.front_liftoff_s.has_value());
  // Lift-off: the rigid model's is an exact event; MuJoCo's waits for the tyre force to vanish.
  const ClimbEventTimes rigid_events = RigidEventTimes(rigid);
  ASSERT_TRUE(rigid_events.front_liftoff_s.has_value());
  EXPECT_NEAR(*mj.events.front_liftoff_s, *rigid_events.front_liftoff_s, 0.030);
}

// The same wheelie with the rail inclined (docs/model.md section 11). The
// thesis robot's soft spring (25 N/m) makes a few degrees decisive: gravity's
// offset m g sin(phi) / k is 0.6 in at 3 deg. Tilted 3 deg down toward the
// front (the slider rests further forward) the wheelie peaks at 11 deg; 2 deg
// up toward the front, at 43 deg; 5 deg up, it tips over backward. MuJoCo's
// inclined slide joint gives the same in each.
TEST(MujocoRun, ThesisWheelieOnFlatGroundWithAnInclinedRailAgreesWithTheRigidModel) {
  for (double phi : {-3.0 * kDeg, 2.0 * kDeg}) {
    Scenario s = FlatThesisFinal(1.0);
    s.slider.inclination_rad = phi;
    const Result rigid = Simulate(s);
    const MujocoRun mj = RunMujoco(s);
    EXPECT_EQ(mj.warnings, 0) << mj.warning_summary;
    EXPECT_EQ(mj.outcome, rigid.outcome) << "phi " << phi / kDeg;
    ASSERT_GT(rigid.peaks.theta_max_rad, 10.0 * kDeg) << "phi " << phi / kDeg;
    EXPECT_NEAR(mj.peaks.theta_max_rad, rigid.peaks.theta_max_rad, 1.5 * kDeg) << "phi " << phi / kDeg;
    EXPECT_NEAR(mj.peaks.theta_max_time_s, rigid.peaks.theta_max_time_s, 0.030) << "phi " << phi / kDeg;
    const ClimbEventTimes rigid_events = RigidEventTimes(rigid);
    ASSERT_TRUE(rigid_events.front_liftoff_s.has_value());
    ASSERT_TRUE(mj.events.front_liftoff_s.has_value());
    EXPECT_NEAR(*mj.events.front_liftoff_s, *rigid_events.front_liftoff_s, 0.030) << "phi " << phi / kDeg;
  }
  Scenario s = FlatThesisFinal(1.0);
  s.slider.inclination_rad = 5.0 * kDeg;
  const Result rigid = Simulate(s);
  const MujocoRun mj = RunMujoco(s);
  ASSERT_EQ(rigid.outcome, Outcome::kFlippedBackward);
  EXPECT_EQ(mj.outcome, rigid.outcome);
  EXPECT_NEAR(mj.end_time_s, rigid.end_time_s, 0.030);
}

TEST(MujocoRun, ASaturatedMotorAcceleratesTheRobotAsTheRigidModelSays) {
  // Flat ground, the slider locked, the profile asks 20 m/s^2: in both
  // engines the motor's torque-speed line sets the acceleration, through the
  // same wheels and rotor (MuJoCo: bodies, armature and the actuator's
  // clamped command; the rigid model: the rolling terms of its mass matrix).
  Scenario s = FlatThesisFinal(0.5);
  s.slider.locked = true;
  s.start_speed_mps = 0.1;
  s.profile = AccelerationProfile({{0.0, 20.0}});
  s.drivetrain.wheel_mass_kg = 0.08;
  s.drivetrain.gear_ratio = 10.0;
  s.drivetrain.rotor_inertia_kgm2 = 4e-6;
  s.drivetrain.stall_torque_nm = 0.05;
  s.drivetrain.free_speed_radps = 1675.0;
  const Result rigid = Simulate(s);
  const MujocoRun mj = RunMujoco(s);
  EXPECT_EQ(mj.warnings, 0) << mj.warning_summary;
  ASSERT_FALSE(mj.trajectory.empty());
  ASSERT_FALSE(rigid.trajectory.empty());
  const double v_rigid = rigid.trajectory.back().speed_mps, v_mj = mj.trajectory.back().speed_mps;
  EXPECT_GT(v_rigid, 0.5);                       // it did accelerate ...
  EXPECT_LT(v_rigid, 0.1 + 20.0 * 0.5 * 0.25);   // ... far below the profile's 10 m/s
  EXPECT_NEAR(v_mj, v_rigid, 0.03 * v_rigid);
}

TEST(MujocoRun, SteadyCruiseStaysDownAtItsSpeed) {
  Scenario s = FlatThesisFinal(0.5);
  s.profile = AccelerationProfile({{0.0, 0.0}});
  const MujocoRun mj = RunMujoco(s);
  EXPECT_EQ(mj.outcome, Outcome::kTimeout);  // flat ground: nothing to climb, as the rigid model says
  EXPECT_FALSE(mj.events.front_liftoff_s.has_value());
  EXPECT_FALSE(mj.events.rear_liftoff_s.has_value());
  EXPECT_LT(std::abs(mj.peaks.theta_max_rad), 0.2 * kDeg);
  ASSERT_FALSE(mj.trajectory.empty());
  EXPECT_NEAR(mj.trajectory.back().speed_mps, s.start_speed_mps, 0.01 * s.start_speed_mps);
}

TEST(MujocoRun, TheDriveFeedforwardRemovesTheServosLagBehindAConstantAcceleration) {
  // Flat ground, slider locked, 2 m/s^2 from 0.1 m/s for 0.3 s: a pure
  // velocity loop with time constant tau trails by a tau (here 10 mm/s at
  // tau = 5 ms); the fed-forward command (MjcfOptions::drive_feedforward)
  // removes that lag, leaving the tyre's own transient.
  Scenario s = FlatThesisFinal(0.3);
  s.slider.locked = true;
  s.start_speed_mps = 0.1;
  s.profile = AccelerationProfile({{0.0, 2.0}});
  MujocoRunOptions plain, led;
  led.mjcf.drive_feedforward = 1.0;
  const MujocoRun a = RunMujoco(s, plain), b = RunMujoco(s, led);
  ASSERT_FALSE(a.trajectory.empty());
  ASSERT_FALSE(b.trajectory.empty());
  // The lag at the last sample, against the profile's speed at its own time.
  auto lag = [](const MujocoSample& x) { return 0.1 + 2.0 * x.t_s - x.speed_mps; };
  const double lag_plain = lag(a.trajectory.back()), lag_led = lag(b.trajectory.back());
  EXPECT_NEAR(lag_plain, 2.0 * plain.mjcf.drive_time_constant_s, 0.3 * 2.0 * plain.mjcf.drive_time_constant_s);
  EXPECT_LT(std::abs(lag_led), 0.2 * lag_plain);
}

TEST(MujocoRun, TheScenariosServoDrivesBothEnginesAtTheSameSpeed) {
  // drivetrain.servo_time_constant declares the drive: MuJoCo's velocity
  // loops take it as their time constant (not the 5 ms default) and the rigid
  // model's flat phases the same servo law. Flat ground, slider locked,
  // 2 m/s^2 for 0.15 s from 0.1 m/s, then 0: a 20 ms servo lags by 40 mm/s
  // and catches up; both engines' speeds agree within 3 % at every sample.
  Scenario s = FlatThesisFinal(0.3);
  s.slider.locked = true;
  s.start_speed_mps = 0.1;
  s.profile = AccelerationProfile({{0.0, 2.0}, {0.15, 2.0}, {0.151, 0.0}});
  s.drivetrain.servo_time_constant_s = 0.02;
  const Result rigid = Simulate(s);
  const MujocoRun mj = RunMujoco(s);
  EXPECT_EQ(mj.warnings, 0) << mj.warning_summary;
  const double r = s.robot.wheel_radius_m, m = s.robot.mass_kg + s.slider.mass_kg;
  EXPECT_NEAR(mj.drive_gain, m * r * r / 0.02, 1e-12 * mj.drive_gain);  // rear drive: one driven axle
  ASSERT_GT(rigid.trajectory.size(), 10u);
  ASSERT_FALSE(mj.trajectory.empty());
  int compared = 0;
  double worst = 0.0;
  for (const MujocoSample& x : mj.trajectory) {
    if (x.t_s < 0.005) continue;  // the tyres settle
    const auto it = std::lower_bound(rigid.trajectory.begin(), rigid.trajectory.end(), x.t_s,
                                     [](const Sample& a, double t) { return a.t_s < t; });
    if (it == rigid.trajectory.begin() || it == rigid.trajectory.end()) continue;
    const Sample& b = *it;
    const Sample& a = *std::prev(it);
    const double v = a.speed_mps + (b.speed_mps - a.speed_mps) * (x.t_s - a.t_s) / (b.t_s - a.t_s);
    worst = std::max(worst, std::abs(x.speed_mps - v) / v);
    ++compared;
  }
  EXPECT_GT(compared, 40);
  EXPECT_LT(worst, 0.03);
  // The lag at the end of the ramp, against the reference 0.1 + 2 t: about a tau in both.
  auto near = [](const auto& traj, double t) {
    return *std::min_element(traj.begin(), traj.end(),
                             [t](const auto& a, const auto& b) { return std::abs(a.t_s - t) < std::abs(b.t_s - t); });
  };
  const double lag_rigid = 0.1 + 2.0 * 0.15 - near(rigid.trajectory, 0.15).speed_mps;
  const double lag_mj = 0.1 + 2.0 * 0.15 - near(mj.trajectory, 0.15).speed_mps;
  EXPECT_NEAR(lag_rigid, 2.0 * 0.02 * (1.0 - std::exp(-0.15 / 0.02)), 2e-3);
  EXPECT_NEAR(lag_mj, lag_rigid, 0.15 * lag_rigid);
}

TEST(MujocoRun, BrakingStopsTheRobotAndNeverDrivesItBackwards) {
  // The profile's integral would reach -0.6 m/s (0.4 m/s, then -1 m/s^2 for
  // 1 s): the drive, like the rigid model's brake hold, stops at 0 and holds.
  Scenario s = FlatThesisFinal(1.5);
  s.start_speed_mps = 0.4;
  s.profile = AccelerationProfile({{0.0, -1.0}, {1.0, -1.0}, {1.001, 0.0}});
  const MujocoRun mj = RunMujoco(s);
  const Result rigid = Simulate(s);
  ASSERT_FALSE(mj.trajectory.empty());
  double least_speed = 0.0;
  for (const MujocoSample& sample : mj.trajectory) least_speed = std::min(least_speed, sample.speed_mps);
  EXPECT_GT(least_speed, -0.01);
  EXPECT_NEAR(mj.trajectory.back().speed_mps, 0.0, 0.01);
  // It stops at 0.4 s, 0.4 x 0.4 / 2 = 0.08 m on.
  EXPECT_NEAR(mj.trajectory.back().x_m - mj.trajectory.front().x_m, 0.08, 0.01);
  ASSERT_FALSE(rigid.trajectory.empty());
  EXPECT_NEAR(rigid.trajectory.back().x_m - rigid.trajectory.front().x_m, 0.08, 0.005);
}

// `climbed` is decided where it happens (at rest on the top for
// settle_time), so a long run is not judged on the robot rolling on.
TEST(MujocoRun, ALongRunOfTheClimbingExampleClimbsAndStopsWhereItIsDecided) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  s.simulation.duration_s = 40.0;
  const MujocoRun run = RunMujoco(s);
  EXPECT_EQ(run.outcome, Outcome::kClimbed) << run.message;
  EXPECT_LT(run.end_time_s, 6.0);
}

// Both engines call the same state at rest (MujocoRestTest::kScenario, the
// default): the rigid model's test with the scenario's rest_* thresholds,
// the slider's swing included, held for settle_time. The reader's old test
// (kLoose: 2 deg, 0.2 rad/s, 0.05 m/s, no swing) calls the climb earlier,
// while the body or the slider still moves by more than the scenario allows.
TEST(MujocoRun, ClimbedMeansAtRestAsTheRigidModelDefinesIt) {
  const Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  const MujocoRun run = RunMujoco(s);
  ASSERT_EQ(run.outcome, Outcome::kClimbed) << run.message;
  const SimulationOptions& o = s.simulation;
  // Every sample over the last settle_time (less one sample period) is at rest by the rigid model's test.
  int checked = 0;
  for (const MujocoSample& x : run.trajectory) {
    if (x.t_s < run.end_time_s - o.settle_time_s + 0.005) continue;
    ++checked;
    EXPECT_LE(std::abs(x.theta_rad), o.rest_pitch_rad) << x.t_s;
    EXPECT_LE(std::abs(x.theta_dot_radps), o.rest_pitch_rate_radps) << x.t_s;
    EXPECT_LE(std::abs(x.delta_dot_mps), o.rest_slider_speed_mps) << x.t_s;
    EXPECT_LE(SliderSwing(s.slider, x.theta_rad, x.delta_m, x.delta_dot_mps), o.rest_slider_swing_m) << x.t_s;
  }
  EXPECT_GT(checked, 10);
  MujocoRunOptions loose;
  loose.rest_test = MujocoRestTest::kLoose;
  const MujocoRun early = RunMujoco(s, loose);
  ASSERT_EQ(early.outcome, Outcome::kClimbed) << early.message;
  EXPECT_LT(early.end_time_s, run.end_time_s - 0.2);
  // Over the loose test's settle_time some sample fails the rigid model's test.
  RestQuery q;
  q.phase.rear = q.phase.front = Surface::kTop;
  q.drive_finished = true;
  std::string unmet;
  for (const MujocoSample& x : early.trajectory) {
    if (x.t_s < early.end_time_s - o.settle_time_s) continue;
    q.theta = x.theta_rad, q.theta_dot = x.theta_dot_radps, q.delta = x.delta_m, q.delta_dot = x.delta_dot_mps;
    if (const RestCheck c = CheckAtRest(s, q); !c.at_rest && unmet.empty()) unmet = c.unmet;
  }
  EXPECT_NE(unmet, "") << "the loose test's climb was at rest by the rigid model's test too";
}

// The contact log (MujocoRunOptions::contact_log, a diagnostic): empty by
// default; on, every step while a tyre touches the step box before the riser
// line (and the tail after it), in time order, and the run itself unchanged.
// In the climbing example a wheel touches the corner (its climb margin < 0).
TEST(MujocoRun, TheContactLogRecordsTheStepBoxsForcesOnlyWhenAsked) {
  const Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  const MujocoRun plain = RunMujoco(s);
  EXPECT_TRUE(plain.contact_log.empty());
  MujocoRunOptions o;
  o.contact_log = true;
  const MujocoRun logged = RunMujoco(s, o);
  ASSERT_FALSE(logged.contact_log.empty());
  EXPECT_EQ(logged.outcome, plain.outcome);
  EXPECT_EQ(logged.end_time_s, plain.end_time_s);
  EXPECT_EQ(logged.margins.climb_margin_m, plain.margins.climb_margin_m);
  int pushing = 0;
  for (std::size_t i = 0; i < logged.contact_log.size(); ++i) {
    const ContactLogSample& c = logged.contact_log[i];
    if (i > 0) EXPECT_GT(c.t_s, logged.contact_log[i - 1].t_s);
    pushing += std::hypot(c.front_step_fx_n, c.front_step_fz_n) + std::hypot(c.rear_step_fx_n, c.rear_step_fz_n) > 0.0;
    EXPECT_GE(c.front_step_penetration_m, 0.0);
    EXPECT_GE(c.rear_step_penetration_m, 0.0);
  }
  EXPECT_GT(pushing, 10);
  EXPECT_LT(logged.contact_log.size(), logged.steps / 2);  // only around the corner contacts
}

TEST(MujocoRun, PinnedFixtureIsRefused) {
  MujocoRunOptions o;
  o.mjcf.pin_rear_axle = true;
  EXPECT_THROW(RunMujoco(FlatThesisFinal(0.1), o), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::mujoco
