// The drivetrain in whole runs (core/sim/rigid_motor_resets.cpp, the
// motor-limit entries of the guard table; docs/model.md section 10): a motor
// that never reaches its limit changes nothing, bit for bit; one that does
// saturates, and the axle then accelerates along the motor's torque-speed line.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"

namespace stepsynth {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples";

/// Every number of two runs' trajectories, events and outcomes, compared with ==.
void ExpectSameRun(const Result& a, const Result& b, const std::string& what) {
  EXPECT_EQ(a.outcome, b.outcome) << what;
  EXPECT_EQ(a.end_time_s, b.end_time_s) << what;
  ASSERT_EQ(a.events.size(), b.events.size()) << what;
  for (size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << what << " event " << i;
    EXPECT_EQ(ToString(a.events[i]), ToString(b.events[i])) << what << " event " << i;
    EXPECT_TRUE(a.events[i].from == b.events[i].from && a.events[i].to == b.events[i].to) << what << " event " << i;
  }
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size()) << what;
  // The CSV writes every column in its round-trip exact form: equal text is equal doubles.
  EXPECT_EQ(TrajectoryCsv(a), TrajectoryCsv(b)) << what;
  EXPECT_EQ(a.margins.climb_margin_m, b.margins.climb_margin_m) << what;
  EXPECT_EQ(a.margins.tip_margin_rad, b.margins.tip_margin_rad) << what;
  EXPECT_EQ(a.margins.traction_margin, b.margins.traction_margin) << what;
  EXPECT_EQ(a.margins.travel_margin_m, b.margins.travel_margin_m) << what;
  EXPECT_EQ(a.solver.steps, b.solver.steps) << what;
}

class UnsaturatedMotor : public ::testing::TestWithParam<const char*> {};

TEST_P(UnsaturatedMotor, IsBitIdenticalToTheIdealDrive) {
  Scenario ideal = LoadScenarioToml(kExamples / GetParam());
  ideal.simulation.sample_rate_hz = 100.0;
  const Result base = Simulate(ideal);
  // A gear and a torque limit (at the motor) far above anything the profile
  // needs: the saturation guards apply throughout and never fire.
  Scenario limited = ideal;
  limited.drivetrain.gear_ratio = 7.5;
  limited.drivetrain.stall_torque_nm = 1e3;
  limited.drivetrain.free_speed_radps = 1e5;
  const Result run = Simulate(limited);
  ExpectSameRun(base, run, GetParam());
  ASSERT_TRUE(run.margins.torque_margin_nm.has_value());
  EXPECT_GT(*run.margins.torque_margin_nm, 0.0);
  EXPECT_FALSE(base.margins.torque_margin_nm.has_value());
  // An explicit table at its defaults is no table.
  Scenario defaults = ideal;
  defaults.drivetrain.gear_ratio = 3.0;  // with no rotor and no limit, the gear changes nothing
  ExpectSameRun(base, Simulate(defaults), std::string(GetParam()) + " (defaults)");
}

INSTANTIATE_TEST_SUITE_P(Examples, UnsaturatedMotor,
                         ::testing::Values("climbing.toml", "thesis_final.toml", "thesis_prelim.toml",
                                           "my_robot.toml", "optimum_0.5g_clock.toml"));

/// Flat ground, the slider locked, rear drive: the profile asks 20 m/s^2 for
/// 0.5 s, then coasts; the motor gives a fraction of that.
Scenario SaturatingRun(bool free_speed) {
  Scenario sc;
  sc.step.height_m = 0.0;
  sc.slider.locked = true;
  sc.start_speed_mps = 0.1;
  sc.profile = AccelerationProfile({{0.0, 20.0}, {0.5, 20.0}, {0.501, 0.0}});
  sc.simulation.duration_s = 1.0;
  sc.simulation.sample_rate_hz = 200.0;
  sc.drivetrain.gear_ratio = 10.0;
  sc.drivetrain.wheel_inertia_kgm2 = 1e-4;
  sc.drivetrain.rotor_inertia_kgm2 = 5e-7;
  sc.drivetrain.stall_torque_nm = 0.02;
  if (free_speed) sc.drivetrain.free_speed_radps = 2000.0;
  return sc;
}

TEST(MotorSaturation, TheAchievedAccelerationFollowsTheTorqueSpeedLine) {
  const Scenario sc = SaturatingRun(true);
  const Result r = Simulate(sc);
  const RigidModel model(sc);
  const double rr = model.wheel_radius, G = 10.0;
  const double m_roll = model.total_mass + (2.0 * 1e-4 + G * G * 5e-7) / (rr * rr);
  const double T = G * 0.02, v_free = rr * 2000.0 / G;
  // dv/dt = T (1 - v / v_free) / (r m_roll): v = v_free - (v_free - v0) exp(-t / tau).
  const double tau = rr * m_roll * v_free / T;
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(ToString(r.events.front()), "motor_saturated");
  EXPECT_EQ(r.events.front().t_s, 0.0);
  int checked = 0;
  for (const Sample& s : r.trajectory) {
    if (s.t_s > 0.5) break;
    EXPECT_NEAR(s.speed_mps, v_free - (v_free - 0.1) * std::exp(-s.t_s / tau), 1e-7) << s.t_s;
    EXPECT_NEAR(s.rear_torque_nm, T * (1.0 - s.speed_mps / v_free), 1e-9) << s.t_s;
    EXPECT_NEAR(s.rear_wheel_speed_radps, s.speed_mps / rr, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 90);
  // The profile ramps from 20 m/s^2 at 0.5 s to 0 at 0.501 s: it is
  // achievable again where a(t) meets the motor's acceleration at that speed,
  // t = 0.501 - 0.001 a_motor / 20; then the speed holds.
  const double v_end = v_free - (v_free - 0.1) * std::exp(-0.5 / tau);
  const double a_motor = T * (1.0 - v_end / v_free) / (rr * m_roll);
  bool unsaturated = false;
  for (const Event& e : r.events) {
    if (ToString(e) != "motor_unsaturated") continue;
    unsaturated = true;
    EXPECT_NEAR(e.t_s, 0.501 - 0.001 * a_motor / 20.0, 1e-7);
  }
  EXPECT_TRUE(unsaturated);
  EXPECT_NEAR(r.trajectory.back().speed_mps, r.trajectory[r.trajectory.size() - 10].speed_mps, 1e-9);
  // The margin: the profile's 20 m/s^2 needed far more torque than the motor had.
  ASSERT_TRUE(r.margins.torque_margin_nm.has_value());
  EXPECT_LT(*r.margins.torque_margin_nm, -(20.0 * m_roll * rr - T));
  EXPECT_EQ(r.WarningCount(WarningKind::kMotorSaturated), 1);
}

TEST(MotorSaturation, WithoutAFreeSpeedTheStallTorqueActsAtEverySpeedAndEnergyBalances) {
  const Scenario sc = SaturatingRun(false);
  const Result r = Simulate(sc);
  const RigidModel model(sc);
  const double rr = model.wheel_radius, G = 10.0;
  const double m_roll = model.total_mass + (2.0 * 1e-4 + G * G * 5e-7) / (rr * rr);
  const double a = G * 0.02 / (rr * m_roll);
  for (const Sample& s : r.trajectory) {
    if (s.t_s > 0.5) break;
    EXPECT_NEAR(s.speed_mps, 0.1 + a * s.t_s, 1e-9) << s.t_s;
  }
  // The motor's work is the kinetic energy it gave the robot, wheels and rotor
  // included (3.7 J; within the integrator's tolerance).
  for (const Sample& s : r.trajectory)
    EXPECT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, r.trajectory.front().energy_j, 1e-7) << s.t_s;
}

TEST(MotorSaturation, EnergyBalancesThroughAClimbWithSpinningWheelsAndAGearedRotor) {
  // E - W + D stays constant through impacts, lift-offs and saturation.
  Scenario sc = LoadScenarioToml(kExamples / "climbing.toml");
  sc.simulation.sample_rate_hz = 100.0;
  sc.drivetrain.wheel_mass_kg = 0.08;
  sc.drivetrain.gear_ratio = 8.0;
  sc.drivetrain.rotor_inertia_kgm2 = 2e-6;
  sc.drivetrain.stall_torque_nm = 0.1;
  sc.drivetrain.free_speed_radps = 2000.0;
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  const double e0 = r.trajectory.front().energy_j;
  for (const Sample& s : r.trajectory)
    EXPECT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, e0, 1e-6) << s.t_s;
}

}  // namespace
}  // namespace stepsynth
