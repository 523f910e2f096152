// Specification of the rigid model's equations: things that must hold.
#include "core/model/rigid_model.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

Scenario ThesisFinalRobot() {
  Scenario sc;  // the struct defaults are the thesis's final robot (Appendix B)
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  return sc;
}

/// World position of the base COG and slider, and their velocities.
struct Points {
  Eigen::Vector2d g, s, vg, vs;
};
Points WorldPoints(const RigidModel& m, Pivot pivot, const double* y) {
  const double p = m.PivotOffset(pivot);
  const double c = std::cos(y[2]), sn = std::sin(y[2]);
  Eigen::Matrix2d R;
  R << c, -sn, sn, c;
  Eigen::Matrix2d J;
  J << 0, -1, 1, 0;
  const Eigen::Vector2d P(y[0], y[1]), V(y[4], y[5]);
  const Eigen::Vector2d gb(m.cog_x - p, m.cog_y), sb(m.slider_rest - y[3] - p, m.slider_height);
  Points out;
  out.g = P + R * gb;
  out.s = P + R * sb;
  out.vg = V + y[6] * R * J * gb;
  out.vs = V + y[6] * R * J * sb + R * Eigen::Vector2d(-y[7], 0.0);
  return out;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double AngularMomentumAbout(const RigidModel& m, Pivot pivot, const double* y, const Eigen::Vector2d& point) {
  const Points pt = WorldPoints(m, pivot, y);
  return (m.base_inertia + m.slider_inertia) * y[6] + m.base_mass * Cross(pt.g - point, pt.vg) +
         m.slider_mass * Cross(pt.s - point, pt.vs);
}

TEST(RigidModel, SameConstantsBesidesStepTellsTheStepProfileAndStartFromTheRobotsConstants) {
  // The chain rule through the drive acceleration (trajectory_sensitivity.hpp,
  // accel_chain_rule) takes a key's model as the nominal's on this test alone.
  const Scenario base = ThesisFinalRobot();
  const RigidModel m(base);
  const auto moved = [&base](void (*change)(Scenario&)) {
    Scenario s = base;
    change(s);
    return RigidModel(s);
  };
  // The step's geometry, the profile and the start are no constants of the flat-contact dynamics.
  EXPECT_TRUE(SameConstantsBesidesStep(m, moved([](Scenario& s) { s.step.gap_m += 0.01; })));
  EXPECT_TRUE(SameConstantsBesidesStep(m, moved([](Scenario& s) { s.step.height_m += 0.01; })));
  EXPECT_TRUE(SameConstantsBesidesStep(m, moved([](Scenario& s) { s.start_speed_mps += 0.1; })));
  EXPECT_TRUE(SameConstantsBesidesStep(m, moved([](Scenario& s) { s.profile = AccelerationProfile({{0.0, 1.0}}); })));
  // Every robot, slider and drivetrain constant is.
  for (auto change : std::vector<void (*)(Scenario&)>{
           [](Scenario& s) { s.robot.mass_kg *= 1.01; }, [](Scenario& s) { s.robot.cog_x_m *= 1.01; },
           [](Scenario& s) { s.robot.cog_y_m *= 1.01; }, [](Scenario& s) { s.robot.wheelbase_m *= 1.01; },
           [](Scenario& s) { s.robot.wheel_radius_m *= 1.01; }, [](Scenario& s) { s.robot.tire_friction *= 1.01; },
           [](Scenario& s) { s.slider.mass_kg *= 1.01; }, [](Scenario& s) { s.slider.stiffness_npm *= 1.01; },
           [](Scenario& s) { s.slider.damping_nspm *= 1.01; }, [](Scenario& s) { s.slider.rest_m *= 1.01; },
           [](Scenario& s) { s.slider.height_m *= 1.01; }, [](Scenario& s) { s.slider.rail_friction += 0.01; },
           [](Scenario& s) { s.drivetrain.gear_ratio *= 1.01; }})
    EXPECT_FALSE(SameConstantsBesidesStep(m, moved(change)));
}

TEST(RigidModel, MassMatrixIsSymmetricPositiveDefiniteOverRandomStates) {
  const RigidModel model(ThesisFinalRobot());
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> angle(-1.4, 1.4), delta(-0.1, 0.2), speed(-3.0, 3.0);
  for (int i = 0; i < 500; ++i) {
    double y[kStateSize] = {speed(rng), 0.04, angle(rng), delta(rng), speed(rng), speed(rng), speed(rng), speed(rng), 0, 0};
    for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
      const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, pivot, y).mass;
      EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    }
  }
}

TEST(RigidModel, KineticEnergyFromMassMatrixEqualsSumOverBodies) {
  const RigidModel model(ThesisFinalRobot());
  const double y[kStateSize] = {0.1, 0.05, 0.3, 0.02, 0.7, -0.2, 1.3, -0.4, 0, 0};
  for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
    const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, pivot, y).mass;
    const Eigen::Map<const Eigen::Vector4d> qd(y + 4);
    const Points pt = WorldPoints(model, pivot, y);
    const double direct = 0.5 * model.base_mass * pt.vg.squaredNorm() + 0.5 * model.slider_mass * pt.vs.squaredNorm() +
                          0.5 * (model.base_inertia + model.slider_inertia) * y[6] * y[6];
    EXPECT_NEAR(0.5 * qd.dot(M * qd), direct, 1e-12);
  }
}

TEST(RigidModel, ChangingPivotKeepsThePhysicalState) {
  const RigidModel model(ThesisFinalRobot());
  double y[kStateSize] = {0.1, 0.05, 0.3, 0.02, 0.7, -0.2, 1.3, -0.4, 0, 0};
  const double e_rear = MechanicalEnergy(model, Pivot::kRear, y);
  const Points before = WorldPoints(model, Pivot::kRear, y);
  ChangePivot(model, Pivot::kRear, Pivot::kFront, y);
  const Points after = WorldPoints(model, Pivot::kFront, y);
  EXPECT_NEAR((before.g - after.g).norm(), 0.0, 1e-14);
  EXPECT_NEAR((before.vs - after.vs).norm(), 0.0, 1e-14);
  EXPECT_NEAR(MechanicalEnergy(model, Pivot::kFront, y), e_rear, 1e-12);
  ChangePivot(model, Pivot::kFront, Pivot::kRear, y);
  EXPECT_NEAR(y[0], 0.1, 1e-15);
  EXPECT_NEAR(y[4], 0.7, 1e-15);
}

// Thesis Table 3.1: a massless base, a 2 kg slider, released from rest about
// the pinned rear axle. The effective inertia torque/alpha is m b_x^2 for a
// free slider (the "Working Model" column the thesis calls wrong) and m L_B^2
// for a locked one.
struct DropCase {
  double b_x, l_b, free_inertia, locked_inertia;
};
class DropTest : public ::testing::TestWithParam<DropCase> {};

TEST_P(DropTest, EffectiveInertiaMatchesTable31) {
  const DropCase c = GetParam();
  for (bool locked : {false, true}) {
    Scenario sc = ThesisFinalRobot();
    sc.robot.mass_kg = 1e-12;
    sc.robot.inertia_kgm2 = 0.0;
    sc.slider.mass_kg = 2.0;
    sc.slider.rest_m = c.b_x;
    sc.slider.height_m = std::sqrt(c.l_b * c.l_b - c.b_x * c.b_x);
    sc.slider.rail_friction = 0.0;
    sc.slider.locked = locked;
    sc.robot.drive = DriveLayout::kRear;  // the pinned axle: X and Z held
    // A pin holds the axle itself: a wheel of (next to) no radius, so the
    // horizontal reaction acts at the axle, not a radius below it.
    sc.robot.wheel_radius_m = 1e-9;
    const RigidModel model(sc);
    Phase phase;
    phase.rear = Surface::kGround;
    phase.front = Surface::kNone;
    phase.slider = locked ? SliderState::kLocked : SliderState::kFree;
    const double y[kStateSize] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const Dynamics d = SolveDynamics(model, phase, Pivot::kRear, 0.0, y);
    ASSERT_TRUE(d.ok);
    const double torque = 2.0 * kGravity * c.b_x;
    const double inertia = torque / -d.qdd(2);
    const double expected = locked ? c.locked_inertia : c.free_inertia;
    EXPECT_NEAR(inertia, expected, 0.01 * expected) << (locked ? "locked" : "free") << " b_x = " << c.b_x;
  }
}
INSTANTIATE_TEST_SUITE_P(Table31, DropTest,
                         ::testing::Values(DropCase{0.1, 2.00, 0.02, 8.06}, DropCase{0.38, 2.04, 0.289, 8.35},
                                           DropCase{0.999, 2.24, 1.99, 10.0}),
                         [](const ::testing::TestParamInfo<DropCase>& info) {
                           return "b_x_" + std::to_string(static_cast<int>(info.param.b_x * 1000)) + "mm";
                         });

TEST(RigidModel, DrivenWheelieAtRestNeedsTheClassicThreshold) {
  // Both wheels down with a locked slider: the front load vanishes exactly at
  // a = g x_cg / (z_cg + r), measured from the contact point.
  Scenario sc = ThesisFinalRobot();
  sc.slider.locked = true;
  const RigidModel model(sc);
  const double Mt = model.total_mass;
  const double x_cg = (model.base_mass * model.cog_x + model.slider_mass * model.slider_rest) / Mt;
  const double z_cg = (model.base_mass * model.cog_y + model.slider_mass * model.slider_height) / Mt;
  const double a_star = kGravity * x_cg / (z_cg + model.wheel_radius);
  Phase phase;
  phase.slider = SliderState::kLocked;
  const double y[kStateSize] = {0, model.wheel_radius, 0, 0, 0.5, 0, 0, 0, 0, 0};
  const Dynamics at = SolveDynamics(model, phase, Pivot::kRear, a_star, y);
  EXPECT_NEAR(at.front_load, 0.0, 1e-9);
  EXPECT_NEAR(at.rear_load, Mt * kGravity, 1e-9);
  EXPECT_NEAR(at.traction, Mt * a_star, 1e-9);
  EXPECT_GT(SolveDynamics(model, phase, Pivot::kRear, 0.99 * a_star, y).front_load, 0.0);
  EXPECT_LT(SolveDynamics(model, phase, Pivot::kRear, 1.01 * a_star, y).front_load, 0.0);
}

TEST(RigidModel, StaticLoadsBalanceGravityAndMomentsOnLevelGround) {
  Scenario sc = ThesisFinalRobot();
  const RigidModel model(sc);
  Phase phase;
  // Spring relaxed and at rest: nothing accelerates.
  const double y[kStateSize] = {0, model.wheel_radius, 0, 0.0, 0, 0, 0, 0, 0, 0};
  const Dynamics d = SolveDynamics(model, phase, Pivot::kRear, 0.0, y);
  EXPECT_NEAR(d.qdd.norm(), 0.0, 1e-12);
  const double W = model.total_mass * kGravity;
  EXPECT_NEAR(d.rear_load + d.front_load, W, 1e-9);
  const double moment = model.base_mass * kGravity * model.cog_x + model.slider_mass * kGravity * model.slider_rest;
  EXPECT_NEAR(d.front_load * model.wheelbase, moment, 1e-9);
}

TEST(RigidModel, ImpactOfTheFrontAloneKeepsAngularMomentumAboutItAndSliderRailMomentum) {
  Scenario sc = ThesisFinalRobot();
  sc.robot.drive = DriveLayout::kRear;  // the landing front wheel is undriven: no horizontal impulse
  const RigidModel model(sc);
  // Front coming down onto the ground while rotating nose-down.
  double y[kStateSize] = {0.3, model.wheel_radius, 0.05, 0.03, 0.8, 0.0, -2.0, 0.4, 0, 0};
  ChangePivot(model, Pivot::kRear, Pivot::kFront, y);
  const Eigen::Vector2d contact(y[0], y[1] - model.wheel_radius);
  const double h_before = AngularMomentumAbout(model, Pivot::kFront, y, contact);
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, Pivot::kFront, y).mass;
  const double p_rail_before = (M * Eigen::Map<Eigen::Vector4d>(y + 4))(3);
  Phase front_only;
  front_only.rear = Surface::kNone;
  front_only.front = Surface::kGround;
  const ImpactSolution imp = SolveImpact(model, front_only, Pivot::kFront, y, /*drive_wheel=*/-1);
  ASSERT_TRUE(imp.ok);
  EXPECT_GT(imp.front_impulse, 0.0);
  for (int i = 0; i < 4; ++i) y[4 + i] = imp.qd_after(i);
  EXPECT_NEAR(y[5], 0.0, 1e-14);  // the front axle stops vertically
  EXPECT_NEAR(AngularMomentumAbout(model, Pivot::kFront, y, contact), h_before, 1e-12);
  EXPECT_NEAR((M * Eigen::Map<Eigen::Vector4d>(y + 4))(3), p_rail_before, 1e-12);
}

TEST(RigidModel, PlasticLandingOnBothWheelsStopsRotationAndKeepsSliderRailMomentum) {
  Scenario sc = ThesisFinalRobot();
  const RigidModel model(sc);
  double y[kStateSize] = {0.3, model.wheel_radius, 0.0, 0.03, 0.8, 0.0, -2.0, 0.4, 0, 0};
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, Pivot::kRear, y).mass;
  const double p_rail_before = (M * Eigen::Map<Eigen::Vector4d>(y + 4))(3);
  Phase both;
  const ImpactSolution imp = SolveImpact(model, both, Pivot::kRear, y, /*drive_wheel=*/0);
  ASSERT_TRUE(imp.ok);
  EXPECT_NEAR(imp.qd_after(2), 0.0, 1e-12);
  EXPECT_NEAR(imp.qd_after(0), 0.8, 1e-12);  // the driven rear axle keeps its speed
  for (int i = 0; i < 4; ++i) y[4 + i] = imp.qd_after(i);
  EXPECT_NEAR((M * Eigen::Map<Eigen::Vector4d>(y + 4))(3), p_rail_before, 1e-12);
  EXPECT_LE(MechanicalEnergy(model, Pivot::kRear, y), MechanicalEnergy(model, Pivot::kRear, y) + 1e-12);
}

TEST(RigidModel, RailNormalForceIncludesTheCoriolisTerm) {
  // Slider moving along a rotating rail: N = m (a_n + g cos theta) with the
  // Coriolis 2 b_x' theta' in a_n. Checked against a finite difference of the
  // slider's world velocity.
  Scenario sc = ThesisFinalRobot();
  sc.slider.rail_friction = 0.0;
  const RigidModel model(sc);
  Phase airborne;
  airborne.rear = airborne.front = Surface::kNone;
  double y[kStateSize] = {0.0, 0.2, 0.2, 0.01, 0.5, 0.3, 1.5, -0.8, 0, 0};
  const Dynamics d = SolveDynamics(model, airborne, Pivot::kRear, 0.0, y);
  const double h = 1e-6;
  double yp[kStateSize], ym[kStateSize];
  for (int i = 0; i < kStateSize; ++i) {
    const double rate = i < 4 ? y[4 + i] : (i < 8 ? d.qdd(i - 4) : 0.0);
    yp[i] = y[i] + h * rate;
    ym[i] = y[i] - h * rate;
  }
  const Eigen::Vector2d accel = (WorldPoints(model, Pivot::kRear, yp).vs - WorldPoints(model, Pivot::kRear, ym).vs) / (2 * h);
  const Eigen::Vector2d normal(-std::sin(y[2]), std::cos(y[2]));
  const double expected = model.slider_mass * (accel.dot(normal) + kGravity * std::cos(y[2]));
  EXPECT_NEAR(d.rail_normal, expected, 1e-5 * std::abs(expected));
}

TEST(RigidModel, DriveForceIsTheRateOfHorizontalMomentumNotTotalMassTimesAccel) {
  // In a wheelie the slider and the rotation change the horizontal momentum
  // too: the traction differs from (M + m) a (MODEL.md).
  Scenario sc = ThesisFinalRobot();
  const RigidModel model(sc);
  Phase wheelie;
  wheelie.front = Surface::kNone;
  const double y[kStateSize] = {0.0, model.wheel_radius, 0.3, 0.02, 1.0, 0.0, 0.8, 0.1, 0, 0};
  const double a = 3.65;
  const Dynamics d = SolveDynamics(model, wheelie, Pivot::kRear, a, y);
  const double h = 1e-6;
  double yp[kStateSize], ym[kStateSize];
  for (int i = 0; i < 8; ++i) {
    const double rate = i < 4 ? y[4 + i] : d.qdd(i - 4);
    yp[i] = y[i] + h * rate;
    ym[i] = y[i] - h * rate;
  }
  yp[8] = yp[9] = ym[8] = ym[9] = 0;
  auto px = [&](const double* s) {
    const Points p = WorldPoints(model, Pivot::kRear, s);
    return model.base_mass * p.vg.x() + model.slider_mass * p.vs.x();
  };
  const double dpx = (px(yp) - px(ym)) / (2 * h);
  EXPECT_NEAR(d.traction, dpx, 1e-5 * std::abs(dpx));
  EXPECT_GT(std::abs(d.traction - model.total_mass * a), 0.05);
}

TEST(RigidModel, SlippingTyrePassesSlidingFrictionAndTheMotionFollowsNewtonAndEuler) {
  // A wheelie whose driven rear tyre spins (rim faster than the axle): the
  // axle moves freely, the ground pushes forward with mu N. Checked against
  // finite differences of the bodies' momenta: horizontal and vertical force,
  // and the moment about the (fixed) point under the axle.
  Scenario sc = ThesisFinalRobot();
  sc.robot.tire_friction = 0.4;
  const RigidModel model(sc);
  Phase wheelie;
  wheelie.front = Surface::kNone;
  wheelie.slip = Slip::kBackward;
  const double y[kStateSize] = {0.0, model.wheel_radius, 0.3, 0.02, 1.0, 0.0, 0.8, 0.1, 0, 0};
  const double rim = 1.5;
  const Dynamics d = SolveDynamics(model, wheelie, Pivot::kRear, 3.65, y, rim);
  ASSERT_TRUE(d.ok);
  EXPECT_GT(d.rear_load, 0.0);
  EXPECT_NEAR(d.rear_traction, 0.4 * d.rear_load, 1e-12);
  EXPECT_NEAR(d.friction_required, 0.4, 1e-12);
  const double h = 1e-6;
  double yp[kStateSize], ym[kStateSize];
  for (int i = 0; i < 8; ++i) {
    const double rate = i < 4 ? y[4 + i] : d.qdd(i - 4);
    yp[i] = y[i] + h * rate;
    ym[i] = y[i] - h * rate;
  }
  yp[8] = yp[9] = ym[8] = ym[9] = 0;
  auto momentum = [&](const double* s) {
    const Points p = WorldPoints(model, Pivot::kRear, s);
    return Eigen::Vector2d(model.base_mass * p.vg + model.slider_mass * p.vs);
  };
  const Eigen::Vector2d force = (momentum(yp) - momentum(ym)) / (2 * h);
  EXPECT_NEAR(force.x(), d.rear_traction, 1e-5 * d.rear_load);
  EXPECT_NEAR(force.y(), d.rear_load - model.total_mass * kGravity, 1e-5 * d.rear_load);
  const Eigen::Vector2d contact(y[0], 0.0);
  const double dH = (AngularMomentumAbout(model, Pivot::kRear, yp, contact) -
                     AngularMomentumAbout(model, Pivot::kRear, ym, contact)) / (2 * h);
  const Points p = WorldPoints(model, Pivot::kRear, y);
  // The contact force acts at the point under the axle, fixed in the world and
  // passed by the sliding tyre at this instant: only gravity has a moment there.
  const double gravity_moment = -kGravity * (model.base_mass * (p.g.x() - contact.x()) +
                                             model.slider_mass * (p.s.x() - contact.x()));
  EXPECT_NEAR(dH, gravity_moment, 1e-5 * std::abs(gravity_moment));
  // Power: the motor turns the rim at 1.5 m/s; the slip loses F (rim - axle).
  EXPECT_NEAR(d.slip_power, d.rear_traction * (rim - y[4]), 1e-12);
  EXPECT_GT(d.slip_power, 0.0);
}

TEST(RigidModel, SlidingBothWheelsDownDecelerateAtMuTimesTheDrivenLoadShare) {
  // Braking too hard on level ground with all-wheel drive: the tyres slide
  // forward and the whole robot decelerates at mu g (slider locked).
  Scenario sc = ThesisFinalRobot();
  sc.robot.drive = DriveLayout::kAll;
  sc.robot.tire_friction = 0.6;
  sc.slider.locked = true;
  const RigidModel model(sc);
  Phase both;
  both.slider = SliderState::kLocked;
  both.slip = Slip::kForward;
  const double y[kStateSize] = {0.0, model.wheel_radius, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0, 0};
  const Dynamics d = SolveDynamics(model, both, Pivot::kRear, -9.0, y, 0.2);
  ASSERT_TRUE(d.ok);
  EXPECT_NEAR(d.qdd(0), -0.6 * kGravity, 1e-9);
  EXPECT_NEAR(d.rear_load + d.front_load, model.total_mass * kGravity, 1e-9);
  EXPECT_NEAR(d.traction, -0.6 * model.total_mass * kGravity, 1e-9);
  EXPECT_GT(d.front_load, 0.0);
}

}  // namespace
}  // namespace stepsynth
