// Specification of a wheel wedged in the step's foot (core/model/foot_contact.*):
// its forces checked against world-frame statics and Newton-Euler balances
// built here from scratch, for the rear and the front wheel by the same
// closed forms, and the lift-off of the wedged wheel (ground load 0) where
// statics puts it.
#include "core/model/foot_contact.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector4d;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Scenario Robot(DriveLayout drive, bool slider_locked) {
  Scenario sc;  // the thesis's final robot (step 1.625 in > r = 1.5 in)
  sc.robot.drive = drive;
  sc.slider.locked = slider_locked;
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
Vector2d LinearMomentum(const RigidModel& m, Pivot pivot, const double* y) {
  const Points pt = WorldPoints(m, pivot, y);
  return m.base_mass * pt.vg + m.slider_mass * pt.vs;
}
double AngularMomentumAbout(const RigidModel& m, Pivot pivot, const double* y, const Vector2d& o) {
  const Points pt = WorldPoints(m, pivot, y);
  return (m.base_inertia + m.slider_inertia) * y[6] + m.base_mass * Cross(pt.g - o, pt.vg) +
         m.slider_mass * Cross(pt.s - o, pt.vs);
}
Vector2d CentreOfMass(const RigidModel& m, Pivot pivot, const double* y) {
  const Points pt = WorldPoints(m, pivot, y);
  return (m.base_mass * pt.g + m.slider_mass * pt.s) / (m.base_mass + m.slider_mass);
}

/// The wedged axle's world position.
Vector2d Foot(const RigidModel& m) { return {m.step.riser_x_m - m.wheel_radius, m.wheel_radius}; }

/// One contact in world terms: at the axle `axle`, normal n, tangent t, and
/// the friction factor f (the tangential force is f N: sigma mu for a
/// driven tyre, 0 for an undriven one).
struct WorldContact {
  Vector2d axle, n, t;
  double f = 0.0;
};

/// World-frame statics of the robot at rest: sum of the contact forces
/// N_k (n_k + f_k t_k) = (0, W), and about the point o the moments of those
/// forces at the axles plus the motors' reaction torques arm f_k N_k balance
/// the weight's. Three contacts, three unknowns.
Eigen::Vector3d Statics(const RigidModel& m, const std::vector<WorldContact>& cs, const Vector2d& com) {
  const double W = (m.base_mass + m.slider_mass) * 9.80665;
  const Vector2d o = cs[0].axle;
  Eigen::Matrix3d A;
  Eigen::Vector3d b(0.0, W, W * (com.x() - o.x()));
  for (int k = 0; k < 3; ++k) {
    const Vector2d F = cs[k].n + cs[k].f * cs[k].t;
    A(0, k) = F.x();
    A(1, k) = F.y();
    A(2, k) = Cross(cs[k].axle - o, F) + m.traction_arm * cs[k].f;
  }
  return A.lu().solve(b);
}

/// The locked wedge at rest: the rear wedged with the front on the top, or
/// the front wedged with the rear on the ground behind it; the phase's
/// friction sign `slip` (kSlideBackward: rims forward).
struct LockedCase {
  Phase phase;
  Pivot pivot = Pivot::kRear;
  StateVector y{};
};
LockedCase Locked(const RigidModel& m, int wedged, CornerSlip slip) {
  LockedCase lc;
  lc.phase.rear = wedged == 0 ? Surface::kFoot : Surface::kGround;
  lc.phase.front = wedged == 0 ? Surface::kTop : Surface::kFoot;
  lc.phase.slider = SliderState::kLocked;
  lc.phase.corner_slip = slip;
  lc.y[3] = 0.01;
  ProjectOntoFoot(m, lc.phase, lc.pivot, lc.y.data());
  return lc;
}

std::vector<WorldContact> LockedContacts(const RigidModel& m, const LockedCase& lc, double sigma_mu) {
  const Vector2d rear(lc.y[0], lc.y[1]);
  const Vector2d front = rear + m.wheelbase * Vector2d(std::cos(lc.y[2]), std::sin(lc.y[2]));
  const Vector2d up(0, 1), fwd(1, 0), back(-1, 0);
  const bool rear_wedged = lc.phase.rear == Surface::kFoot;
  const Vector2d foot = rear_wedged ? rear : front, other = rear_wedged ? front : rear;
  const double f_foot = m.Driven(rear_wedged) ? sigma_mu : 0.0, f_other = m.Driven(!rear_wedged) ? sigma_mu : 0.0;
  return {{foot, up, fwd, f_foot}, {foot, back, up, f_foot}, {other, up, fwd, f_other}};
}

TEST(FootContact, ProjectionPutsTheWedgedAxleAtTheFootAndLocksThePoseWithTheOtherWheelDown) {
  const RigidModel m(Robot(DriveLayout::kAll, true));
  for (int wedged : {0, 1}) {
    const LockedCase lc = Locked(m, wedged, CornerSlip::kStick);
    const Vector2d rear(lc.y[0], lc.y[1]);
    const Vector2d front = rear + m.wheelbase * Vector2d(std::cos(lc.y[2]), std::sin(lc.y[2]));
    const Vector2d foot = wedged == 0 ? rear : front, other = wedged == 0 ? front : rear;
    EXPECT_NEAR((foot - Foot(m)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(other.y(), m.wheel_radius + (wedged == 0 ? m.step.height_m : 0.0), 1e-15);
  }
}

// A robot wedged with the slider locked stays at rest, its three loads those
// of statics: with the rims at rest (no tangential force) the face passes
// nothing, N_f = 0; with the rims turning forward every driven tyre pushes
// forward and up with mu N and the face holds it, N_f = mu (N_g + N_other).
TEST(FootContact, WedgedWithTheSliderLockedItStaysAtRestUnderTheLoadsOfStatics) {
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    Scenario sc = Robot(drive, true);
    const RigidModel m(sc);
    const double W = (m.base_mass + m.slider_mass) * 9.80665;
    for (int wedged : {0, 1}) {
      for (CornerSlip slip : {CornerSlip::kStick, CornerSlip::kSlideBackward, CornerSlip::kSlideForward}) {
        const LockedCase lc = Locked(m, wedged, slip);
        StepContactOptions o;
        o.tire_friction = m.tire_friction;
        const StepContactDynamics d = SolveFootDynamics(m, lc.phase, lc.pivot, lc.y.data(), o);
        ASSERT_TRUE(d.ok);
        EXPECT_LT(d.qdd.norm(), 1e-9) << "wedged " << wedged;
        const double sm = FootFrictionSign(lc.phase) * m.tire_friction;
        const Eigen::Vector3d n = Statics(m, LockedContacts(m, lc, sm), CentreOfMass(m, lc.pivot, lc.y.data()));
        EXPECT_NEAR(d.foot_ground_load, n(0), 1e-9 * W) << "wedged " << wedged << " slip " << static_cast<int>(slip);
        EXPECT_NEAR(d.foot_face_load, n(1), 1e-9 * W);
        EXPECT_NEAR(d.load[1 - wedged], n(2), 1e-9 * W);
        EXPECT_NEAR(d.load[wedged], n(0) + n(1), 1e-9 * W);
        if (slip == CornerSlip::kStick) {
          EXPECT_NEAR(d.foot_face_load, 0.0, 1e-9 * W);
        }
      }
    }
  }
}

// Free to pitch about the wedged axle (the other wheel in the air, the
// slider free and moving): the two loads and the friction are the rates of
// the linear momentum plus the weight, and the motors' reaction torque and
// the weight the rate of the angular momentum about the (fixed) axle; the
// same balance for the rear and the front wheel.
TEST(FootContact, PitchingAboutTheWedgedAxleTheForcesAreTheMomentaRates) {
  for (int wedged : {0, 1}) {
    for (CornerSlip slip : {CornerSlip::kStick, CornerSlip::kSlideBackward, CornerSlip::kSlideForward}) {
      const RigidModel m(Robot(DriveLayout::kAll, false));
      Phase ph;
      (wedged == 0 ? ph.rear : ph.front) = Surface::kFoot;
      (wedged == 0 ? ph.front : ph.rear) = Surface::kNone;
      ph.corner_slip = slip;
      const Pivot pivot = wedged == 0 ? Pivot::kRear : Pivot::kFront;
      StateVector y{};
      y[2] = wedged == 0 ? 0.4 : -0.3;
      y[3] = 0.02, y[6] = -0.7, y[7] = 0.25;
      ProjectOntoFoot(m, ph, pivot, y.data());
      StepContactOptions o;
      o.tire_friction = m.tire_friction;
      const StepContactDynamics d = SolveFootDynamics(m, ph, pivot, y.data(), o);
      ASSERT_TRUE(d.ok);
      const double h = 1e-6;
      StateVector yp = y, ym = y;
      for (int i = 0; i < 4; ++i) {
        yp[i] += h * y[4 + i], ym[i] -= h * y[4 + i];
        yp[4 + i] += h * d.qdd(i), ym[4 + i] -= h * d.qdd(i);
      }
      const Vector2d dP = (LinearMomentum(m, pivot, yp.data()) - LinearMomentum(m, pivot, ym.data())) / (2 * h);
      const Vector2d o_axle = Foot(m);
      const double dH = (AngularMomentumAbout(m, pivot, yp.data(), o_axle) -
                         AngularMomentumAbout(m, pivot, ym.data(), o_axle)) / (2 * h);
      const double W = (m.base_mass + m.slider_mass) * 9.80665;
      const double sm = FootFrictionSign(ph) * m.tire_friction;
      const double Ng = d.foot_ground_load, Nf = d.foot_face_load;
      EXPECT_NEAR(dP.x(), sm * Ng - Nf, 1e-6 * W) << "wedged " << wedged;
      EXPECT_NEAR(dP.y(), Ng + sm * Nf - W, 1e-6 * W);
      const Vector2d com = CentreOfMass(m, pivot, y.data());
      EXPECT_NEAR(dH, m.traction_arm * sm * (Ng + Nf) - W * (com.x() - o_axle.x()), 1e-6 * W * m.wheelbase);
      EXPECT_NEAR(d.tangential[wedged], sm * (Ng + Nf), 1e-9 * W);
    }
  }
}

// The lift-off of the wedged rear (ground load 0, guard kFootGroundLift):
// locked under the top with the rims turning forward, the face's friction
// mu N_f lifts the wheel; statics gives the ground load as a function of mu
// and its zero mu*, and the solver's ground load (the guard's value) changes
// sign there.
TEST(FootContact, TheWedgedWheelLiftsOffTheGroundWhereStaticsPutsIt) {
  Scenario sc = Robot(DriveLayout::kAll, true);
  // The weight forward, near the front axle: the wedged rear carries little.
  sc.robot.cog_x_m = 0.16, sc.robot.cog_y_m = 0.01;
  sc.slider.rest_m = 0.16, sc.slider.height_m = 0.02;
  const RigidModel m(sc);
  const double W = (m.base_mass + m.slider_mass) * 9.80665;
  const LockedCase lc = Locked(m, 0, CornerSlip::kSlideBackward);
  const Vector2d com = CentreOfMass(m, lc.pivot, lc.y.data());
  auto statics_ground = [&](double mu) { return Statics(m, LockedContacts(m, lc, mu), com)(0); };
  double lo = 0.0, hi = 3.0;
  ASSERT_GT(statics_ground(lo), 0.0);
  ASSERT_LT(statics_ground(hi), 0.0) << "no lift-off below mu = 3 for this robot";
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (statics_ground(mid) > 0.0 ? lo : hi) = mid;
  }
  const double mu_star = 0.5 * (lo + hi);
  auto solver_ground = [&](double mu) {
    StepContactOptions o;
    o.tire_friction = mu;
    const StepContactDynamics d = SolveFootDynamics(m, lc.phase, lc.pivot, lc.y.data(), o);
    CornerGuardValues g;
    EvaluateFootGuards(m, lc.phase, d, 0.5, g);
    EXPECT_EQ(g.value[kFootGroundLift], d.foot_ground_load);
    return d.foot_ground_load;
  };
  EXPECT_NEAR(solver_ground(mu_star), 0.0, 1e-9 * W) << "mu* = " << mu_star;
  EXPECT_GT(solver_ground(mu_star - 0.01), 0.0);
  EXPECT_LT(solver_ground(mu_star + 0.01), 0.0);
}

TEST(FootContact, TheRimsSpeedSetsTheFrictionSignAndTheReversalGuard) {
  const RigidModel driven(Robot(DriveLayout::kRear, false));
  const RigidModel undriven(Robot(DriveLayout::kFront, false));
  Phase ph;
  ph.rear = Surface::kFoot, ph.front = Surface::kNone;
  EXPECT_EQ(FootSlipFor(driven, ph, 0.3, -1.0), CornerSlip::kSlideBackward);
  EXPECT_EQ(FootSlipFor(driven, ph, -0.3, 1.0), CornerSlip::kSlideForward);
  EXPECT_EQ(FootSlipFor(driven, ph, 0.0, 2.0), CornerSlip::kSlideBackward);
  EXPECT_EQ(FootSlipFor(driven, ph, 0.0, 0.0), CornerSlip::kStick);
  EXPECT_EQ(FootSlipFor(undriven, ph, 0.3, 0.0), CornerSlip::kStick);  // nothing driven touches
  StepContactDynamics d;
  CornerGuardValues g;
  ph.corner_slip = CornerSlip::kSlideBackward;
  EvaluateFootGuards(driven, ph, d, 0.25, g);
  EXPECT_EQ(g.value[kFootRimReversal], 0.25);  // falls through 0 when the rims stop
  ph.corner_slip = CornerSlip::kSlideForward;
  EvaluateFootGuards(driven, ph, d, -0.25, g);
  EXPECT_EQ(g.value[kFootRimReversal], 0.25);
  CornerGuardValues gu;
  EvaluateFootGuards(undriven, ph, d, 0.25, gu);
  EXPECT_EQ(gu.value[kFootRimReversal], 1.0);  // inactive
}

}  // namespace
}  // namespace stepsynth
