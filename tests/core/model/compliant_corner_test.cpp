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

}  // namespace
}  // namespace stepsynth
