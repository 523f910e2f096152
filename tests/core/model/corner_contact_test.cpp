// Specification of the robot on the step's corner (core/model/corner_contact.*):
// its constrained dynamics and impacts checked by balance laws, by a second
// derivation in a polar coordinate and against SolveDynamics on flat ground.
// The single-disk closed forms are in corner_contact_disk_test.cpp.
#include "core/model/corner_contact.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector4d;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// ---------------------------------------------------------------------------
// The robot.

Scenario Robot(DriveLayout drive) {
  Scenario sc;  // the thesis's final robot
  sc.robot.drive = drive;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  return sc;
}

struct Points {
  Vector2d g, s, vg, vs;
};
Points WorldPoints(const RigidModel& m, Pivot pivot, const double* y) {
  const double p = m.PivotOffset(pivot);
  const double c = std::cos(y[2]), sn = std::sin(y[2]);
  Eigen::Matrix2d R, J;
  R << c, -sn, sn, c;
  J << 0, -1, 1, 0;
  const Vector2d P(y[0], y[1]), V(y[4], y[5]);
  const Vector2d gb(m.cog_x - p, m.cog_y), sb(m.slider_rest - y[3] - p, m.slider_height);
  return {P + R * gb, P + R * sb, V + y[6] * R * J * gb, V + y[6] * R * J * sb + R * Vector2d(-y[7], 0.0)};
}
double AngularMomentumAbout(const RigidModel& m, Pivot pivot, const double* y, const Vector2d& o) {
  const Points pt = WorldPoints(m, pivot, y);
  return (m.base_inertia + m.slider_inertia) * y[6] + m.base_mass * Cross(pt.g - o, pt.vg) +
         m.slider_mass * Cross(pt.s - o, pt.vs);
}
Vector2d LinearMomentum(const RigidModel& m, Pivot pivot, const double* y) {
  const Points pt = WorldPoints(m, pivot, y);
  return m.base_mass * pt.vg + m.slider_mass * pt.vs;
}

/// Rear axle on the corner at polar angle psi, moving along the arc at `arc`
/// m/s; the front either in the air (theta free) or on the top.
StateVector RearOnCorner(const RigidModel& m, double psi, double arc, bool front_on_top) {
  const double r = m.wheel_radius, L = m.wheelbase;
  StateVector y{};
  y[0] = m.step.riser_x_m - r * std::sin(psi);
  y[1] = m.step.height_m + r * std::cos(psi);
  y[2] = 0.35;
  y[3] = 0.01;
  y[4] = arc * std::cos(psi);
  y[5] = arc * std::sin(psi);
  y[6] = -0.8;
  y[7] = 0.3;
  if (front_on_top) {
    y[2] = std::asin((m.step.height_m + r - y[1]) / L);
    y[6] = -y[5] / (L * std::cos(y[2]));
  }
  return y;
}

/// Rear wheel on the ground, front axle on the corner at polar angle psi,
/// moving along the arc at `arc` m/s.
StateVector FrontOnCorner(const RigidModel& m, double psi, double arc) {
  const double r = m.wheel_radius, L = m.wheelbase;
  StateVector y{};
  y[1] = r;
  y[2] = std::asin((m.step.height_m + r * std::cos(psi) - r) / L);
  y[0] = m.step.riser_x_m - r * std::sin(psi) - L * std::cos(y[2]);
  y[6] = arc * std::sin(psi) / (L * std::cos(y[2]));
  y[4] = arc * std::cos(psi) + L * std::sin(y[2]) * y[6];
  y[3] = -0.01;
  y[7] = -0.2;
  return y;
}

StateVector Derivative(const RigidModel& m, const Phase& ph, Pivot pivot, double accel, const StateVector& y,
                       const StepContactOptions& opt, StepContactDynamics* out = nullptr) {
  const StepContactDynamics d = SolveStepContactDynamics(m, ph, pivot, accel, y.data(), opt);
  StateVector f{};
  for (int i = 0; i < 4; ++i) f[i] = y[4 + i], f[4 + i] = d.qdd(i);
  f[8] = d.contact_power;
  f[9] = d.dissipation_power;
  if (out) *out = d;
  return f;
}

/// Total external force and moment about the corner from the contact forces
/// (acting at the contact points: the wheels are massless) and gravity equal
/// the rates of the linear and angular momentum (by central differences).
void ExpectBalance(const RigidModel& m, const Phase& ph, Pivot pivot, double accel, const StateVector& y) {
  const StepContactOptions opt;
  StepContactDynamics d;
  const StateVector f = Derivative(m, ph, pivot, accel, y, opt, &d);
  ASSERT_TRUE(d.ok);
  const double eps = 1e-6;
  StateVector yp = y, ym = y;
  for (int i = 0; i < kStateSize; ++i) yp[i] += eps * f[i], ym[i] -= eps * f[i];
  const Vector2d corner(m.step.riser_x_m, m.step.height_m);
  const Vector2d dp = (LinearMomentum(m, pivot, yp.data()) - LinearMomentum(m, pivot, ym.data())) / (2 * eps);
  const double dl = (AngularMomentumAbout(m, pivot, yp.data(), corner) -
                     AngularMomentumAbout(m, pivot, ym.data(), corner)) / (2 * eps);
  Vector2d force(0.0, -m.total_mass * kGravity);
  const Points pt = WorldPoints(m, pivot, y.data());
  double moment = Cross((m.base_mass * pt.g + m.slider_mass * pt.s) / m.total_mass - corner, force);
  const Surface surf[2] = {ph.rear, ph.front};
  for (int w = 0; w < 2; ++w) {
    if (surf[w] == Surface::kNone) continue;
    const AxlePoint a = ComputeAxlePoint(m, pivot, w, y.data());
    const StepContactFrame fr = SurfaceFrame(m.step, surf[w], a.position.x(), a.position.y());
    const Vector2d n(fr.normal_x, fr.normal_z), t(fr.tangent_x, fr.tangent_z);
    const Vector2d fw = d.load[w] * n + d.tangential[w] * t;
    const Vector2d contact = a.position - m.wheel_radius * n;
    force += fw;
    moment += Cross(contact - corner, fw);
  }
  EXPECT_NEAR(dp.x(), force.x(), 1e-6 * m.total_mass * kGravity) << ph.Name();
  EXPECT_NEAR(dp.y(), force.y(), 1e-6 * m.total_mass * kGravity) << ph.Name();
  EXPECT_NEAR(dl, moment, 1e-6 * m.total_mass * kGravity * m.wheelbase) << ph.Name();
}

TEST(CornerContact, ForcesAndMomentsBalanceTheMomentumRates) {
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    const RigidModel m(Robot(drive));
    Phase air_corner{Surface::kCorner, Surface::kNone};
    Phase corner_top{Surface::kCorner, Surface::kTop};
    Phase ground_corner{Surface::kGround, Surface::kCorner};
    ExpectBalance(m, air_corner, Pivot::kRear, 2.0, RearOnCorner(m, 0.7, 0.4, false));
    ExpectBalance(m, corner_top, Pivot::kRear, -1.0, RearOnCorner(m, 0.5, 0.3, true));
    ExpectBalance(m, ground_corner, Pivot::kRear, 1.5, FrontOnCorner(m, 0.9, 0.5));
    Phase sliding = air_corner;
    sliding.corner_slip = CornerSlip::kSlideBackward;
    ExpectBalance(m, sliding, Pivot::kRear, 2.0, RearOnCorner(m, 0.7, 0.4, false));
  }
}

TEST(CornerContact, TangentialForcesFollowTheDriveAndCoulomb) {
  const RigidModel rear(Robot(DriveLayout::kRear));
  const StepContactOptions opt;
  const Phase ground_corner{Surface::kGround, Surface::kCorner};
  const StateVector y = FrontOnCorner(rear, 0.9, 0.5);
  const StepContactDynamics d = SolveStepContactDynamics(rear, ground_corner, Pivot::kRear, 1.5, y.data(), opt);
  EXPECT_EQ(d.drive_wheel, 0);
  EXPECT_EQ(d.tangential[1], 0.0);  // an undriven massless wheel passes only its normal force
  EXPECT_NEAR(d.qdd(0), 1.5, 1e-12);  // the rear axle follows the profile
  EXPECT_EQ(d.friction_required, 0.0);
  // A driven rear wheel on the corner follows the profile along the arc.
  const Phase air_corner{Surface::kCorner, Surface::kNone};
  const StateVector yc = RearOnCorner(rear, 0.7, 0.4, false);
  const StepContactDynamics dc = SolveStepContactDynamics(rear, air_corner, Pivot::kRear, 2.0, yc.data(), opt);
  const StepContactFrame f = rear.step.CornerFrame(yc[0], yc[1]);
  const double arc_accel = f.tangent_x * dc.qdd(0) + f.tangent_z * dc.qdd(1);
  EXPECT_NEAR(arc_accel, 2.0, 1e-9);
  EXPECT_NEAR(dc.friction_required, std::abs(dc.tangential[0]) / dc.load[0], 1e-12);
  // Sliding: the tangential force is mu N against the slip.
  Phase slide = air_corner;
  slide.corner_slip = CornerSlip::kSlideForward;
  const StepContactDynamics ds = SolveStepContactDynamics(rear, slide, Pivot::kRear, 2.0, yc.data(), opt);
  EXPECT_EQ(ds.drive_wheel, -1);
  EXPECT_NEAR(ds.tangential[0], -opt.tire_friction * ds.load[0], 1e-12);
}

TEST(CornerContact, AtTheCornersHeightWithTheFrontDrivenOnTheTopTheAccelerationsStayFinite) {
  // Rear axle on the corner level with it (psi = pi/2), front driven on the
  // top: the corner's normal force (horizontal, through the corner) and the
  // front tyre's drive force (horizontal, at the top's height H) lie on one
  // line, so the bordered system is singular exactly there. Off it, at a
  // height e above the corner, the corner's normal n = (-cos, e / r) gives the
  // squeeze pair a lever arm of order e: the two multipliers grow as 1/e in
  // opposite senses, their sum (the net horizontal force) and the
  // accelerations stay finite and continuous through e = 0 (the integrator
  // must be able to cross it: issue 11's solver_failure samples stalled
  // there, and a wheel switching from the face to the corner starts on it).
  const RigidModel m(Robot(DriveLayout::kFront));
  const StepContactOptions opt;
  const Phase corner_top{Surface::kCorner, Surface::kTop};
  auto at = [&](double e) {
    const double psi = std::acos(e / m.wheel_radius);
    StateVector y = RearOnCorner(m, psi, -0.1, true);  // moving down the arc
    return SolveStepContactDynamics(m, corner_top, Pivot::kRear, 0.0, y.data(), opt);
  };
  const StepContactDynamics exact = at(0.0);
  ASSERT_TRUE(exact.ok);
  EXPECT_EQ(exact.drive_wheel, 1);
  for (double e : {1e-6, 1e-7}) {
    const StepContactDynamics above = at(e), below = at(-e);
    ASSERT_TRUE(above.ok && below.ok);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(above.qdd(i), exact.qdd(i), 1e-3 * (1.0 + std::abs(exact.qdd(i)))) << i << " at e = " << e;
      EXPECT_NEAR(below.qdd(i), exact.qdd(i), 1e-3 * (1.0 + std::abs(exact.qdd(i)))) << i << " at e = " << -e;
    }
    // The squeeze: load * e is the same on both sides, with opposite signs.
    EXPECT_NEAR(above.load[0] * e, -below.load[0] * e, 1e-3 * std::abs(above.load[0] * e));
    EXPECT_GT(std::abs(above.load[0]), 1e3 * m.total_mass * kGravity * 1e-6 / e);
  }
  const StepContactDynamics a6 = at(1e-6), a7 = at(1e-7);
  EXPECT_NEAR(a7.load[0] / a6.load[0], 10.0, 0.1);  // ~ 1 / e
}

TEST(CornerContact, PolarCoordinateDerivationAgreesAndItsMassMatrixIsSymmetric) {
  const RigidModel m(Robot(DriveLayout::kFront));  // rear undriven: no tangential force
  const StepContactOptions opt;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> psi(0.05, 1.5), speed(-1.0, 1.0), angle(-0.5, 1.0);
  for (int i = 0; i < 200; ++i) {
    StateVector y = RearOnCorner(m, psi(rng), speed(rng), false);
    y[2] = angle(rng), y[6] = 3 * speed(rng), y[3] = 0.05 * speed(rng), y[7] = speed(rng);
    const Phase ph{Surface::kCorner, Surface::kNone};
    const PolarCornerDynamics polar = SolvePolarCornerDynamics(m, Pivot::kRear, y.data());
    EXPECT_LT((polar.mass - polar.mass.transpose()).norm(), 1e-14 * polar.mass.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(polar.mass).eigenvalues().minCoeff(), 0.0);
    // The polar derivation is for a frictionless rail.
    Scenario sc = Robot(DriveLayout::kFront);
    sc.slider.rail_friction = 0.0;
    const RigidModel mf(sc);
    const PolarCornerDynamics p2 = SolvePolarCornerDynamics(mf, Pivot::kRear, y.data());
    const StepContactDynamics d = SolveStepContactDynamics(mf, ph, Pivot::kRear, 0.0, y.data(), opt);
    ASSERT_TRUE(d.ok);
    EXPECT_LT((d.qdd - p2.qdd).norm(), 1e-9 * (1.0 + p2.qdd.norm()));
    EXPECT_NEAR(d.load[0], p2.normal_force, 1e-9 * mf.total_mass * kGravity);
  }
}

/// Flat phases, consistent states: the multiplier solver gives SolveDynamics's answer.
TEST(CornerContact, OnFlatGroundItReproducesSolveDynamics) {
  const StepContactOptions opt;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    Scenario sc = Robot(drive);
    sc.slider.rail_friction = 0.3;  // exercised through the delta row
    const RigidModel m(sc);
    const double straddle = std::asin(m.step.height_m / m.wheelbase);
    struct Case {
      Phase phase;
      Pivot pivot;
    };
    const Case cases[] = {
        {{Surface::kGround, Surface::kGround}, Pivot::kRear},
        {{Surface::kGround, Surface::kNone}, Pivot::kRear},
        {{Surface::kNone, Surface::kTop}, Pivot::kFront},
        {{Surface::kGround, Surface::kTop}, Pivot::kRear},
        {{Surface::kTop, Surface::kTop}, Pivot::kRear},
        {{Surface::kNone, Surface::kNone}, Pivot::kRear},
        {{Surface::kGround, Surface::kGround, SliderState::kAtRearStop}, Pivot::kRear},
        {{Surface::kGround, Surface::kNone, SliderState::kLocked}, Pivot::kRear},
    };
    for (const Case& c : cases) {
      for (int i = 0; i < 20; ++i) {
        StateVector y{};
        y[0] = 0.1 * u(rng), y[1] = 0.05, y[2] = 0.5 * u(rng), y[3] = 0.03 * u(rng);
        for (int k = 4; k < 8; ++k) y[k] = u(rng);
        if (c.phase.ContactCount() > 0) y[5] = 0.0;
        if (c.phase.ContactCount() == 2) y[2] = c.phase.front == c.phase.rear ? 0.0 : straddle, y[6] = 0.0;
        if (c.phase.slider != SliderState::kFree) y[7] = 0.0;
        const double a = 2.0 * u(rng);
        const Dynamics ref = SolveDynamics(m, c.phase, c.pivot, a, y.data());
        const StepContactDynamics d = SolveStepContactDynamics(m, c.phase, c.pivot, a, y.data(), opt);
        ASSERT_TRUE(d.ok && ref.ok);
        const std::string what = c.phase.Name() + " drive " + std::to_string(static_cast<int>(drive));
        EXPECT_LT((d.qdd - ref.qdd).norm(), 1e-9 * (1.0 + ref.qdd.norm())) << what;
        const double tol = 1e-9 * m.total_mass * kGravity;
        EXPECT_NEAR(d.load[0] + d.load[1], ref.rear_load + ref.front_load, tol) << what;
        EXPECT_NEAR(d.tangential[0] + d.tangential[1], ref.traction, tol) << what;
        if (drive != DriveLayout::kAll) {  // AWD splits the traction differently; the motion is the same
          EXPECT_NEAR(d.load[0], ref.rear_load, tol) << what;
          EXPECT_NEAR(d.contact_power, ref.drive_power, 1e-9) << what;
        }
        EXPECT_NEAR(d.stop_force, ref.stop_force, tol) << what;
        EXPECT_NEAR(d.rail_normal, ref.rail_normal, tol) << what;
      }
    }
  }
}

TEST(CornerContact, OnFlatGroundImpactsReproduceSolveImpact) {
  const RigidModel m(Robot(DriveLayout::kRear));
  const Phase both{Surface::kGround, Surface::kGround};
  int compared = 0;
  for (double pitch_rate : {-0.1, -0.3, -0.6, -1.0, -1.7}) {
    for (double slider_rate : {-0.4, 0.0, 0.4}) {
      StateVector y{};
      y[1] = m.wheel_radius, y[4] = 0.6, y[6] = pitch_rate, y[7] = slider_rate;
      for (int drive_wheel : {-1, 0}) {
        // SolveImpact has no friction limit: compare where it needs no pull, with an ample mu.
        const ImpactSolution ref = SolveImpact(m, both, Pivot::kRear, y.data(), drive_wheel);
        if (!ref.ok || ref.rear_impulse < 0.0 || ref.front_impulse < 0.0) continue;
        const StepImpactSolution imp = SolveStepImpact(m, both, Pivot::kRear, y.data(), drive_wheel, 1e6);
        ASSERT_TRUE(imp.ok);
        EXPECT_FALSE(imp.slid);
        EXPECT_LT((imp.qd_after - ref.qd_after).norm(), 1e-12);
        EXPECT_NEAR(imp.normal_impulse[0], ref.rear_impulse, 1e-12);
        EXPECT_NEAR(imp.normal_impulse[1], ref.front_impulse, 1e-12);
        EXPECT_NEAR(imp.drive_work, ref.drive_work, 1e-12);
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 4);
}

TEST(CornerContact, LandingOnTheCornerKeepsAngularMomentumAboutItAndLosesEnergy) {
  const RigidModel m(Robot(DriveLayout::kFront));  // the rear wheel passes no tangential impulse
  StateVector y = RearOnCorner(m, 0.6, 0.0, false);
  y[4] = 0.5, y[5] = -0.7, y[6] = -1.2, y[7] = 0.3;  // coming down onto the corner
  const Vector2d corner(m.step.riser_x_m, m.step.height_m);
  const Phase after{Surface::kCorner, Surface::kNone};
  const StepImpactSolution imp = SolveStepImpact(m, after, Pivot::kRear, y.data(), -1, 0.8);
  ASSERT_TRUE(imp.ok);
  StateVector ya = y;
  for (int i = 0; i < 4; ++i) ya[4 + i] = imp.qd_after(i);
  EXPECT_NEAR(AngularMomentumAbout(m, Pivot::kRear, ya.data(), corner),
              AngularMomentumAbout(m, Pivot::kRear, y.data(), corner), 1e-12);
  EXPECT_NEAR(imp.normal_velocity[0], 0.0, 1e-12);
  EXPECT_GT(imp.normal_impulse[0], 0.0);
  EXPECT_LT(MechanicalEnergy(m, Pivot::kRear, ya.data()), MechanicalEnergy(m, Pivot::kRear, y.data()));
  // The slider's rail momentum is kept: the impulse has no delta component.
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(m, Pivot::kRear, y.data()).mass;
  EXPECT_NEAR((M * imp.qd_after)(3), (M * Vector4d(y[4], y[5], y[6], y[7]))(3), 1e-12);
}

// Restitution at the corner (simulation.corner_restitution, docs/model.md
// section 9): one frictionless contact with normal row n (n . qd the normal
// velocity) and mass matrix M. By hand: the plastic impulse is
// P0 = -m_eff v_n with m_eff = 1 / (n^T M^-1 n); with restitution e the
// contact leaves at -e v_n, so P = (1 + e) P0, qd+ = qd + M^-1 n P, and the
// energy lost is (1 - e^2) m_eff v_n^2 / 2 (none at e = 1). No tangential
// impulse: the angular momentum about the corner is kept.
TEST(CornerContact, RestitutionAtTheCornerMatchesTheClosedForm) {
  const RigidModel m(Robot(DriveLayout::kRear));  // the front passes no tangential impulse
  const Phase after{Surface::kNone, Surface::kCorner};
  StateVector y = FrontOnCorner(m, 0.7, 0.0);  // the front on the corner, the rear in the air
  y[1] += 0.004;                               // (the rear axle lifted, the front kept on the corner)
  y[2] = std::asin((m.step.height_m + m.wheel_radius * std::cos(0.7) - y[1]) / m.wheelbase);
  y[0] = m.step.riser_x_m - m.wheel_radius * std::sin(0.7) - m.wheelbase * std::cos(y[2]);
  y[4] = 1.3, y[5] = 0.05, y[6] = -0.4, y[7] = 0.2;  // forward into the corner, nose down
  const AxlePoint axle = ComputeAxlePoint(m, Pivot::kRear, 1, y.data());
  const StepContactFrame f = m.step.CornerFrame(axle.position.x(), axle.position.y());
  ASSERT_NEAR(f.distance_m, m.wheel_radius, 1e-12);
  const Vector4d n = axle.jacobian.transpose() * Vector2d(f.normal_x, f.normal_z);
  const Vector4d qd(y[4], y[5], y[6], y[7]);
  const double vn = n.dot(qd);
  ASSERT_LT(vn, -0.5);
  const Matrix4d M = ComputeMassMatrixAndBias(m, Pivot::kRear, y.data()).mass;
  const Vector4d Minv_n = M.ldlt().solve(n);
  const double m_eff = 1.0 / n.dot(Minv_n);
  const Vector2d corner(m.step.riser_x_m, m.step.height_m);
  const double e_before = MechanicalEnergy(m, Pivot::kRear, y.data());
  for (double e : {0.0, 0.2, 0.5, 1.0}) {
    const StepImpactSolution imp =
        SolveStepImpact(m, after, Pivot::kRear, y.data(), -1, 0.8, std::nan(""), {0.0, -e * vn});
    ASSERT_TRUE(imp.ok) << e;
    const double p = -(1.0 + e) * m_eff * vn;
    EXPECT_NEAR(imp.normal_impulse[1], p, 1e-12 * p) << e;
    EXPECT_NEAR(imp.normal_velocity[1], -e * vn, 1e-12) << e;
    EXPECT_LT((imp.qd_after - (qd + Minv_n * p)).norm(), 1e-12) << e;
    EXPECT_EQ(imp.tangential_impulse[1], 0.0) << e;
    StateVector ya = y;
    for (int i = 0; i < 4; ++i) ya[4 + i] = imp.qd_after(i);
    const double loss = e_before - MechanicalEnergy(m, Pivot::kRear, ya.data());
    EXPECT_NEAR(loss, 0.5 * (1.0 - e * e) * m_eff * vn * vn, 1e-12) << e;
    EXPECT_GE(loss, -1e-12) << e;  // never gained
    EXPECT_NEAR(AngularMomentumAbout(m, Pivot::kRear, ya.data(), corner),
                AngularMomentumAbout(m, Pivot::kRear, y.data(), corner), 1e-12)
        << e;
  }
  // e = 0 is the plastic impact, bit for bit (the default path).
  const StepImpactSolution plastic = SolveStepImpact(m, after, Pivot::kRear, y.data(), -1, 0.8);
  const StepImpactSolution zero = SolveStepImpact(m, after, Pivot::kRear, y.data(), -1, 0.8, std::nan(""), {0.0, 0.0});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(plastic.qd_after(i), zero.qd_after(i));
  EXPECT_EQ(plastic.normal_impulse[1], zero.normal_impulse[1]);
}

TEST(CornerContact, ADrivenWheelHoldingItsSpeedSlidesBeyondTheFrictionCone) {
  const Phase after{Surface::kGround, Surface::kCorner};
  // A front-drive robot: the corner wheel holds its rim speed if friction allows.
  const RigidModel f(Robot(DriveLayout::kFront));
  StateVector yf = FrontOnCorner(f, 0.9, 0.0);
  yf[4] = 0.8, yf[6] = 0.0;
  const AxlePoint axle = ComputeAxlePoint(f, Pivot::kRear, 1, yf.data());
  const StepContactFrame fr = f.step.CornerFrame(axle.position.x(), axle.position.y());
  const double rim = fr.tangent_x * axle.velocity.x() + fr.tangent_z * axle.velocity.y();
  const StepImpactSolution grip = SolveStepImpact(f, after, Pivot::kRear, yf.data(), 1, 100.0);
  ASSERT_TRUE(grip.ok);
  EXPECT_FALSE(grip.slid);
  const Vector2d va = ComputeAxlePoint(f, Pivot::kRear, 1, yf.data()).jacobian * grip.qd_after;
  EXPECT_NEAR(fr.tangent_x * va.x() + fr.tangent_z * va.y(), rim, 1e-12);
  const double ratio = std::abs(grip.tangential_impulse[1]) / grip.normal_impulse[1];
  const StepImpactSolution slip = SolveStepImpact(f, after, Pivot::kRear, yf.data(), 1, 0.5 * ratio);
  ASSERT_TRUE(slip.ok);
  EXPECT_TRUE(slip.slid);
  EXPECT_NEAR(std::abs(slip.tangential_impulse[1]), 0.5 * ratio * slip.normal_impulse[1], 1e-12);
  for (const StepImpactSolution* s : {&grip, &slip}) {  // energy never gained (the drive's work counted)
    StateVector ya = yf;
    for (int i = 0; i < 4; ++i) ya[4 + i] = s->qd_after(i);
    EXPECT_LE(MechanicalEnergy(f, Pivot::kRear, ya.data()),
              MechanicalEnergy(f, Pivot::kRear, yf.data()) + s->drive_work + 1e-12);
  }
}

/// RK4 with the multiplier solver: the holonomic corner constraint is kept
/// and, undriven and frictionless, energy is conserved; driven, the energy
/// change equals the drive's work.
TEST(CornerContact, IntegratedOnTheCornerEnergyIsConservedOrEqualsTheDriveWork) {
  for (DriveLayout drive : {DriveLayout::kFront, DriveLayout::kRear}) {
    Scenario sc = Robot(drive);
    sc.slider.damping_nspm = 0.0;
    sc.slider.rail_friction = 0.0;
    sc.slider.rail_min_m = -1.0, sc.slider.rail_max_m = 1.0;
    const RigidModel m(sc);
    StepContactOptions opt;
    opt.stabilisation_rate = 0.0;
    const Phase ph{Surface::kCorner, Surface::kNone};
    StateVector y = RearOnCorner(m, 0.8, 0.6, false);
    const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
    const double accel = drive == DriveLayout::kRear ? 1.0 : 0.0;
    const double dt = 1e-4;
    for (int step = 0; step < 1000; ++step) {
      const StateVector k1 = Derivative(m, ph, Pivot::kRear, accel, y, opt);
      StateVector tmp;
      auto add = [&](const StateVector& k, double c) {
        for (int i = 0; i < kStateSize; ++i) tmp[i] = y[i] + c * k[i];
        return tmp;
      };
      const StateVector k2 = Derivative(m, ph, Pivot::kRear, accel, add(k1, dt / 2), opt);
      const StateVector k3 = Derivative(m, ph, Pivot::kRear, accel, add(k2, dt / 2), opt);
      const StateVector k4 = Derivative(m, ph, Pivot::kRear, accel, add(k3, dt), opt);
      for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    const StepContactFrame f = m.step.CornerFrame(y[0], y[1]);
    EXPECT_NEAR(f.distance_m, m.wheel_radius, 1e-9);
    const double e1 = MechanicalEnergy(m, Pivot::kRear, y.data());
    EXPECT_NEAR(e1 - e0, y[8], 1e-8) << "drive " << static_cast<int>(drive);
    if (drive == DriveLayout::kFront) EXPECT_EQ(y[8], 0.0);
    else EXPECT_GT(std::abs(y[8]), 1e-4);
  }
}

// robot.traction = "slip" (core/model/tyre_slip.hpp): a flat driven tyre
// that slips passes mu N against its slip. On flat ground the multiplier
// solver's rows reproduce SolveDynamics's other derivation (the equations
// orthogonal to the contact forces' span), the power split included.
TEST(CornerContact, WithAFlatTyreSlippingItReproducesSolveDynamicsSlipPath) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    Scenario sc = Robot(drive);
    sc.robot.traction = Traction::kSlip;
    sc.slider.rail_friction = 0.3;
    const RigidModel m(sc);
    StepContactOptions opt;
    opt.tire_friction = m.tire_friction;
    const double straddle = std::asin(m.step.height_m / m.wheelbase);
    struct Case {
      Phase phase;
      Pivot pivot;
    };
    const Case cases[] = {
        {{Surface::kGround, Surface::kGround}, Pivot::kRear},
        {{Surface::kGround, Surface::kNone}, Pivot::kRear},
        {{Surface::kNone, Surface::kTop}, Pivot::kFront},
        {{Surface::kGround, Surface::kTop}, Pivot::kRear},
        {{Surface::kGround, Surface::kGround, SliderState::kAtRearStop}, Pivot::kRear},
    };
    for (const Case& base : cases) {
      for (Slip slip : {Slip::kForward, Slip::kBackward}) {
        Case c = base;
        c.phase.slip = slip;
        for (int i = 0; i < 10; ++i) {
          StateVector y{};
          y[0] = 0.1 * u(rng), y[1] = 0.05, y[2] = 0.5 * u(rng), y[3] = 0.03 * u(rng);
          for (int k = 4; k < 8; ++k) y[k] = u(rng);
          y[5] = 0.0;
          if (c.phase.ContactCount() == 2) y[2] = c.phase.front == c.phase.rear ? 0.0 : straddle, y[6] = 0.0;
          if (c.phase.slider != SliderState::kFree) y[7] = 0.0;
          const double a = 2.0 * u(rng);
          opt.rim_speed_mps = 1.5 * u(rng);
          const Dynamics ref = SolveDynamics(m, c.phase, c.pivot, a, y.data(), opt.rim_speed_mps);
          const StepContactDynamics d = SolveStepContactDynamics(m, c.phase, c.pivot, a, y.data(), opt);
          ASSERT_TRUE(d.ok && ref.ok);
          const std::string what = c.phase.Name() + " drive " + std::to_string(static_cast<int>(drive));
          EXPECT_EQ(d.drive_wheel, -1) << what;  // no axle follows the profile while its tyre slips
          EXPECT_LT((d.qdd - ref.qdd).norm(), 1e-9 * (1.0 + ref.qdd.norm())) << what;
          const double tol = 1e-9 * m.total_mass * kGravity;
          EXPECT_NEAR(d.load[0], ref.rear_load, tol) << what;
          EXPECT_NEAR(d.load[1], ref.front_load, tol) << what;
          EXPECT_NEAR(d.tangential[0], ref.rear_traction, tol) << what;
          EXPECT_NEAR(d.tangential[1], ref.front_traction, tol) << what;
          EXPECT_NEAR(d.contact_power, ref.drive_power, 1e-9) << what;
          EXPECT_NEAR(d.slip_power, ref.slip_power, 1e-9) << what;
          EXPECT_NEAR(d.dissipation_power, ref.dissipation_power, 1e-9) << what;
        }
      }
    }
  }
}

// Beside a wheel on the corner, the slipping ground tyre passes mu N against
// its slip, the forces still balance the momentum rates, and the motor's
// power splits into the work on the body and a slip loss >= 0. With
// all-wheel drive the driven wheel on the corner then follows the profile.
TEST(CornerContact, ASlippingGroundTyreBesideTheCornerPassesMuNAgainstItsSlip) {
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kAll}) {
    Scenario sc = Robot(drive);
    sc.robot.traction = Traction::kSlip;
    const RigidModel m(sc);
    StepContactOptions opt;  // mu 0.8, as ExpectBalance's
    Phase ph{Surface::kGround, Surface::kCorner};
    ph.slip = Slip::kBackward;  // the rims spin ahead of the rear axle
    const StateVector y = FrontOnCorner(m, 0.9, 0.5);
    opt.rim_speed_mps = y[4] + 0.7;
    const StepContactDynamics d = SolveStepContactDynamics(m, ph, Pivot::kRear, 1.5, y.data(), opt);
    ASSERT_TRUE(d.ok);
    EXPECT_EQ(d.drive_wheel, drive == DriveLayout::kAll ? 1 : -1);
    EXPECT_GT(d.load[0], 0.0);
    EXPECT_NEAR(d.tangential[0], opt.tire_friction * d.load[0], 1e-12);  // forward, against the wheelspin
    if (drive == DriveLayout::kRear) EXPECT_EQ(d.tangential[1], 0.0);
    ExpectBalance(m, ph, Pivot::kRear, 1.5, y);
    // F (v_rim + r theta') by the motor, F (v_rim - v_axle) of it lost in the slip.
    const double F = d.tangential[0];
    const double on_body_rear = F * (y[4] + m.traction_arm * y[6]);
    EXPECT_NEAR(d.slip_power, F * (opt.rim_speed_mps - y[4]), 1e-12);
    EXPECT_GT(d.slip_power, 0.0);
    if (drive == DriveLayout::kRear) EXPECT_NEAR(d.contact_power - d.slip_power, on_body_rear, 1e-12);
    // Without the slip the rear follows the profile, as before.
    Phase rolling = ph;
    rolling.slip = Slip::kNone;
    const StepContactDynamics dr = SolveStepContactDynamics(m, rolling, Pivot::kRear, 1.5, y.data(), opt);
    EXPECT_EQ(dr.drive_wheel, 0);
    EXPECT_NEAR(dr.qdd(0), 1.5, 1e-12);
  }
}

/// RK4 with the multiplier solver, the rear tyre slipping beside the front
/// on the corner (no damper, no rail friction): the energy change equals the
/// motors' work minus the slip loss, and the loss is positive.
TEST(CornerContact, IntegratedWithTheGroundTyreSlippingEnergyIsTheDriveWorkLessTheSlipLoss) {
  Scenario sc = Robot(DriveLayout::kRear);
  sc.robot.traction = Traction::kSlip;
  sc.slider.damping_nspm = 0.0;
  sc.slider.rail_friction = 0.0;
  sc.slider.rail_min_m = -1.0, sc.slider.rail_max_m = 1.0;
  const RigidModel m(sc);
  StepContactOptions opt;
  opt.stabilisation_rate = 0.0;
  Phase ph{Surface::kGround, Surface::kCorner};
  ph.slip = Slip::kBackward;
  StateVector y = FrontOnCorner(m, 0.9, 0.4);
  const double accel = 1.0, rim0 = y[4] + 1.0;  // the rims far ahead: it slips throughout
  const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
  const double dt = 1e-4;
  double t = 0.0;
  auto derivative = [&](double ts, const StateVector& ys) {
    opt.rim_speed_mps = rim0 + accel * ts;
    return Derivative(m, ph, Pivot::kRear, accel, ys, opt);
  };
  for (int step = 0; step < 500; ++step, t += dt) {
    const StateVector k1 = derivative(t, y);
    StateVector tmp;
    auto add = [&](const StateVector& k, double c) {
      for (int i = 0; i < kStateSize; ++i) tmp[i] = y[i] + c * k[i];
      return tmp;
    };
    const StateVector k2 = derivative(t + dt / 2, add(k1, dt / 2));
    const StateVector k3 = derivative(t + dt / 2, add(k2, dt / 2));
    const StateVector k4 = derivative(t + dt, add(k3, dt));
    for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  ASSERT_LT(y[4], rim0 + accel * t);  // still slipping
  const double e1 = MechanicalEnergy(m, Pivot::kRear, y.data());
  EXPECT_NEAR(e1 - e0, y[8] - y[9], 1e-8);
  EXPECT_GT(y[9], 1e-3);  // the slip loss
}

}  // namespace
}  // namespace stepsynth
