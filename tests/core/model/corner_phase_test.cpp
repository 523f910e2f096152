// Specification of the ON_CORNER guards and resets (core/model/corner_phase.*).
#include "core/model/corner_phase.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

RigidModel Robot(DriveLayout drive) {
  Scenario sc;  // the thesis's final robot
  sc.robot.drive = drive;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  return RigidModel(sc);
}

double CornerDistance(const RigidModel& m, Pivot pivot, int wheel, const StateVector& y) {
  const AxlePoint a = ComputeAxlePoint(m, pivot, wheel, y.data());
  return m.step.CornerFrame(a.position.x(), a.position.y()).distance_m;
}
/// The whole robot 1 cm above the floor at the rear, the front wheel touching
/// the corner at angle psi (rad, from the vertical), moving forward and down
/// and pitching nose-down: the moment of a landing on the corner from the air.
StateVector FrontTouchingTheCornerInTheAir(const RigidModel& m, double psi) {
  const double r = m.wheel_radius, H = m.step.height_m, L = m.wheelbase;
  StateVector y{};
  y[1] = r + 0.01;
  y[2] = std::asin((H + r * std::cos(psi) - y[1]) / L);
  y[0] = m.step.riser_x_m - r * std::sin(psi) - L * std::cos(y[2]);
  y[4] = 1.2, y[5] = -0.1, y[6] = -0.5, y[7] = 0.2;
  return y;
}
double CornerNormalVelocity(const RigidModel& m, Pivot pivot, int wheel, const StateVector& y) {
  const AxlePoint a = ComputeAxlePoint(m, pivot, wheel, y.data());
  const StepContactFrame f = m.step.CornerFrame(a.position.x(), a.position.y());
  return f.normal_x * a.velocity.x() + f.normal_z * a.velocity.y();
}

TEST(CornerPhase, ProjectionPutsTheStepWheelExactlyOnTheCorner) {
  const RigidModel m = Robot(DriveLayout::kRear);
  const double r = m.wheel_radius, H = m.step.height_m;
  // Rear on the corner (pivot), front on the top, both slightly off.
  StateVector y{};
  y[0] = m.step.riser_x_m - 0.6 * r + 1e-4, y[1] = H + 0.8 * r - 2e-4, y[2] = 0.05;
  y[4] = 0.3, y[5] = 0.2, y[6] = 0.1;
  const Phase corner_top{Surface::kCorner, Surface::kTop};
  ProjectOntoStepContact(m, corner_top, Pivot::kRear, y.data());
  EXPECT_NEAR(CornerDistance(m, Pivot::kRear, 0, y), r, 1e-15);
  EXPECT_NEAR(CornerNormalVelocity(m, Pivot::kRear, 0, y), 0.0, 1e-15);
  const AxlePoint front = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  EXPECT_NEAR(front.position.y(), H + r, 1e-15);
  EXPECT_NEAR(front.velocity.y(), 0.0, 1e-15);
  // Front on the corner, rear on the ground (pivot): X shifts, X' is kept.
  StateVector z{};
  z[1] = r, z[2] = 0.1, z[4] = 0.5, z[6] = 0.3;
  const Phase ground_corner{Surface::kGround, Surface::kCorner};
  ProjectOntoStepContact(m, ground_corner, Pivot::kRear, z.data());
  EXPECT_NEAR(CornerDistance(m, Pivot::kRear, 1, z), r, 1e-12);
  EXPECT_NEAR(CornerNormalVelocity(m, Pivot::kRear, 1, z), 0.0, 1e-12);
  EXPECT_EQ(z[4], 0.5);
}

TEST(CornerPhase, LandingTheFrontOnTheCornerFromAWheelie) {
  const RigidModel m = Robot(DriveLayout::kRear);
  const double r = m.wheel_radius, H = m.step.height_m, L = m.wheelbase;
  // Rear rolling on the ground at 0.6 m/s, front coming down onto the corner.
  const double psi = 0.5;
  StateVector y{};
  y[1] = r;
  y[2] = std::asin((H + r * std::cos(psi) - r) / L);
  y[0] = m.step.riser_x_m - r * std::sin(psi) - L * std::cos(y[2]);
  y[4] = 0.6, y[6] = -1.5, y[7] = 0.2;
  const Phase before{Surface::kGround, Surface::kNone};
  ASSERT_LT(CornerNormalVelocity(m, Pivot::kRear, 1, y), 0.0);
  const CornerLanding l = LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, 0, 0.8);
  ASSERT_TRUE(l.ok);
  EXPECT_TRUE(l.consistent);
  EXPECT_EQ(l.phase.front, Surface::kCorner);
  EXPECT_EQ(l.phase.rear, Surface::kGround);
  EXPECT_NEAR(CornerNormalVelocity(m, l.pivot, 1, l.y_after), 0.0, 1e-12);
  // Holding the rear's speed would need the ground to pull on it (a negative
  // normal impulse): the driven rear slides on the friction cone's edge.
  EXPECT_TRUE(l.slid);
  EXPECT_NE(l.y_after[4], 0.6);
  const double e_before = MechanicalEnergy(m, Pivot::kRear, y.data());
  EXPECT_LE(MechanicalEnergy(m, l.pivot, l.y_after.data()), e_before + l.drive_work + 1e-12);
}

// simulation.corner_restitution: the landing wheel leaves the corner at e
// times its normal approach speed and LandOnStep says so (the caller then
// releases it); a rebound slower than min_rebound_mps (zeno_velocity) is a
// plastic landing, as with e = 0; e = 0 is the default, bit for bit.
TEST(CornerPhase, ALandingWithRestitutionReboundsOffTheCorner) {
  Scenario sc;
  sc.robot.drive = DriveLayout::kRear;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  const RigidModel plastic_model(sc);
  sc.simulation.corner_restitution = 0.3;
  const RigidModel m(sc);
  const StateVector y = FrontTouchingTheCornerInTheAir(m, 0.5);
  const Phase before{Surface::kNone, Surface::kNone};
  const double approach = -CornerNormalVelocity(m, Pivot::kRear, 1, y);
  ASSERT_GT(approach, 0.3);
  const double e_before = MechanicalEnergy(m, Pivot::kRear, y.data());

  const CornerLanding bounce = LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.8, NAN, 0.01);
  ASSERT_TRUE(bounce.ok);
  EXPECT_TRUE(bounce.consistent);
  EXPECT_TRUE(bounce.bounced);
  EXPECT_NEAR(bounce.rebound_mps, 0.3 * approach, 1e-15);
  EXPECT_NEAR(CornerNormalVelocity(m, bounce.pivot, 1, bounce.y_after), 0.3 * approach, 1e-12);
  const double e_bounce = MechanicalEnergy(m, bounce.pivot, bounce.y_after.data());
  EXPECT_LE(e_bounce, e_before + 1e-12);

  const CornerLanding plastic =
      LandOnStep(plastic_model, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.8, NAN, 0.01);
  const CornerLanding plain = LandOnStep(plastic_model, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.8);
  EXPECT_FALSE(plastic.bounced);
  EXPECT_NEAR(CornerNormalVelocity(m, plastic.pivot, 1, plastic.y_after), 0.0, 1e-12);
  EXPECT_LT(MechanicalEnergy(m, plastic.pivot, plastic.y_after.data()), e_bounce);  // a plastic impact loses more
  for (int i = 0; i < kStateSize; ++i) EXPECT_EQ(plastic.y_after[i], plain.y_after[i]) << i;

  // A rebound below min_rebound_mps ends in contact: the plastic landing.
  const CornerLanding slow =
      LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.8, NAN, 0.3 * approach + 1e-6);
  EXPECT_FALSE(slow.bounced);
  for (int i = 0; i < kStateSize; ++i) EXPECT_EQ(slow.y_after[i], plastic.y_after[i]) << i;
}

// simulation.corner_landing_drive = "held": a driven front landing on the
// corner from the air (nothing else touching) holds its rims' speed along the
// corner's tangent as far as friction allows: with ample mu it sticks (its
// tangential velocity after is the rim speed), with a small mu it slides on
// the cone's edge (|P_t| = mu P_n); energy is never gained beyond the held
// drive's work. Without a rim speed (NaN, the default "free") the landing is
// the frictionless one, bit for bit.
TEST(CornerPhase, ADrivenWheelLandingFromTheAirHoldsItsRimsWithFriction) {
  Scenario sc;
  sc.robot.drive = DriveLayout::kAll;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.simulation.corner_landing_drive = CornerLandingDrive::kHeld;
  const RigidModel m(sc);
  const StateVector y = FrontTouchingTheCornerInTheAir(m, 0.6);
  const Phase before{Surface::kNone, Surface::kNone};
  const double rim = 1.4;  // the rims turn faster than the wheel moves along the tangent
  auto tangent_speed = [&](const CornerLanding& l) {
    const AxlePoint a = ComputeAxlePoint(m, l.pivot, 1, l.y_after.data());
    const StepContactFrame f = m.step.CornerFrame(a.position.x(), a.position.y());
    return f.tangent_x * a.velocity.x() + f.tangent_z * a.velocity.y();
  };
  const double e_before = MechanicalEnergy(m, Pivot::kRear, y.data());

  const CornerLanding grip = LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 100.0, NAN, 0.01, rim);
  ASSERT_TRUE(grip.ok);
  EXPECT_TRUE(grip.landing_held);
  EXPECT_FALSE(grip.slid);
  EXPECT_NEAR(tangent_speed(grip), rim, 1e-12);
  EXPECT_NEAR(CornerNormalVelocity(m, grip.pivot, 1, grip.y_after), 0.0, 1e-12);
  EXPECT_LE(MechanicalEnergy(m, grip.pivot, grip.y_after.data()), e_before + grip.drive_work + 1e-12);

  const double fast_rim = 4.0;  // sticking would need far more than 0.1 times the normal impulse
  const CornerLanding slide =
      LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.1, NAN, 0.01, fast_rim);
  ASSERT_TRUE(slide.ok);
  EXPECT_TRUE(slide.landing_held);
  EXPECT_TRUE(slide.slid);
  EXPECT_EQ(slide.phase.corner_slip, CornerSlip::kSlideBackward);  // the axle slower than its rims
  EXPECT_LT(tangent_speed(slide), fast_rim);
  EXPECT_GT(tangent_speed(slide), tangent_speed(
      LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.1)));  // friction pulled it forward
  EXPECT_NEAR(CornerNormalVelocity(m, slide.pivot, 1, slide.y_after), 0.0, 1e-12);

  const CornerLanding free = LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.1, NAN, 0.01);
  const CornerLanding plain = LandOnStep(m, before, Pivot::kRear, y.data(), 1, Surface::kCorner, -1, 0.1);
  EXPECT_FALSE(free.landing_held);
  for (int i = 0; i < kStateSize; ++i) EXPECT_EQ(free.y_after[i], plain.y_after[i]) << i;
}

TEST(CornerPhase, ADrivenWheelRollingIntoTheFaceClimbsItOnlyWithFriction) {
  const RigidModel m = Robot(DriveLayout::kRear);
  const double r = m.wheel_radius;
  ASSERT_GT(m.step.height_m, r);
  // A wheelie: rear rolling on the ground at 1 m/s into the riser face.
  StateVector y{};
  y[0] = m.step.riser_x_m - r, y[1] = r, y[2] = 0.6, y[4] = 1.0, y[6] = 0.5;
  const Phase before{Surface::kGround, Surface::kNone};
  const double e_before = MechanicalEnergy(m, Pivot::kRear, y.data());
  std::vector<double> climb_speed;
  for (double mu : {0.0, 0.8, 100.0}) {
    const CornerLanding l = LandOnStep(m, before, Pivot::kRear, y.data(), 0, Surface::kFace, 0, mu, 1.0);
    ASSERT_TRUE(l.ok);
    const AxlePoint a = ComputeAxlePoint(m, l.pivot, 0, l.y_after.data());
    EXPECT_NEAR(a.velocity.x(), 0.0, 1e-12) << mu;  // plastic against the face
    EXPECT_LE(MechanicalEnergy(m, l.pivot, l.y_after.data()), e_before + l.drive_work + 1e-12) << mu;
    climb_speed.push_back(l.phase.rear == Surface::kFace ? a.velocity.y() : 0.0);
    if (mu == 0.0) {
      EXPECT_TRUE(l.slid);  // a zero-width cone: the held rim slips, the impulse is horizontal
    } else if (mu == 100.0) {
      EXPECT_FALSE(l.slid);
      EXPECT_NEAR(a.velocity.y(), 1.0, 1e-12);  // it climbs the face at its rim speed
    } else {
      EXPECT_TRUE(l.slid);
      EXPECT_EQ(l.phase.corner_slip, CornerSlip::kSlideBackward);  // the rim runs faster than the axle climbs
      EXPECT_GT(a.velocity.y(), 0.0);
      EXPECT_LT(a.velocity.y(), 1.0);
    }
  }
  // Friction lifts the wheel: the more, the faster it goes up the face.
  EXPECT_LT(climb_speed[0], climb_speed[1]);
  EXPECT_LT(climb_speed[1], climb_speed[2]);
}

TEST(CornerPhase, GuardsSignalRollOverStopAndSlide) {
  const RigidModel m = Robot(DriveLayout::kRear);
  const double r = m.wheel_radius, H = m.step.height_m;
  const double psi = 0.4;
  StateVector y{};
  y[0] = m.step.riser_x_m - r * std::sin(psi), y[1] = H + r * std::cos(psi), y[2] = 0.3;
  y[4] = 0.4 * std::cos(psi), y[5] = 0.4 * std::sin(psi);
  const Phase ph{Surface::kCorner, Surface::kNone};
  const StepContactOptions opt;
  const StepContactDynamics d = SolveStepContactDynamics(m, ph, Pivot::kRear, 1.0, y.data(), opt);
  const CornerGuardValues g = EvaluateCornerGuards(m, ph, Pivot::kRear, y.data(), d, 0.0, 0.8);
  EXPECT_NEAR(g.value[kCornerRollOver], -r * std::sin(psi), 1e-15);  // reaches 0 at the riser line
  EXPECT_NEAR(g.value[kCornerArcStop], 0.4, 1e-12);
  EXPECT_NEAR(g.value[kCornerBelowTop], r * std::cos(psi), 1e-15);
  EXPECT_NEAR(g.value[kCornerSlideStart], 0.8 * d.load[0] - std::abs(d.tangential[0]), 1e-12);
  EXPECT_EQ(g.value[kCornerSlipEnd], 1.0);
  // Sliding backward (the wheel spins faster than its axle moves): the slip
  // guard is the negated slip velocity, reaching 0 from above.
  Phase sliding = ph;
  sliding.corner_slip = SlideFor(d, 0);
  const StepContactDynamics ds = SolveStepContactDynamics(m, sliding, Pivot::kRear, 1.0, y.data(), opt);
  const CornerGuardValues gs = EvaluateCornerGuards(m, sliding, Pivot::kRear, y.data(), ds, 0.5, 0.8);
  const double slip = StepSlipVelocity(m, sliding, Pivot::kRear, y.data(), 0.5);
  EXPECT_NEAR(slip, 0.4 - 0.5, 1e-12);
  EXPECT_GT(gs.value[kCornerSlipEnd], 0.0);
  EXPECT_EQ(RollOntoTop(ph).rear, Surface::kTop);
}


// Zeno at a landing on the step (LandOnStep): the other wheel, standing before
// the impact, that the impact would throw up slower than simulation.zeno_velocity
// is not released. The grid designs of docs/physics-crosscheck.md ("Which drive
// agrees with MuJoCo": climbing.toml at gap 0.375 m, braking T_b, 5 m/s^2 for
// 0.2 s) with robot.traction = "slip": the rear lands on the corner beside the
// front tyre slipping on the top. At T_b = 0.19 s the impact released the front
// at 8e-9 m/s, it landed again 16 us later, its tyre slipped, the rear met the
// corner again: 1000 events by t = 0.499 s and a solver failure (Zeno). Now the
// run goes on in contact, and no wheel lands on the top within 1 ms of a landing
// on the corner.
Scenario GridDesign(double brake_time_s) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  s.robot.traction = Traction::kSlip;
  s.step.gap_m = 0.375;
  const double t2 = 0.275 + brake_time_s;
  s.profile = AccelerationProfile({{0.0, 6.864655},
                                   {0.274, 6.864655},
                                   {0.275, -6.864655},
                                   {t2, -6.864655},
                                   {t2 + 0.001, 5.0},
                                   {t2 + 0.201, 5.0},
                                   {t2 + 0.202, 0.0}});
  return s;
}

TEST(CornerPhase, ALandingOnTheCornerDoesNotReleaseTheOtherWheelAtAZenoSpeed) {
  const Result r = Simulate(GridDesign(0.19));
  EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
  EXPECT_LT(r.events.size(), 100u);
  for (size_t i = 0; i + 1 < r.events.size(); ++i) {
    if (r.events[i].kind != EventKind::kLandingCorner) continue;
    for (size_t j = i + 1; j < r.events.size() && r.events[j].t_s < r.events[i].t_s + 1e-3; ++j)
      EXPECT_NE(r.events[j].kind, EventKind::kLandingTop) << "a landing on the top " << r.events[j].t_s - r.events[i].t_s
                                                          << " s after a landing on the corner";
  }
}

// The wheel kept closed is held by a frictionless plastic impulse (its opening
// speed, up to zeno_velocity, taken out in the mass metric), so the landing
// takes energy out. At T_b = 0.2075 s the front opened faster than at 0.19 s;
// setting its coordinates instead (the pivot's vertical speed to 0) had added
// 9.5 mJ at the rear's landing.
TEST(CornerPhase, AWheelKeptClosedAtALandingOnTheCornerTakesNoEnergyIn) {
  const Result r = Simulate(GridDesign(0.2075));
  EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
  int kept = 0;
  for (const Event& e : r.events) {
    if (e.kind != EventKind::kLandingCorner) continue;
    EXPECT_GE(e.energy_loss_j, -1e-9) << "at t = " << e.t_s << " s";
    kept += e.to.RearTouches() && e.to.FrontTouches();
  }
  EXPECT_GE(kept, 1);
}

}  // namespace
}  // namespace stepsynth
