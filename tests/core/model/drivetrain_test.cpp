// Specification of the drivetrain's physics (core/model/drivetrain.hpp and the
// rolling terms of core/model/rigid_model.cpp; docs/model.md section 10):
// closed forms of a rigid robot with spinning wheels and a geared rotor.
#include "core/model/drivetrain.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"

namespace stepsynth {
namespace {

/// The thesis's final robot (the Scenario defaults), slider locked, with a
/// drivetrain whose terms are far above round-off: I_w = 2e-4 kg m^2 per
/// axle, G = 12, I_rotor = 1e-6 kg m^2 (G^2 I_rotor = 1.44e-4 kg m^2).
constexpr double kWheelInertia = 2e-4, kGear = 12.0, kRotor = 1e-6;

Scenario Robot(DriveLayout drive = DriveLayout::kRear) {
  Scenario sc;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.slider.locked = true;
  sc.robot.drive = drive;
  sc.drivetrain.wheel_inertia_kgm2 = kWheelInertia;
  sc.drivetrain.gear_ratio = kGear;
  sc.drivetrain.rotor_inertia_kgm2 = kRotor;
  return sc;
}

Phase BothDownLocked() {
  Phase p;
  p.slider = SliderState::kLocked;
  return p;
}

/// The rolling mass the drive moves: M + m + (2 I_w + G^2 I_rotor) / r^2 (one motor, two axles of wheels).
double RollingMass(const RigidModel& m, int motors = 1) {
  const double r = m.wheel_radius;
  return m.total_mass + (2.0 * kWheelInertia + motors * kGear * kGear * kRotor) / (r * r);
}

TEST(Drivetrain, TheIdealDrivePushesTheWheelsAndRotorsInertiaToo) {
  // The profile is followed; the force it takes grows by the rolling inertia.
  const Scenario sc = Robot();
  const RigidModel model(sc);
  const double y[kStateSize] = {0, model.wheel_radius, 0, 0, 0.7, 0, 0, 0, 0, 0};
  const double a = 1.3;
  const Dynamics d = SolveDynamics(model, BothDownLocked(), Pivot::kRear, a, y);
  EXPECT_DOUBLE_EQ(d.qdd(0), a);
  EXPECT_NEAR(d.traction, RollingMass(model) * a, 1e-9);
  EXPECT_NEAR(d.rear_load + d.front_load, model.total_mass * kGravity, 1e-9);
}

TEST(Drivetrain, FlatGroundAccelerationUnderTheMotorsTorqueIsTheClosedForm) {
  // Saturated at the stall torque (no free speed): a = G tau_stall / (r m_roll).
  Scenario sc = Robot();
  sc.drivetrain.stall_torque_nm = 0.02;
  const RigidModel model(sc);
  Phase p = BothDownLocked();
  p.saturation = Saturation::kForward;
  const double y[kStateSize] = {0, model.wheel_radius, 0, 0, 0.4, 0, 0, 0, 0, 0};
  const Dynamics d = SolveDynamics(model, p, Pivot::kRear, 50.0, y);  // the profile's 50 m/s^2 is not followed
  const double a = kGear * 0.02 / (model.wheel_radius * RollingMass(model));
  EXPECT_NEAR(d.qdd(0), a, 1e-12 * a);
  EXPECT_NEAR(DriveTorque(model, d), kGear * 0.02, 1e-12);
  // Without the inertia the same torque accelerates faster: the term is real.
  Scenario massless = sc;
  massless.drivetrain.wheel_inertia_kgm2 = 0.0;
  massless.drivetrain.rotor_inertia_kgm2 = 0.0;
  const Dynamics d0 = SolveDynamics(RigidModel(massless), p, Pivot::kRear, 50.0, y);
  EXPECT_NEAR(d0.qdd(0), kGear * 0.02 / (model.wheel_radius * model.total_mass), 1e-12);
  EXPECT_GT(d0.qdd(0), 1.05 * d.qdd(0));
}

TEST(Drivetrain, TheTorqueFallsAlongTheMotorLineWithTheWheelSpeed) {
  Scenario sc = Robot(DriveLayout::kAll);
  sc.drivetrain.stall_torque_nm = 0.03;
  sc.drivetrain.free_speed_radps = 1500.0;
  const RigidModel model(sc);
  Phase p = BothDownLocked();
  p.saturation = Saturation::kForward;
  const double v = 0.9, r = model.wheel_radius;
  const double y[kStateSize] = {0, r, 0, 0, v, 0, 0, 0, 0, 0};
  const double omega = v / r, per_axle = kGear * 0.03 * (1.0 - omega / (1500.0 / kGear));
  EXPECT_NEAR(WheelSpeed(model, Pivot::kRear, y, 0), omega, 1e-12);
  EXPECT_NEAR(MotorWindow(model, p, Pivot::kRear, y).forward_nm, 2.0 * per_axle, 1e-12);
  const Dynamics d = SolveDynamics(model, p, Pivot::kRear, 50.0, y);
  EXPECT_NEAR(d.qdd(0), 2.0 * per_axle / (r * RollingMass(model, 2)), 1e-12);
}

TEST(Drivetrain, TheWindowIsTheTorqueSpeedLineCappedByTheCurrentLimit) {
  Scenario sc = Robot();
  sc.drivetrain.stall_torque_nm = 0.5;
  sc.drivetrain.free_speed_radps = 1200.0;
  sc.drivetrain.current_limit_a = 20.0;
  sc.drivetrain.torque_constant_nmpa = 0.005;  // 0.1 N m at the shaft, below the stall torque
  const RigidModel model(sc);
  const double wf = 1200.0 / kGear;
  TorqueWindow w = AxleTorqueWindow(model, 0.0);
  EXPECT_DOUBLE_EQ(w.forward_nm, kGear * 0.1);
  EXPECT_DOUBLE_EQ(w.backward_nm, -kGear * 0.1);
  w = AxleTorqueWindow(model, 0.9 * wf);  // near the free speed the line is below the current cap
  EXPECT_NEAR(w.forward_nm, kGear * 0.5 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(w.backward_nm, -kGear * 0.1);
  w = AxleTorqueWindow(model, 1.2 * wf);  // beyond it, full forward voltage brakes
  EXPECT_LT(w.forward_nm, 0.0);
  EXPECT_NEAR(w.forward_nm, kGear * 0.5 * -0.2, 1e-12);
}

TEST(Drivetrain, TheReactionTorqueLowersTheWheelieAccelerationAndRaisesItsTorque) {
  // Moment balance about the rear contact: L N_front = m_t g x - a (m_t (z + r) + (2 I_w + G I_rotor) / r)
  // (the wheels and the rotor spin up with the axle; their angular momentum
  // about the contact changes with it). The front lifts at
  //   a* = m_t g x / (m_t (z + r) + (2 I_w + G I_rotor) / r),
  // below the massless g x / (z + r), and it takes the torque
  //   r F = (r m_t + (2 I_w + G^2 I_rotor) / r) a*, above the massless one.
  const Scenario sc = Robot();
  const RigidModel model(sc);
  const double Mt = model.total_mass, r = model.wheel_radius;
  const double x = (model.base_mass * model.cog_x + model.slider_mass * model.slider_rest) / Mt;
  const double z = (model.base_mass * model.cog_y + model.slider_mass * model.slider_height) / Mt;
  const double spin = (2.0 * kWheelInertia + kGear * kRotor) / r;
  const double a_star = Mt * kGravity * x / (Mt * (z + r) + spin);
  const double a_classic = kGravity * x / (z + r);
  const double y[kStateSize] = {0, r, 0, 0, 0.5, 0, 0, 0, 0, 0};
  const Dynamics at = SolveDynamics(model, BothDownLocked(), Pivot::kRear, a_star, y);
  EXPECT_NEAR(at.front_load, 0.0, 1e-9);
  EXPECT_GT(SolveDynamics(model, BothDownLocked(), Pivot::kRear, 0.99 * a_star, y).front_load, 0.0);
  EXPECT_LT(SolveDynamics(model, BothDownLocked(), Pivot::kRear, 1.01 * a_star, y).front_load, 0.0);
  EXPECT_LT(a_star, 0.99 * a_classic);
  const double torque_star = (r * Mt + (2.0 * kWheelInertia + kGear * kGear * kRotor) / r) * a_star;
  EXPECT_NEAR(DriveTorque(model, at), torque_star, 1e-9);
  EXPECT_GT(torque_star, 1.01 * r * Mt * a_classic);
}

/// E at y.
double Energy(const RigidModel& m, Pivot p, const double* y) { return MechanicalEnergy(m, p, y); }

TEST(Drivetrain, TheSpinTermsAreLagrangesEquationsEnergyIsConservedInFreeMotion) {
  // Airborne with the slider free, no spring, damper or friction: E is a
  // constant of the motion, so dE/dt = dE/dq q' + dE/dq' q'' = 0 with the
  // solved q'' (tests the mass matrix and the bias terms of the other axle's
  // pitch-dependent rolling row), and the mass matrix stays positive definite.
  Scenario sc = Robot(DriveLayout::kAll);
  sc.slider.locked = false;
  sc.slider.stiffness_npm = 0.0;
  sc.slider.damping_nspm = 0.0;
  sc.slider.rail_friction = 0.0;
  const RigidModel model(sc);
  Phase air;
  air.rear = air.front = Surface::kNone;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Pivot pivot = trial % 2 ? Pivot::kFront : Pivot::kRear;
    double y[kStateSize] = {u(rng), 0.1 + 0.05 * u(rng), 0.6 * u(rng), 0.05 * u(rng),
                            u(rng), u(rng), 3.0 * u(rng), u(rng), 0, 0};
    const Dynamics d = SolveDynamics(model, air, pivot, 0.0, y);
    ASSERT_TRUE(d.ok);
    double rate = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      double yp[kStateSize], ym[kStateSize];
      std::copy(y, y + kStateSize, yp), std::copy(y, y + kStateSize, ym);
      yp[i] += h, ym[i] -= h;
      rate += (Energy(model, pivot, yp) - Energy(model, pivot, ym)) / (2 * h) * y[4 + i];
      std::copy(y, y + kStateSize, yp), std::copy(y, y + kStateSize, ym);
      yp[4 + i] += h, ym[4 + i] -= h;
      rate += (Energy(model, pivot, yp) - Energy(model, pivot, ym)) / (2 * h) * d.qdd(i);
    }
    EXPECT_NEAR(rate, 0.0, 1e-6) << "trial " << trial;
    const Eigen::Matrix4d mass = ComputeMassMatrixAndBias(model, pivot, y).mass;
    EXPECT_GT(mass.llt().matrixL().toDenseMatrix().diagonal().minCoeff(), 0.0);
  }
}

TEST(Drivetrain, TheSpinEnergyIsTheWheelsAndTheRotorsAtTheirRollingRates) {
  const Scenario sc = Robot();
  Scenario ideal = sc;
  ideal.drivetrain = Drivetrain{};
  const RigidModel model(sc), plain(ideal);
  const double r = model.wheel_radius, L = model.wheelbase;
  const double th = 0.3, thd = -1.7, v = 0.8;
  const double y[kStateSize] = {0.1, r, th, 0.01, v, 0.2, thd, 0.1, 0, 0};
  const double v_front = v - L * std::sin(th) * thd;
  const double rotor_rate = thd + kGear * (-v / r - thd);  // rear motor, fixed to the body
  const double spin = 0.5 * kWheelInertia * (v * v + v_front * v_front) / (r * r) + 0.5 * kRotor * rotor_rate * rotor_rate;
  EXPECT_NEAR(Energy(model, Pivot::kRear, y) - Energy(plain, Pivot::kRear, y), spin, 1e-12);
}

}  // namespace
}  // namespace stepsynth
