// Tyre slip on flat ground (robot.traction = "slip", core/model/tyre_slip.hpp):
// closed forms for the sliding acceleration and the times of the stick/slip
// events, the energy balance through them, and the default left unchanged.
#include "core/model/tyre_slip.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

const Event* FirstEvent(const Result& r, const std::string& kind) {
  for (const Event& e : r.events)
    if (ToString(e) == kind) return &e;
  return nullptr;
}

/// Level ground, rigid body (slider locked), mu = 0.3, and a ramp of the
/// commanded acceleration (2 m/s^3) to 3 m/s^2 at 1.5 s, then no drive: far
/// above what friction gives, far below the wheelie threshold (~7 m/s^2).
Scenario SlipRamp(DriveLayout drive, Traction traction) {
  Scenario sc = testing::LevelCruise(0.2);
  sc.slider.locked = true;
  sc.robot.drive = drive;
  sc.robot.tire_friction = 0.3;
  sc.robot.traction = traction;
  sc.profile = AccelerationProfile({{0.0, 0.0}, {1.5, 3.0}, {1.501, 0.0}});
  sc.simulation.duration_s = 4.0;
  sc.simulation.sample_rate_hz = 100.0;
  return sc;
}

/// System COG ahead of the rear contact and above the ground (m).
struct Cog {
  double x, z;
};
Cog SystemCog(const Scenario& sc) {
  const double M = sc.robot.mass_kg, m = sc.slider.mass_kg;
  return {(M * sc.robot.cog_x_m + m * sc.slider.rest_m) / (M + m),
          (M * sc.robot.cog_y_m + m * sc.slider.height_m) / (M + m) + sc.robot.wheel_radius_m};
}

/// The sliding acceleration of a rigid robot on both wheels: F = mu N_driven
/// with the loads of the moment balance about the rear contact,
/// N_front L = M_t (g x - a z): rear drive a = mu g (L - x) / (L - mu z),
/// front drive a = mu g x / (L + mu z).
double SlidingAccel(const Scenario& sc) {
  const Cog c = SystemCog(sc);
  const double mu = sc.robot.tire_friction, L = sc.robot.wheelbase_m, g = kGravity;
  return sc.robot.drive == DriveLayout::kRear ? mu * g * (L - c.x) / (L - mu * c.z) : mu * g * c.x / (L + mu * c.z);
}

void ExpectSlipClosedForm(DriveLayout drive, const char* side) {
  const Scenario sc = SlipRamp(drive, Traction::kSlip);
  const Result r = Simulate(sc);
  const double a_slip = SlidingAccel(sc);
  const double k = 2.0;  // ramp rate, m/s^3
  const Event* start = FirstEvent(r, std::string(side) + "_slip_start");
  ASSERT_NE(start, nullptr) << r.message;
  // Rolling, the friction need F / N reaches mu where a(t) = a_slip.
  EXPECT_NEAR(start->t_s, a_slip / k, 1e-6);
  EXPECT_EQ(start->to.slip, Slip::kBackward);  // the rims spin ahead of the axle
  // While slipping the axle accelerates at a_slip whatever the profile does.
  const double t_start = start->t_s, v_start = sc.start_speed_mps + 0.5 * k * t_start * t_start;
  const double rim_final = sc.start_speed_mps + sc.profile.VelocityChange(10.0);
  const double t_end_expected = t_start + (rim_final - v_start) / a_slip;
  for (const Sample& s : r.trajectory) {
    if (s.t_s <= t_start + 1e-3 || s.t_s >= t_end_expected - 1e-3) continue;
    EXPECT_NEAR(s.speed_mps, v_start + a_slip * (s.t_s - t_start), 1e-6) << "t = " << s.t_s;
  }
  // It rolls again when the axle has caught up with its rims (at the profile's final speed).
  const Event* end = FirstEvent(r, std::string(side) + "_slip_end");
  ASSERT_NE(end, nullptr);
  EXPECT_NEAR(end->t_s, t_end_expected, 1e-6);
  EXPECT_EQ(end->to.slip, Slip::kNone);
  EXPECT_NEAR(r.trajectory.back().speed_mps, rim_final, 1e-6);
  EXPECT_EQ(r.outcome, Outcome::kTimeout) << r.message;  // no step to climb
}

TEST(TyreSlip, RearDriveSlidesAtTheClosedFormAccelerationAndStopsSlippingOnTime) {
  ExpectSlipClosedForm(DriveLayout::kRear, "rear");
}

TEST(TyreSlip, FrontDriveSlidesAtTheClosedFormAccelerationAndStopsSlippingOnTime) {
  ExpectSlipClosedForm(DriveLayout::kFront, "front");
}

TEST(TyreSlip, EnergyBalanceHoldsThroughSlipWithTheSliderFree) {
  Scenario sc = SlipRamp(DriveLayout::kRear, Traction::kSlip);
  sc.slider.locked = false;
  sc.slider.damping_nspm = 1.0;
  sc.slider.rail_friction = 0.005;
  const Result r = Simulate(sc);
  ASSERT_NE(FirstEvent(r, "rear_slip_start"), nullptr);
  ASSERT_NE(FirstEvent(r, "rear_slip_end"), nullptr);
  const Sample& s0 = r.trajectory.front();
  const double e0 = s0.energy_j - s0.drive_work_j + s0.dissipated_j;
  for (const Sample& s : r.trajectory)
    EXPECT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, e0, 1e-6) << "t = " << s.t_s;
  // Slip loses energy: more than the slider's damper and rail friction alone.
  Scenario rolling = sc;
  rolling.robot.traction = Traction::kRolling;
  const Result rr = Simulate(rolling);
  EXPECT_GT(r.trajectory.back().dissipated_j, rr.trajectory.back().dissipated_j + 0.1);
}

TEST(TyreSlip, RollingDefaultObeysTheProfileAndOnlyReportsTheMargin) {
  const Scenario sc = SlipRamp(DriveLayout::kRear, Traction::kRolling);
  EXPECT_EQ(Scenario().robot.traction, Traction::kRolling);
  const Result r = Simulate(sc);
  EXPECT_EQ(FirstEvent(r, "rear_slip_start"), nullptr);
  EXPECT_NEAR(r.trajectory.back().speed_mps, sc.start_speed_mps + sc.profile.VelocityChange(10.0), 1e-6);
  EXPECT_LT(r.margins.traction_margin, 0.0);
}

TEST(TyreSlip, HardBrakeSlidesFromTheStartUntilTheBrakeHolds) {
  Scenario sc = SlipRamp(DriveLayout::kRear, Traction::kSlip);
  sc.start_speed_mps = 1.0;
  sc.profile = AccelerationProfile({{0.0, -2.0}});  // beyond friction, short of a stoppie
  const Result r = Simulate(sc);
  const Event* start = FirstEvent(r, "rear_slip_start");
  ASSERT_NE(start, nullptr);
  EXPECT_DOUBLE_EQ(start->t_s, 0.0);
  EXPECT_EQ(start->to.slip, Slip::kForward);  // the axle runs ahead of its braked rims
  // Braking through the rear: N_front L = M_t (g x - a z) with a < 0, F = -mu N_rear.
  const Cog c = SystemCog(sc);
  const double mu = sc.robot.tire_friction, L = sc.robot.wheelbase_m;
  const double decel = mu * kGravity * (L - c.x) / (L + mu * c.z);
  const Event* hold = FirstEvent(r, "brake_hold");
  ASSERT_NE(hold, nullptr);
  EXPECT_NEAR(hold->t_s, sc.start_speed_mps / decel, 1e-6);
  EXPECT_EQ(r.outcome, Outcome::kStalled) << r.message;
}

TEST(TyreSlip, SlipDirectionsAndApplicability) {
  Scenario sc = SlipRamp(DriveLayout::kRear, Traction::kSlip);
  const RigidModel model(sc);
  Phase both;
  EXPECT_TRUE(TyreSlipApplies(model, both));
  Phase front_only = both;
  front_only.rear = Surface::kNone;  // the driven rear is in the air
  EXPECT_FALSE(TyreSlipApplies(model, front_only));
  Phase skid = both;
  skid.skid = Skid::kRear;
  EXPECT_FALSE(TyreSlipApplies(model, skid));
  sc.robot.traction = Traction::kRolling;
  EXPECT_FALSE(TyreSlipApplies(RigidModel(sc), both));
  Dynamics pushing;
  pushing.traction = 2.0;
  EXPECT_EQ(SlipFor(pushing), Slip::kBackward);
  Dynamics braking;
  braking.traction = -2.0;
  EXPECT_EQ(SlipFor(braking), Slip::kForward);
  EXPECT_EQ(SlipOfVelocity(1e-3, 1e-9), Slip::kForward);
  EXPECT_EQ(SlipOfVelocity(-1e-3, 1e-9), Slip::kBackward);
  EXPECT_EQ(SlipOfVelocity(1e-12, 1e-9), Slip::kNone);
  Dynamics d;
  d.rear_load = 10.0, d.front_load = 5.0, d.traction = 2.0;
  EXPECT_DOUBLE_EQ(TractionReserve(model, both, d), 0.3 * 10.0 - 2.0);
}

// With a wheel on the step's corner or face the flat driven wheel slips
// (its own load and force decide); a driven wheel on the step has its own
// slide (CornerSlip), and the foot's tyres slide by construction.
TEST(TyreSlip, WithAWheelOnTheStepTheFlatDrivenWheelSlips) {
  Scenario sc = SlipRamp(DriveLayout::kRear, Traction::kSlip);
  const RigidModel rear(sc);
  const Phase ground_corner{Surface::kGround, Surface::kCorner};
  const Phase corner_top{Surface::kCorner, Surface::kTop};
  const Phase ground_face{Surface::kGround, Surface::kFace};
  const Phase foot_ground{Surface::kGround, Surface::kFoot};
  EXPECT_TRUE(TyreSlipApplies(rear, ground_corner));
  EXPECT_TRUE(TyreSlipApplies(rear, ground_face));
  EXPECT_FALSE(TyreSlipApplies(rear, corner_top));  // the driven rear is the corner wheel
  EXPECT_FALSE(TyreSlipApplies(rear, foot_ground));
  EXPECT_EQ(FlatDrivenWheel(rear, ground_corner), 0);
  EXPECT_EQ(FlatDrivenWheel(rear, corner_top), -1);
  sc.robot.drive = DriveLayout::kFront;
  const RigidModel front(sc);
  EXPECT_TRUE(TyreSlipApplies(front, corner_top));
  EXPECT_FALSE(TyreSlipApplies(front, ground_corner));
  EXPECT_EQ(FlatDrivenWheel(front, corner_top), 1);
  sc.robot.traction = Traction::kRolling;
  EXPECT_FALSE(TyreSlipApplies(RigidModel(sc), corner_top));
  // Only the flat wheel's load and force count, not the step wheel's slide.
  Dynamics d;
  d.rear_load = 4.0, d.front_load = 10.0, d.rear_traction = -3.0, d.front_traction = 1.0, d.traction = -2.0;
  EXPECT_DOUBLE_EQ(TractionReserve(front, corner_top, d), 0.3 * 10.0 - 1.0);
  EXPECT_EQ(SlipFor(front, corner_top, d), Slip::kBackward);  // the front pushes: wheelspin
  EXPECT_EQ(SlipFor(d), Slip::kForward);                      // by the sum it would brake
  // The axle whose slip counts is the flat driven one.
  StateVector y{};
  y[0] = 0.0, y[1] = 0.05, y[2] = 0.2, y[4] = 0.4, y[6] = -1.0;  // X, Z, theta, X', theta'
  const BothWheels w = ComputeWheels(front, Pivot::kRear, y.data());
  EXPECT_DOUBLE_EQ(DrivenAxleSpeed(front, corner_top, Pivot::kRear, y.data()), w.front.vx);
  EXPECT_NE(w.front.vx, w.rear.vx);
}

}  // namespace
}  // namespace stepsynth
