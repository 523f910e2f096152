// The drive's speed servo (drivetrain.servo_time_constant, docs/model.md
// section 10 "The speed servo"): in the flat drive phases the driven axle is
// free under the servo's torque (M + m) r / tau (v_ref - v), so on flat ground
// its speed follows the first-order closed form; its reference is MuJoCo's
// (start speed + the profile's velocity change, clamped at 0 by braking);
// with a torque limit the torque is clipped to the motors' window.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/sensitivity/rhs_structure.hpp"
#include "core/sensitivity/run_recording.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {

/// Flat ground, the slider locked, massless wheels: the robot's speed obeys
/// (M + m) v' = F = (M + m) (v_ref - v) / tau exactly.
Scenario FlatServoRun(DriveLayout drive, double tau, AccelerationProfile profile, double duration) {
  Scenario sc;
  sc.step.height_m = 0.0;
  sc.slider.locked = true;
  sc.robot.drive = drive;
  sc.start_speed_mps = 0.1;
  sc.profile = std::move(profile);
  sc.simulation.duration_s = duration;
  sc.simulation.sample_rate_hz = 500.0;
  sc.drivetrain.servo_time_constant_s = tau;
  return sc;
}

class ServoOnFlatGround : public ::testing::TestWithParam<DriveLayout> {};

TEST_P(ServoOnFlatGround, ARampIsFollowedWithTheFirstOrderLagAndItsEndDecaysExponentially) {
  // a = 1 m/s^2 from t = 0 to 0.3 s, then 0 from 0.301 s: while it ramps the
  // error e = v_ref - v obeys e' = a - e / tau, e(0) = 0, so
  // v = v0 + a t - a tau (1 - exp(-t / tau)) (steady lag a tau); after the
  // ramp's end e decays as exp(-t / tau), the response to a speed step.
  const double tau = 0.01, a = 1.0, v0 = 0.1;
  const Scenario sc = FlatServoRun(GetParam(), tau, AccelerationProfile({{0.0, a}, {0.3, a}, {0.301, 0.0}}), 0.5);
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_TRUE(r.events.empty() || ToString(r.events.front()) != "front_liftoff");
  int ramp = 0, decay = 0;
  const Sample* after_end = nullptr;
  for (const Sample& s : r.trajectory) {
    if (s.t_s <= 0.3) {
      const double closed = v0 + a * s.t_s - a * tau * (1.0 - std::exp(-s.t_s / tau));
      EXPECT_NEAR(s.speed_mps, closed, 1e-7) << s.t_s;
      // The drive force at the rim is the servo's: (M + m) (v_ref - v) / tau.
      const double m_total = sc.robot.mass_kg + sc.slider.mass_kg;
      EXPECT_NEAR(s.traction_n, m_total * (v0 + a * s.t_s - s.speed_mps) / tau, 1e-4) << s.t_s;
      ++ramp;
    } else if (s.t_s >= 0.302) {
      if (after_end == nullptr) {
        after_end = &s;
        continue;
      }
      const double v_ref = v0 + a * 0.3 + 0.5 * a * 0.001;
      const double e0 = v_ref - after_end->speed_mps;
      EXPECT_NEAR(v_ref - s.speed_mps, e0 * std::exp(-(s.t_s - after_end->t_s) / tau), 1e-7) << s.t_s;
      ++decay;
    }
  }
  EXPECT_GT(ramp, 100);
  EXPECT_GT(decay, 50);
  // At the end the servo has caught its reference.
  EXPECT_NEAR(r.trajectory.back().speed_mps, v0 + a * 0.3005, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Drives, ServoOnFlatGround,
                         ::testing::Values(DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll));

TEST(DriveServo, TheReferenceIsMujocosRunningClampAtZero) {
  // 0.4 m/s, -1 m/s^2 for 1 s, then +2 m/s^2: the reference falls to 0 at
  // 0.4 s, stays there to 1 s (never below) and rises from 0 after.
  Scenario sc = FlatServoRun(DriveLayout::kRear, 0.005,
                             AccelerationProfile({{0.0, -1.0}, {1.0, -1.0}, {1.001, 2.0}}), 1.5);
  sc.start_speed_mps = 0.4;
  const RigidRun run(sc);
  EXPECT_DOUBLE_EQ(run.ServoReference(0.0), 0.4);
  EXPECT_NEAR(run.ServoReference(0.2), 0.2, 1e-12);
  EXPECT_NEAR(run.ServoReference(0.4), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(run.ServoReference(0.7), 0.0);
  EXPECT_DOUBLE_EQ(run.ServoReference(1.0), 0.0);
  // Rising from the least value (-0.6 at the ramp's zero, 1 + 1/3 ms): 0 + the velocity change since then.
  const double tz = 1.0 + 0.001 / 3.0;
  const double w = [&](double t) { return 0.4 + sc.profile.VelocityChange(t); }(1.2);
  EXPECT_NEAR(run.ServoReference(1.2), w - (0.4 + sc.profile.VelocityChange(tz)), 1e-12);
  EXPECT_NEAR(run.ServoReference(1.2), 2.0 * (1.2 - 1.001) + 0.5 * 0.001 * (2.0 - 0.0) * (2.0 / 3.0), 1e-9);
  // Without the servo there is no reference.
  Scenario ideal = sc;
  ideal.drivetrain.servo_time_constant_s.reset();
  EXPECT_EQ(RigidRun(ideal).ServoReference(0.2), 0.0);
  // The whole run: the robot slows to (nearly) rest, never runs backwards, and accelerates again.
  const Result r = Simulate(sc);
  double least = 1.0;
  for (const Sample& s : r.trajectory) least = std::min(least, s.speed_mps);
  EXPECT_GT(least, -1e-9);
  EXPECT_NEAR(r.trajectory.back().speed_mps, run.ServoReference(r.trajectory.back().t_s) - 2.0 * 0.005, 1e-4);
}

TEST(DriveServo, WithATorqueLimitTheServosTorqueIsClippedToTheMotorsLine) {
  // A speed step the motor cannot give at once: the servo asks (M + m) r
  // (v_ref - v) / tau, the motor's line T_s (1 - omega / W_f) caps it; no
  // saturation events (the clip is inside the solve), torque_margin < 0.
  Scenario sc = FlatServoRun(DriveLayout::kRear, 0.005, AccelerationProfile({{0.0, 20.0}, {0.1, 20.0}, {0.101, 0.0}}),
                             1.2);
  sc.drivetrain.gear_ratio = 10.0;
  sc.drivetrain.stall_torque_nm = 0.05;
  sc.drivetrain.free_speed_radps = 2000.0;
  const Result r = Simulate(sc);
  const RigidModel model(sc);
  const double rr = model.wheel_radius, T = 0.5, w_free = 200.0;
  for (const Event& e : r.events) EXPECT_NE(ToString(e), "motor_saturated");
  int clipped = 0;
  for (const Sample& s : r.trajectory) {
    const double line = T * (1.0 - s.rear_wheel_speed_radps / w_free);
    EXPECT_LE(s.rear_torque_nm, line + 1e-9) << s.t_s;
    if (std::abs(s.rear_torque_nm - line) < 1e-9) ++clipped;
    EXPECT_NEAR(s.rear_wheel_speed_radps, s.speed_mps / rr, 1e-9);
  }
  EXPECT_GT(clipped, 10);
  ASSERT_TRUE(r.margins.torque_margin_nm.has_value());
  EXPECT_LT(*r.margins.torque_margin_nm, 0.0);
  // The servo then catches its reference: 0.1 + 20 x 0.1005 m/s.
  EXPECT_NEAR(r.trajectory.back().speed_mps, 0.1 + 20.0 * 0.1005, 1e-3);
}

TEST(DriveServo, EachTyrePassesItsServosForceOnlyAsFarAsFrictionAllows) {
  // Rear drive, mu 0.2, the reference running away at 5 m/s^2: the servo
  // asks far more than the rear tyre can pass, so the axle accelerates at
  // mu N_rear / (M + m) (the loads of the moment balance at that
  // acceleration), and the friction need is mu exactly, not beyond.
  Scenario sc = FlatServoRun(DriveLayout::kRear, 0.005, AccelerationProfile({{0.0, 5.0}}), 0.3);
  sc.robot.tire_friction = 0.2;
  const Result r = Simulate(sc);
  ASSERT_GT(r.trajectory.size(), 20u);
  EXPECT_DOUBLE_EQ(r.peaks.friction_required_max, 0.2);
  EXPECT_EQ(r.margins.traction_margin, 0.0);
  const Sample& a = r.trajectory[r.trajectory.size() / 2];
  const Sample& b = r.trajectory.back();
  const double accel = (b.speed_mps - a.speed_mps) / (b.t_s - a.t_s);
  EXPECT_NEAR(b.traction_n, 0.2 * b.rear_load_n, 1e-9 * b.rear_load_n);
  EXPECT_NEAR(accel, b.traction_n / (sc.robot.mass_kg + sc.slider.mass_kg), 1e-6);
  EXPECT_LT(accel, 2.0);
}

TEST(DriveServo, WithAllWheelDriveTheFrontsShareFadesOutBeforeItsLiftOff) {
  // All-wheel drive, a ramp of the profile past the wheelie: the front's
  // servo passes at most mu N_front, so the drive force is continuous through
  // the front's lift-off (where that axle's servo drops out) and the lift-off
  // is one clean event, no inconsistent contact set.
  Scenario sc = FlatServoRun(DriveLayout::kAll, 0.005, AccelerationProfile({{0.0, 0.0}, {1.0, 12.0}}), 0.9);
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(ToString(r.events.front()), "front_liftoff");
  for (const Warning& w : r.warnings) EXPECT_NE(w.kind, WarningKind::kNoConsistentContactSet) << w.message;
  const double t_lift = r.events.front().t_s;
  // The drive force at the samples around the lift-off (2 ms apart) changes smoothly.
  const Sample* before = nullptr;
  const Sample* after = nullptr;
  for (const Sample& s : r.trajectory) {
    if (s.t_s < t_lift) before = &s;
    if (s.t_s > t_lift && after == nullptr) after = &s;
  }
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  EXPECT_NEAR(after->traction_n, before->traction_n, 0.02 * std::abs(before->traction_n));
  EXPECT_NEAR(before->front_load_n, 0.0, 0.05 * before->rear_load_n);
}

TEST(DriveServo, TheEnergyBalanceHoldsThroughAClimbWithTheSliderFree) {
  Scenario sc = LoadScenarioToml(std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / "climbing.toml");
  sc.drivetrain.servo_time_constant_s = 0.005;
  sc.simulation.sample_rate_hz = 200.0;
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
  // All-wheel drive through lift-offs, corner landings and the top: each axle's
  // own servo force, capped by its tyre, leaves a consistent contact set at every event.
  for (const Warning& w : r.warnings) EXPECT_NE(w.kind, WarningKind::kNoConsistentContactSet) << w.message;
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.message;
  const double e0 = r.trajectory.front().energy_j - r.trajectory.front().drive_work_j + r.trajectory.front().dissipated_j;
  for (const Sample& s : r.trajectory)
    EXPECT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, e0, 1e-5) << s.t_s;
}

TEST(DriveServo, WhereTheModeSaysTheRhsReadsNoPositionTheServosRhsReadsNone) {
  // The sensitivities' step Jacobians skip the columns of f_y that
  // RhsReadsPosition says are not read (core/sensitivity/rhs_structure.hpp):
  // the servo's force reads the axles' horizontal speeds only, so moving X or
  // Z changes no bit of f at any recorded step point of a servo climb's
  // flat-contact modes.
  Scenario sc = LoadScenarioToml(std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / "climbing.toml");
  sc.drivetrain.servo_time_constant_s = 0.005;
  sc.simulation.sample_rate_hz = 0;
  RigidRun recorded(sc);
  RunRecording rec;
  RecordRun(recorded, rec);
  RigidRun run(sc);
  long checked = 0;
  for (const RecordedNode& n : rec.nodes) {
    if (RhsReadsPosition(n.post.mode)) continue;
    run.RestoreState(n.post);
    for (std::size_t j = 0; j < n.steps.size(); ++j) {
      const double t = n.steps[j];
      const StateVector& y = n.step_y[j];
      StateVector f{};
      if (run.Rhs(t, y.data(), f.data()) != 0) continue;
      for (int c : {kIx, kIz}) {
        StateVector yp = y, fp{};
        yp[c] += 1e-2;
        ASSERT_EQ(run.Rhs(t, yp.data(), fp.data()), 0);
        ASSERT_EQ(fp, f) << "t = " << t << ", y[" << c << "] moved";
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(DriveServo, TheRightHandSideReadsTimeBeyondTheDriveAcceleration) {
  Scenario sc = FlatServoRun(DriveLayout::kRear, 0.005, AccelerationProfile({{0.0, 1.0}}), 0.1);
  RigidRun servo(sc);
  servo.Initialise();
  EXPECT_FALSE(servo.RhsReadsTimeOnlyThroughAccel());
  sc.drivetrain.servo_time_constant_s.reset();
  RigidRun ideal(sc);
  ideal.Initialise();
  EXPECT_TRUE(ideal.RhsReadsTimeOnlyThroughAccel());
}

}  // namespace
}  // namespace stepsynth
