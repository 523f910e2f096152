// Specification of the rigid model's run (core/sim/rigid_run.cpp) at two
// configurations of issue 11's robustness samples about
// examples/optimum_0.5g_clock.toml that used to end `solver_failure` (a rear
// wheel coming down onto the corner while the brake holds the front on the
// top) and `timeout` (a rear wheel that left the corner passed through the
// riser unseen), and one that rolled back from the step with no drive left
// until the run's duration (`timeout`, now `stalled`).
#include "core/sim/rigid_run.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/sim/every_guard_oracle.hpp"

namespace stepsynth {
namespace {

/// A sample of the default robustness scatter about the clock-timed 0.5 g
/// optimum: start gap (m), the profile's three switch times (s, each a 1 ms
/// ramp) and levels (m/s^2), the tyre friction.
Scenario OptimumClockSample(double gap, double t1, double t2, double t3, double a0, double a1, double a2,
                            double tire_friction) {
  Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/optimum_0.5g_clock.toml");
  sc.step.gap_m = gap;
  sc.robot.tire_friction = tire_friction;
  sc.profile = AccelerationProfile(
      {{0.0, a0}, {t1, a0}, {t1 + 1e-3, a1}, {t2, a1}, {t2 + 1e-3, a2}, {t3, a2}, {t3 + 1e-3, 0.0}});
  return sc;
}

double EnergyBalance(const Sample& s) { return s.energy_j - s.drive_work_j + s.dissipated_j; }

bool HasEvent(const Result& r, EventKind kind, Side side) {
  for (const Event& e : r.events)
    if (e.kind == kind && e.side == side) return true;
  return false;
}

TEST(RigidRun, ARearWheelComingDownOntoTheCornerAtItsHeightWhileTheBrakeHoldsFallsBackToTheFace) {
  // Sample 238 (seed 1): the front lands on the top, the brake holds it
  // (brake_hold), the body pitches nose-up about the front axle and the rear
  // wheel comes down onto the corner with its centre 0.11 mm above the
  // corner's height, moving down at 0.1 m/s: within about 1 ms it is below
  // the corner, against the riser: stopped by the step. The hold used to set
  // the pivot's X' to 0 at each restart although the pivot (the rear) was on
  // the corner, which pushed the wheel into the corner at 0.3 mm/s; where the
  // corner's force and the held front tyre's are collinear (centre at the
  // corner's height, forces ~ 1/(z - H)) the unbooked work of that drift made
  // CVODE crawl for 10^6 steps.
  const Scenario sc = OptimumClockSample(0.8517789670423053, 0.36658758757897203, 0.8726292062469829,
                                         1.0309147186632905, 5.074873084726883, -4.382097206104572,
                                         2.625134482616103, 0.9382396107135946);
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kRearBlocked) << r.message;
  EXPECT_TRUE(HasEvent(r, EventKind::kBrakeHold, Side::kNone));
  EXPECT_TRUE(HasEvent(r, EventKind::kFellOffCorner, Side::kRear));
  EXPECT_LT(r.solver.steps, 5000);
  EXPECT_NEAR(r.end_time_s, 0.806, 0.002);
  // E - W + D stays constant through the squeeze (the drive's work booked right).
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_NEAR(EnergyBalance(r.trajectory.back()), EnergyBalance(r.trajectory.front()), 1e-6);
}

TEST(RigidRun, AWheelThatLeftTheCornerCannotPassThroughTheRiser) {
  // Sample 300 (seed 1): the rear wheel slides up the face onto the corner;
  // at the front's lift-off the contact selection drops the rear from the
  // corner too, and it moves back into the step block at once. Its guard
  // (the gap to the step) started at exactly 0, which CVODE deactivates at a
  // restart, so the wheel went into the block unseen, landed on the ground
  // inside the riser and drove through it (the run timed out at 6 s, the
  // rear 41 mm inside the step). A rigid wheel never overlaps the step:
  // checked at every sample, for both wheels.
  const Scenario sc = OptimumClockSample(0.8472621023613718, 0.3708435883506212, 0.866223432210614,
                                         1.0337717874430097, 5.0760269573927745, -4.24629159965776,
                                         2.627458525053845, 0.8988420780246513);
  const Result r = Simulate(sc);
  EXPECT_NE(r.outcome, Outcome::kTimeout) << r.message;
  EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
  const RigidModel m(sc);
  ASSERT_GT(r.trajectory.size(), 100u);
  double worst = 0.0;
  for (const Sample& s : r.trajectory) {
    const double fx = s.x_m + m.wheelbase * std::cos(s.theta_rad), fz = s.z_m + m.wheelbase * std::sin(s.theta_rad);
    worst = std::min({worst, m.step.GapToStep(s.x_m, s.z_m), m.step.GapToStep(fx, fz)});
  }
  EXPECT_GT(worst, -1e-6) << "a wheel overlapped the step by " << -worst << " m";
}

TEST(RigidRun, ARobotRollingBackFromTheStepWithNoDriveLeftHasStalled) {
  // Sample 92 (seed 1): the rear wheel bounces off the step, the robot lands
  // on both wheels on the ground and rolls back, away from the riser, at
  // 0.19 m/s with the profile finished. With both wheels down the driven
  // axle's acceleration is the profile's, 0: its speed never changes sign, so
  // the robot never reaches the step again. It used to coast until the 6 s
  // duration and end `timeout`; now `stalled`, settle_time after it started
  // to roll back.
  const Scenario sc = OptimumClockSample(0.8607032609339548, 0.37399151434622485, 0.8706526301741936,
                                         1.036004370249844, 5.068147474907286, -4.261590554283564,
                                         2.466962664931775, 0.9775662065578179);
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kStalled) << r.message;
  ASSERT_FALSE(r.events.empty());
  const Event& last = r.events.back();  // the landing on both wheels
  EXPECT_EQ(last.to.rear, Surface::kGround);
  EXPECT_EQ(last.to.front, Surface::kGround);
  EXPECT_LT(r.trajectory.back().speed_mps, 0.0);
  EXPECT_LE(r.end_time_s, last.t_s + sc.simulation.settle_time_s + 0.01);
  EXPECT_LT(r.end_time_s, sc.simulation.duration_s);
}

// The run evaluates, and the integrators scan, only the guards of its kept
// active list. Through testing::EveryGuardOracle, which evaluates every guard
// of the table at each evaluation and lets the integrators scan all of them,
// no guard value differs from the run's, and the run ends to the last bit
// where it ends alone, for every integrator and rail friction law.
TEST(RigidRun, EvaluatingEveryGuardChangesNoGuardValueAndNoResultAndEachGuardAloneReadsTheSame) {
  std::vector<std::pair<std::string, Scenario>> cases;
  for (const char* name : {"thesis_final", "climbing", "climbing_triggered", "optimum_0.5g_triggered",
                           "optimum_0.5g_clock", "robust_optimum_0.5g"})
    cases.emplace_back(name, LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name + ".toml"));
  // A brake hold (the list is kept per phase and hold): the first test's sample.
  cases.emplace_back("brake_hold", OptimumClockSample(0.8517789670423053, 0.36658758757897203, 0.8726292062469829,
                                                      1.0309147186632905, 5.074873084726883, -4.382097206104572,
                                                      2.625134482616103, 0.9382396107135946));
  for (const auto& [name, base] : cases) {
    for (IntegratorKind kind : {IntegratorKind::kCvode, IntegratorKind::kDopri5, IntegratorKind::kTsit5,
                                IntegratorKind::kEuler}) {
      for (RailFriction law : {RailFriction::kSmooth, RailFriction::kCoulomb}) {
        Scenario sc = base;
        sc.simulation.integrator = kind;
        sc.simulation.rail_friction_model = law;
        sc.simulation.sample_rate_hz = 0.0;
        SCOPED_TRACE(std::string(name) + " " + ToString(kind) + (law == RailFriction::kCoulomb ? " coulomb" : ""));
        const Result alone = RigidRun(sc).Execute();
        RigidRun run(sc);
        testing::EveryGuardOracle oracle(run);
        const Result every = run.Execute(oracle);
        EXPECT_GT(oracle.evaluations(), 0);
        EXPECT_EQ(oracle.mismatches(), 0);
        EXPECT_EQ(oracle.single_mismatches(), 0);
        EXPECT_EQ(every.outcome, alone.outcome);
        EXPECT_EQ(every.end_time_s, alone.end_time_s);
        EXPECT_EQ(every.margins.climb_margin_m, alone.margins.climb_margin_m);
        EXPECT_EQ(every.peaks.theta_max_rad, alone.peaks.theta_max_rad);
        EXPECT_EQ(every.peaks.friction_required_max, alone.peaks.friction_required_max);
        ASSERT_EQ(every.events.size(), alone.events.size());
        for (std::size_t i = 0; i < every.events.size(); ++i) {
          EXPECT_EQ(every.events[i].kind, alone.events[i].kind) << i;
          EXPECT_EQ(every.events[i].t_s, alone.events[i].t_s) << i;
        }
        EXPECT_EQ(every.solver.rhs_evals, alone.solver.rhs_evals);
        EXPECT_EQ(every.solver.steps, alone.solver.steps);
      }
    }
  }
}

}  // namespace
}  // namespace stepsynth
