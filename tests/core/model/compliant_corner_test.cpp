// Specification of the compliant corner landing's force (core/model/compliant_corner.*):
// the tyre as a penalty spring-damper against the step's corner, carried as a
// generalised force through the rigid dynamics (SolveDynamics) of the phase
// with that wheel in the air. The robot here is dropped onto the corner from
// the air and integrated through the contact with a fine fixed-step RK4.
#include "core/model/compliant_corner.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/model/corner_contact.hpp"
#include "core/model/corner_phase.hpp"
#include "core/model/drivetrain.hpp"

namespace stepsynth {
namespace {

Scenario TyreDrop(double stiffness_npm, double damping_ratio) {
  Scenario sc;  // the thesis's final robot, rear drive: the front wheel is free on its bearing
  sc.robot.drive = DriveLayout::kRear;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.slider.damping_nspm = 0.0;  // nothing else dissipates
  sc.slider.rail_friction = 0.0;
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  sc.simulation.corner_tyre_stiffness_npm = stiffness_npm;
  sc.simulation.corner_tyre_damping_ratio = damping_ratio;
  return sc;
}

/// The whole robot 1 cm above the floor at the rear, the front wheel touching
/// the corner at angle psi from the vertical, moving forward and down and
/// pitching nose-down (as corner_phase_test.cpp's landing from the air).
StateVector FrontOnTheTyreInTheAir(const RigidModel& m, double psi) {
  const double r = m.wheel_radius, H = m.step.height_m, L = m.wheelbase;
  StateVector y{};
  y[1] = r + 0.01;
  y[2] = std::asin((H + r * std::cos(psi) - y[1]) / L);
  y[0] = m.step.riser_x_m - r * std::sin(psi) - L * std::cos(y[2]);
  y[4] = 1.2, y[5] = -0.1, y[6] = -0.5, y[7] = 0.2;
  return y;
}

/// The front centre's velocity along the corner's normal (> 0 separating).
double TyreNormalSpeed(const RigidModel& m, const StateVector& y) {
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame f = m.step.CornerFrame(a.position.x(), a.position.y());
  return f.normal_x * a.velocity.x() + f.normal_z * a.velocity.y();
}

const Phase kAirborneOnTheTyre = [] {
  Phase p{Surface::kNone, Surface::kNone};
  p.compliant = CompliantCorner::kFront;
  return p;
}();

/// Integrates the airborne robot with its front tyre on the corner from the
/// touch (penetration 0, moving in) until the tyre's gap is back to 0. Returns
/// the state there; `max_pen_m` the deepest penetration, `energy_drift_j` the
/// largest |E + K pen^2 / 2 - E0| on the way.
StateVector ThroughTheTyreContact(const RigidModel& m, StateVector y, double* max_pen_m, double* energy_drift_j) {
  const double dt = 2e-8;
  const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
  auto rhs = [&](const StateVector& s) {
    const Dynamics d = SolveDynamics(m, kAirborneOnTheTyre, Pivot::kRear, 0.0, s.data());
    EXPECT_TRUE(d.ok);
    StateVector f{};
    for (int i = 0; i < 4; ++i) f[i] = s[4 + i], f[4 + i] = d.qdd(i);
    f[9] = d.dissipation_power;
    return f;
  };
  auto axpy = [](const StateVector& a, double h, const StateVector& b) {
    StateVector out;
    for (int i = 0; i < kStateSize; ++i) out[i] = a[i] + h * b[i];
    return out;
  };
  *max_pen_m = 0.0, *energy_drift_j = 0.0;
  bool in = false;
  for (int step = 0; step < 2000000; ++step) {
    const StateVector k1 = rhs(y), k2 = rhs(axpy(y, dt / 2, k1)), k3 = rhs(axpy(y, dt / 2, k2)),
                      k4 = rhs(axpy(y, dt, k3));
    for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const double gap = CompliantRelease(m, Pivot::kRear, 1, y.data());
    *max_pen_m = std::max(*max_pen_m, -gap);
    const double e = MechanicalEnergy(m, Pivot::kRear, y.data()) +
                     CompliantTyreEnergy(m, kAirborneOnTheTyre, Pivot::kRear, y.data()) + y[9];
    *energy_drift_j = std::max(*energy_drift_j, std::abs(e - e0));
    if (gap < 0.0) in = true;
    if (in && gap >= 0.0) return y;
  }
  ADD_FAILURE() << "the tyre never left the corner";
  return y;
}

TEST(CompliantCorner, TheNormalForceIsTheSpringAndDamperAlongTheCornerToCentreLine) {
  const RigidModel m(TyreDrop(1e5, 0.5));
  StateVector y = FrontOnTheTyreInTheAir(m, 0.6);
  // 1 mm into the tyre along the normal, approaching at the state's speed.
  const AxlePoint a0 = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame f0 = m.step.CornerFrame(a0.position.x(), a0.position.y());
  y[0] -= 1e-3 * f0.normal_x, y[1] -= 1e-3 * f0.normal_z;
  const CompliantCornerForce f = CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data());
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame fr = m.step.CornerFrame(a.position.x(), a.position.y());
  EXPECT_NEAR(f.penetration_m, 1e-3, 1e-12);
  EXPECT_NEAR(f.penetration_rate_mps, -TyreNormalSpeed(m, y), 1e-12);
  const double B = m.compliant_tyre.damping_nspm[1];
  EXPECT_GT(B, 0.0);
  EXPECT_NEAR(f.normal_n, 1e5 * 1e-3 + B * f.penetration_rate_mps, 1e-9);
  EXPECT_EQ(f.tangential_n, 0.0) << "an undriven wheel is free on its bearing";
  // Its generalised force is the force at the axle: J^T N n, whose power is N n . v.
  const Eigen::Vector2d force = f.normal_n * Eigen::Vector2d(fr.normal_x, fr.normal_z);
  const Eigen::Vector4d q = a.jacobian.transpose() * force;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.generalized(i), q(i), 1e-9) << i;
  // Separating fast enough, the damper would pull: the force is clipped at 0.
  StateVector away = y;
  for (int i = 4; i < 8; ++i) away[i] = -10.0 * y[i];
  EXPECT_EQ(CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, away.data()).normal_n, 0.0);
  // Without the compliant mark, or clear of the corner, no force at all.
  EXPECT_EQ(CompliantCornerContact(m, Phase{Surface::kNone, Surface::kNone}, Pivot::kRear, y.data()).normal_n, 0.0);
  const StateVector clear = FrontOnTheTyreInTheAir(m, 0.6);
  StateVector above = clear;
  above[1] += 1e-3;
  EXPECT_EQ(CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, above.data()).normal_n, 0.0);
}

TEST(CompliantCorner, TheDampingIsTheRatioOfCriticalForTheWheelsMassOnTheFloorAsMuJoCosTyre) {
  const Scenario sc = TyreDrop(1e5, 0.7);
  const RigidModel m(sc);
  StateVector y0{};
  y0[1] = m.wheel_radius;
  const Eigen::Matrix4d inverse = ComputeMassMatrixAndBias(m, Pivot::kRear, y0.data()).mass.inverse();
  for (int w = 0; w < 2; ++w) {
    const Eigen::Vector4d j(0.0, 1.0, w == 0 ? 0.0 : m.wheelbase, 0.0);
    const double m_eff = 1.0 / j.dot(inverse * j);
    EXPECT_NEAR(m.compliant_tyre.damping_nspm[w], 0.7 * 2.0 * std::sqrt(1e5 * m_eff), 1e-9) << w;
  }
  Scenario off = sc;
  off.simulation.corner_landing = CornerLandingLaw::kImpact;
  EXPECT_FALSE(RigidModel(off).compliant_tyre.on);
}

// Without damping the tyre is a conservative spring: the robot's energy plus
// the tyre's is constant through the contact and it leaves with the energy it
// came with; in the stiff limit (K = 1e9 N/m: a 0.1 ms contact, past the
// schema's window, which a model built in a test does not pass through) the
// contact is the elastic impact, the rigid model's corner landing with
// restitution 1.
TEST(CompliantCorner, AnUndampedTyreConservesEnergyAndInTheStiffLimitIsTheElasticImpact) {
  const RigidModel m(TyreDrop(1e9, 0.0));
  const StateVector y = FrontOnTheTyreInTheAir(m, 0.5);
  const double approach = -TyreNormalSpeed(m, y);
  ASSERT_GT(approach, 0.3);
  double max_pen = 0.0, drift = 0.0;
  const StateVector out = ThroughTheTyreContact(m, y, &max_pen, &drift);
  const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
  EXPECT_LT(drift, 1e-9 * e0);
  EXPECT_NEAR(MechanicalEnergy(m, Pivot::kRear, out.data()), e0, 1e-9 * e0);
  EXPECT_GT(max_pen, 1e-5);
  EXPECT_LT(max_pen, 1e-3);

  Scenario elastic_sc = TyreDrop(1e9, 0.0);
  elastic_sc.simulation.corner_landing = CornerLandingLaw::kImpact;
  elastic_sc.simulation.corner_restitution = 1.0;
  const RigidModel elastic(elastic_sc);
  const CornerLanding l = LandOnStep(elastic, Phase{Surface::kNone, Surface::kNone}, Pivot::kRear, y.data(), 1,
                                     Surface::kCorner, -1, elastic.tire_friction, NAN, 0.0);
  ASSERT_TRUE(l.ok);
  ASSERT_TRUE(l.bounced);
  StateVector after = l.y_after;
  ChangePivot(elastic, l.pivot, Pivot::kRear, after.data());
  // The same rebound: it leaves with the incoming normal speed, and every
  // rate within the gravity and the turning of the normal over the contact's
  // 0.1 ms.
  EXPECT_NEAR(TyreNormalSpeed(m, out), approach, 0.01 * approach);
  for (int i = 4; i < 8; ++i) EXPECT_NEAR(out[i], after[i], 0.01 * (std::abs(after[i]) + 1.0)) << i;  // 1 % on a 1 m/s scale
}

// With damping: a point mass m on a spring-damper K, B = 2 zeta sqrt(K m)
// whose force max(0, K x + B x') ends where K x + B x' = 0 leaves at
// e = exp(-zeta w t*) |cos(wd t*) - zeta w / wd sin(wd t*)| of its approach
// speed, tan(wd t*) = -2 zeta wd / (w (1 - 2 zeta^2)). In the stiff limit the
// robot is that point mass along the corner's normal, with its effective mass
// there 1 / (n^T J M^-1 J^T n).
TEST(CompliantCorner, TheDampedReboundIsThePointMassOscillatorsAtTheWheelsEffectiveMass) {
  const RigidModel m(TyreDrop(1e9, 0.25));
  const StateVector y = FrontOnTheTyreInTheAir(m, 0.5);
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame f = m.step.CornerFrame(a.position.x(), a.position.y());
  const Eigen::Vector4d jn = a.jacobian.transpose() * Eigen::Vector2d(f.normal_x, f.normal_z);
  const double m_eff = 1.0 / jn.dot(ComputeMassMatrixAndBias(m, Pivot::kRear, y.data()).mass.inverse() * jn);
  const double K = 1e9, B = m.compliant_tyre.damping_nspm[1];
  const double w = std::sqrt(K / m_eff), zeta = B / (2.0 * std::sqrt(K * m_eff));
  ASSERT_LT(zeta, 0.7);
  ASSERT_GT(zeta, 0.05);
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const double phase = std::numbers::pi - std::atan(2.0 * zeta * wd / (w * (1.0 - 2.0 * zeta * zeta)));
  const double ts = phase / wd;
  const double e = std::exp(-zeta * w * ts) * std::abs(std::cos(wd * ts) - zeta * w / wd * std::sin(wd * ts));
  ASSERT_GT(e, 0.2);
  ASSERT_LT(e, 0.8);

  const double approach = -TyreNormalSpeed(m, y);
  double max_pen = 0.0, drift = 0.0;
  const StateVector out = ThroughTheTyreContact(m, y, &max_pen, &drift);
  EXPECT_NEAR(TyreNormalSpeed(m, out) / approach, e, 0.02 * e);
  // The energy the damper took is the energy the robot lost.
  EXPECT_NEAR(MechanicalEnergy(m, Pivot::kRear, y.data()) - MechanicalEnergy(m, Pivot::kRear, out.data()), out[9],
              1e-6 * out[9]);
}


// With the speed servo (drivetrain.servo_time_constant) a driven wheel's rims
// are its own motor's: on the corner its tyre passes that axle's servo force
// g (v_ref - v_t) (v_t the centre's speed along the corner's tangent, the
// rolling speed of a tyre sticking there) as far as friction allows, mu N,
// whether or not the other wheel is on the ground: the flat ground's per-axle
// servo (SolveServo) with the corner's tangent for the ground's.
Scenario ServoTyreDrop(double stiffness_npm, double damping_ratio) {
  Scenario sc = TyreDrop(stiffness_npm, damping_ratio);
  sc.robot.drive = DriveLayout::kAll;
  sc.drivetrain.servo_time_constant_s = 0.005;
  return sc;
}

/// The front centre's speed along the corner's tangent (n_z, -n_x).
double TyreTangentSpeed(const RigidModel& m, const StateVector& y) {
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const Eigen::Vector2d d(a.position.x() - m.step.riser_x_m, a.position.y() - m.step.height_m);
  const Eigen::Vector2d n = d.normalized();
  return Eigen::Vector2d(n.y(), -n.x()).dot(a.velocity);
}

/// `y` pushed `depth` into the tyre along the corner's normal.
StateVector PressedIn(const RigidModel& m, StateVector y, double depth) {
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame f = m.step.CornerFrame(a.position.x(), a.position.y());
  y[0] -= depth * f.normal_x, y[1] -= depth * f.normal_z;
  return y;
}

TEST(CompliantCorner, WithAllWheelDriveAndTheServoTheFrontTyrePassesItsAxlesServoForceUpToMuN) {
  const RigidModel m(ServoTyreDrop(1e5, 0.5));
  ASSERT_TRUE(m.drivetrain.servo);
  const double g = m.drivetrain.servo_gain;
  ASSERT_GT(g, 0.0);
  const StateVector y = PressedIn(m, FrontOnTheTyreInTheAir(m, 0.6), 1e-3);
  const double v_t = TyreTangentSpeed(m, y);
  const CompliantCornerForce probe = CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t);
  const double cap = m.tire_friction * probe.normal_n;
  ASSERT_GT(cap, 1.0);
  // Within the tyre's friction: the servo's force itself.
  const double small = 0.25 * cap / g;
  for (const double dv : {small, -small}) {
    const CompliantCornerForce f = CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t + dv);
    EXPECT_NEAR(f.tangential_n, g * dv, 1e-9 * cap) << dv;
    EXPECT_NEAR(f.servo_want_n, g * dv, 1e-9 * cap) << dv;
    EXPECT_EQ(f.normal_n, probe.normal_n) << "the normal force does not depend on the drive";
  }
  // Beyond it: mu N either way.
  EXPECT_NEAR(CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t + 4.0 * cap / g).tangential_n,
              cap, 1e-12 * cap);
  EXPECT_NEAR(CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t - 4.0 * cap / g).tangential_n,
              -cap, 1e-12 * cap);
  // The generalised force is the normal and tangential force at the contact
  // point: J^T (N n + F_t t) and the motor's reaction r F_t on theta.
  const CompliantCornerForce f = CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t + small);
  const AxlePoint a = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame fr = m.step.CornerFrame(a.position.x(), a.position.y());
  const Eigen::Vector2d n(fr.normal_x, fr.normal_z), t(n.y(), -n.x());
  Eigen::Vector4d q = a.jacobian.transpose() * (f.normal_n * n + f.tangential_n * t);
  q(2) += m.traction_arm * f.tangential_n;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.generalized(i), q(i), 1e-9) << i;
  EXPECT_NEAR(f.drive_power_w, f.generalized.dot(Eigen::Vector4d(y[4], y[5], y[6], y[7])) -
                                   f.normal_n * n.dot(a.velocity), 1e-9);
  // Rear drive: the front is free on its bearing, servo or not.
  Scenario rear = ServoTyreDrop(1e5, 0.5);
  rear.robot.drive = DriveLayout::kRear;
  EXPECT_EQ(CompliantCornerContact(RigidModel(rear), kAirborneOnTheTyre, Pivot::kRear, y.data(), v_t + small).tangential_n,
            0.0);
}

// The corner's tangent turns to the ground's as the centre comes over the
// corner (psi -> 0): there the tyre's force is the flat ground's servo force
// of that axle (ServoAxleForces) for the same state, below the cap.
TEST(CompliantCorner, WithTheServoTheTyresForceIsTheFlatGroundsServoForceWhereTheTangentIsHorizontal) {
  const RigidModel m(ServoTyreDrop(1e5, 0.5));
  const StateVector y = PressedIn(m, FrontOnTheTyreInTheAir(m, 0.0), 1e-3);
  const double g = m.drivetrain.servo_gain;
  const double cap = m.tire_friction * CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), 0.0).normal_n;
  const double v_ref = y[4] + 0.3 * cap / g;
  double flat[2];
  ServoAxleForces(m, Phase{Surface::kGround, Surface::kGround}, Pivot::kRear, y.data(), v_ref, flat);
  ASSERT_GT(std::abs(flat[1]), 0.1 * cap);
  EXPECT_NEAR(CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_ref).tangential_n, flat[1],
              1e-9 * cap);
}

// Without damping, the servo's motor is the only source: the robot's and the
// tyre's energy change by the drive's work, E + K pen^2 / 2 - W = E0, through
// a contact on which the front tyre passes the servo's force (capped and not).
TEST(CompliantCorner, WithTheServoAnUndampedTyreChangesTheEnergyByTheDrivesWorkOnly) {
  for (const double dv : {0.05, 1.0}) {
    const RigidModel m(ServoTyreDrop(1e5, 0.0));
    StateVector y = FrontOnTheTyreInTheAir(m, 0.6);
    const double v_ref = TyreTangentSpeed(m, y) + dv;
    const double dt = 1e-7;
    const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
    double friction_seen = 0.0, work_seen = 0.0, drift = 0.0;
    auto rhs = [&](const StateVector& s) {
      const Dynamics d = SolveDynamics(m, kAirborneOnTheTyre, Pivot::kRear, 0.0, s.data(), v_ref);
      EXPECT_TRUE(d.ok);
      StateVector f{};
      for (int i = 0; i < 4; ++i) f[i] = s[4 + i], f[4 + i] = d.qdd(i);
      f[8] = d.drive_power, f[9] = d.dissipation_power;
      return f;
    };
    auto axpy = [](const StateVector& a, double h, const StateVector& b) {
      StateVector out;
      for (int i = 0; i < kStateSize; ++i) out[i] = a[i] + h * b[i];
      return out;
    };
    bool in = false, left = false;
    for (int step = 0; step < 400000 && !left; ++step) {
      const StateVector k1 = rhs(y), k2 = rhs(axpy(y, dt / 2, k1)), k3 = rhs(axpy(y, dt / 2, k2)),
                        k4 = rhs(axpy(y, dt, k3));
      for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      const CompliantCornerForce f = CompliantCornerContact(m, kAirborneOnTheTyre, Pivot::kRear, y.data(), v_ref);
      friction_seen = std::max(friction_seen, std::abs(f.tangential_n));
      const double e = MechanicalEnergy(m, Pivot::kRear, y.data()) +
                       CompliantTyreEnergy(m, kAirborneOnTheTyre, Pivot::kRear, y.data()) - y[8] + y[9];
      drift = std::max(drift, std::abs(e - e0));
      work_seen = std::max(work_seen, std::abs(y[8]));
      const double gap = CompliantRelease(m, Pivot::kRear, 1, y.data());
      if (gap < 0.0) in = true;
      if (in && gap >= 0.0) left = true;
    }
    ASSERT_TRUE(left) << "the tyre never left the corner, dv " << dv;
    EXPECT_GT(friction_seen, 1.0) << dv;
    EXPECT_GT(work_seen, 1e-4 * e0) << "the motor does work through the tyre, dv " << dv;
    EXPECT_LT(drift, 1e-8 * e0) << dv;
    EXPECT_EQ(y[9], 0.0) << "nothing dissipates: no damper, no slip loss counted";
  }
}

}  // namespace
}  // namespace stepsynth
