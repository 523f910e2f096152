// The closed-form small solves (core/model/small_linear_solve.hpp) against Eigen's
// pivoted LU: on random systems of every size, and SolveDynamics against the
// test-only reference solve (solve_dynamics_reference.hpp) on random states of
// every phase, drive layout, torque model and rail friction law.
#include "core/model/small_linear_solve.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "tests/core/model/solve_dynamics_reference.hpp"

namespace stepsynth {
namespace {

TEST(SmallLinearSolve, EqualsPivotedLuOnRandomWellConditionedSystems) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n <= 4; ++n) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Matrix4d a;
      Eigen::Vector4d b;
      for (int i = 0; i < 4; ++i) {
        b(i) = u(rng);
        for (int j = 0; j < 4; ++j) a(i, j) = u(rng);
      }
      a.topLeftCorner(n, n) += 3.0 * Eigen::MatrixXd::Identity(n, n);  // keep it far from singular
      Eigen::Vector4d x = Eigen::Vector4d::Constant(123.0);
      SolveSmallSystem(n, a, b, x);
      const Eigen::VectorXd ref = a.topLeftCorner(n, n).partialPivLu().solve(b.head(n));
      EXPECT_LT((x.head(n) - ref).norm(), 1e-13 * (1.0 + ref.norm())) << "n = " << n;
      for (int i = n; i < 4; ++i) EXPECT_EQ(x(i), 123.0) << "entries past n are left alone";
    }
  }
}

TEST(SmallLinearSolve, SingularSystemGivesANonFiniteSolution) {
  for (int n = 1; n <= 3; ++n) {
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    const Eigen::Vector4d b = Eigen::Vector4d::Ones();
    Eigen::Vector4d x;
    SolveSmallSystem(n, a, b, x);
    EXPECT_FALSE(x.head(n).allFinite()) << "n = " << n;
  }
}

/// Every contact set SolveDynamics handles (no wheel on the step's corner or face).
std::vector<Phase> AllFlatPhases() {
  std::vector<Phase> out;
  const Surface surfaces[] = {Surface::kNone, Surface::kGround, Surface::kTop};
  const SliderState sliders[] = {SliderState::kFree, SliderState::kAtRearStop, SliderState::kAtFrontStop,
                                 SliderState::kLocked};
  for (Surface rear : surfaces)
    for (Surface front : surfaces)
      for (SliderState slider : sliders)
        for (Skid skid : {Skid::kNone, Skid::kRear, Skid::kFront})
          for (Slip slip : {Slip::kNone, Slip::kForward, Slip::kBackward}) {
            Phase p;
            p.rear = rear, p.front = front, p.slider = slider, p.skid = skid, p.slip = slip;
            if (skid == Skid::kRear && rear == Surface::kNone) continue;
            if (skid == Skid::kFront && front == Surface::kNone) continue;
            if (skid != Skid::kNone && slip != Slip::kNone) continue;
            out.push_back(p);
          }
  return out;
}

void ExpectNear(double a, double b, const char* what, const Phase& p) {
  EXPECT_NEAR(a, b, 1e-9 * (1.0 + std::abs(b))) << what << " in " << p.Name();
}

TEST(SmallLinearSolve, SolveDynamicsEqualsTheReferenceLuSolveOnRandomStatesOfEveryPhase) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), delta(-0.05, 0.15), speed(-2.0, 2.0),
      accel(-5.0, 5.0);
  int compared = 0;
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    for (TractionTorque torque : {TractionTorque::kExact, TractionTorque::kSimple}) {
      for (RailFriction law : {RailFriction::kSmooth, RailFriction::kCoulomb}) {
        Scenario sc;  // the thesis's final robot, with rail friction
        sc.profile = AccelerationProfile({{0.0, 0.0}});
        sc.robot.drive = drive;
        sc.simulation.traction_torque = torque;
        sc.simulation.rail_friction_model = law;
        const RigidModel model(sc);
        for (const Phase& p : AllFlatPhases()) {
          const Pivot pivot = p.RearTouches() || !p.FrontTouches() ? Pivot::kRear : Pivot::kFront;
          for (int trial = 0; trial < 10; ++trial) {
            const double y[kStateSize] = {speed(rng), 0.04,       angle(rng), delta(rng), speed(rng),
                                          speed(rng), speed(rng), speed(rng), 0.0,        0.0};
            const double a = accel(rng), rim = speed(rng);
            const testing::ReferenceSolve ref = testing::SolveDynamicsReference(model, p, pivot, a, y);
            const Dynamics d = SolveDynamics(model, p, pivot, a, y, rim);
            EXPECT_EQ(d.ok, ref.ok) << p.Name();
            if (!ref.ok) continue;
            ++compared;
            for (int i = 0; i < 4; ++i) ExpectNear(d.qdd(i), ref.qdd(i), "qdd", p);
            ExpectNear(d.rail_normal, ref.rail_normal, "rail_normal", p);
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace stepsynth
