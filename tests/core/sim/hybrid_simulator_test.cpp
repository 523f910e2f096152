// Specification of the hybrid simulator: closed-form limits, conservation,
// convergence and event handling.
#include "core/sim/hybrid_simulator.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/sim/cvode_integrator.hpp"
#include "tests/core/sim/physics_expectations.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/core/warning_expectations.hpp"

namespace stepsynth {
namespace {

using testing::LevelCruise;
using testing::Lossless;
using testing::ThesisFinal;

const Event* FirstEvent(const Result& r, const std::string& kind) {
  for (const Event& e : r.events)
    if (ToString(e) == kind) return &e;
  return nullptr;
}
int CountEvents(const Result& r, const std::string& kind) {
  int n = 0;
  for (const Event& e : r.events) n += ToString(e) == kind;
  return n;
}

TEST(HybridSimulator, SliderOscillatesAtSqrtKOverMOnLevelGround) {
  Scenario sc = LevelCruise();
  sc.initial.delta_m = 0.002;
  sc.simulation.sample_rate_hz = 20000.0;
  sc.simulation.duration_s = 5.0;
  sc.simulation.rtol = 1e-10;
  sc.simulation.atol = 1e-12;
  const Result r = Simulate(sc);
  ASSERT_EQ(r.outcome, Outcome::kTimeout) << r.message;
  ASSERT_TRUE(r.events.empty());  // the wheels stay down, the slider stays free
  std::size_t crossings = 0;
  const double period = testing::SliderPeriodFromZeroCrossings(r, &crossings);
  ASSERT_GE(crossings, 3u);
  const double expected = 2.0 * std::numbers::pi * std::sqrt(sc.slider.mass_kg / sc.slider.stiffness_npm);
  EXPECT_NEAR(period, expected, 1e-3 * expected);
}

TEST(HybridSimulator, WheelieStartsAtTheClassicThresholdUnderASlowRamp) {
  Scenario sc = LevelCruise(0.0);
  sc.slider.locked = true;
  sc.profile = AccelerationProfile({{0.0, 0.0}, {20.0, 40.0}});  // 2 m/s^2 per second
  sc.simulation.duration_s = 10.0;
  const Result r = Simulate(sc);
  const Event* lift = FirstEvent(r, "front_liftoff");
  ASSERT_NE(lift, nullptr);
  const double threshold = testing::ClassicWheelieThreshold(sc);
  EXPECT_NEAR(sc.profile.Acceleration(lift->t_s), threshold, 0.01 * threshold);
}

/// Integrates one fixed phase with CVODE, no guards: for invariants that must
/// hold within a phase.
class FixedPhase final : public OdeSystem {
 public:
  FixedPhase(const RigidModel& model, Phase phase, Pivot pivot) : model_(model), phase_(phase), pivot_(pivot) {}
  int Rhs(double, const double* y, double* ydot) override {
    const Dynamics d = SolveDynamics(model_, phase_, pivot_, 0.0, y);
    for (int i = 0; i < 4; ++i) ydot[i] = y[4 + i], ydot[4 + i] = d.qdd(i);
    ydot[8] = d.drive_power, ydot[9] = d.dissipation_power;
    return d.ok ? 0 : -1;
  }
  int Guards(double, const double*, double* g) override {
    g[0] = 1.0;
    return 0;
  }

 private:
  const RigidModel& model_;
  Phase phase_;
  Pivot pivot_;
};

double MaxRelativeEnergyDrift(const Scenario& sc, Phase phase, Pivot pivot, StateVector y, double duration) {
  const RigidModel model(sc);
  FixedPhase system(model, phase, pivot);
  CvodeOptions opt;
  opt.rtol = 1e-12;
  opt.atol = 1e-14;
  opt.max_step = 0.01;
  CvodeIntegrator cv(kStateSize, 1, &system, opt);
  double t = 0.0;
  cv.Restart(t, y.data());
  cv.SetStopTime(duration);
  const double e0 = MechanicalEnergy(model, pivot, y.data());
  double drift = 0.0;
  while (t < duration) {
    const auto status = cv.Step(&t, y.data());
    if (status == CvodeIntegrator::StepStatus::kFailed) return INFINITY;
    drift = std::max(drift, std::abs(MechanicalEnergy(model, pivot, y.data()) - e0) / std::abs(e0));
    if (status == CvodeIntegrator::StepStatus::kReachedStop) break;
  }
  return drift;
}

TEST(HybridSimulator, EnergyIsConservedOnAFreeRollingPivotWithoutLosses) {
  Scenario sc = Lossless(ThesisFinal());
  sc.robot.drive = DriveLayout::kFront;  // the rear pivot is undriven: it rolls freely
  const RigidModel model(sc);
  Phase wheelie;
  wheelie.front = Surface::kNone;
  StateVector y{0.0, model.wheel_radius, 0.3, 0.03, 0.5, 0.0, -0.4, 0.2, 0, 0};
  EXPECT_LT(MaxRelativeEnergyDrift(sc, wheelie, Pivot::kRear, y, 2.0), 1e-6);
  Phase airborne;
  airborne.rear = airborne.front = Surface::kNone;
  StateVector fly{0.0, 0.5, 0.2, -0.02, 0.5, 1.0, 2.0, 0.3, 0, 0};
  EXPECT_LT(MaxRelativeEnergyDrift(sc, airborne, Pivot::kRear, fly, 2.0), 1e-6);
}

TEST(HybridSimulator, EnergyChangeEqualsDriveWorkMinusLossesThroughoutARun) {
  for (bool lossless : {true, false}) {
    Scenario sc = ThesisFinal();
    if (lossless) sc = Lossless(sc);
    sc.simulation.sample_rate_hz = 100.0;
    sc.simulation.rtol = 1e-10;
    sc.simulation.atol = 1e-12;
    const Result r = Simulate(sc);
    ASSERT_GT(r.trajectory.size(), 10u);
    const Sample& s0 = r.trajectory.front();
    const double e0 = s0.energy_j;
    for (const Sample& s : r.trajectory) {
      const double balance = s.energy_j - s.drive_work_j + s.dissipated_j;
      EXPECT_NEAR(balance, e0, 1e-6 * std::abs(e0)) << "t = " << s.t_s << (lossless ? " lossless" : " with losses");
    }
  }
}

TEST(HybridSimulator, EventTimesConvergeAsTolerancesTighten) {
  Scenario ref_sc = ThesisFinal();
  ref_sc.simulation.rtol = 1e-12;
  ref_sc.simulation.atol = 1e-14;
  const Result ref = Simulate(ref_sc);
  ASSERT_FALSE(ref.events.empty());
  const double t_ref = ref.events.front().t_s;
  double last_error = INFINITY;
  for (double rtol : {1e-5, 1e-7, 1e-9}) {
    Scenario sc = ThesisFinal();
    sc.simulation.rtol = rtol;
    sc.simulation.atol = rtol * 1e-2;
    const Result r = Simulate(sc);
    ASSERT_EQ(ToString(r.events.front()), ToString(ref.events.front()));
    const double error = std::abs(r.events.front().t_s - t_ref);
    EXPECT_LT(error, std::max(last_error, 1e-12)) << "rtol " << rtol;
    last_error = error;
  }
  EXPECT_LT(last_error, 1e-7);
}

TEST(HybridSimulator, EulerConvergesToCvodeAtFirstOrder) {
  Scenario ref_sc = ThesisFinal();
  ref_sc.simulation.rtol = 1e-12;
  ref_sc.simulation.atol = 1e-14;
  const double t_ref = Simulate(ref_sc).events.front().t_s;
  std::vector<double> errors;
  for (double dt : {4e-4, 2e-4, 1e-4, 5e-5}) {
    Scenario sc = ThesisFinal();
    sc.simulation.integrator = IntegratorKind::kEuler;
    sc.simulation.dt_s = dt;
    const Result r = Simulate(sc);
    ASSERT_FALSE(r.events.empty());
    errors.push_back(std::abs(r.events.front().t_s - t_ref));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    EXPECT_GT(ratio, 1.6) << "halving dt should halve the error";
    EXPECT_LT(ratio, 2.5);
  }
}

TEST(HybridSimulator, EventSequenceDoesNotDependOnTheMaximumStep) {
  // Large steps span several guard crossings; every event must still be found
  // once, in order.
  for (Scenario sc : {ThesisFinal(), LevelCruise()}) {
    if (sc.step.height_m == 0.0) {
      sc.initial.delta_m = -0.06;
      sc.slider.rail_min_m = sc.slider.rest_m - 0.03;  // hit the rear stop every swing
      sc.slider.stop_restitution = 0.8;
      sc.simulation.duration_s = 4.0;
    }
    sc.simulation.rtol = 1e-11;
    sc.simulation.atol = 1e-13;
    sc.simulation.max_step_s = 1e-3;
    const Result fine = Simulate(sc);
    sc.simulation.max_step_s = 1.0;
    const Result coarse = Simulate(sc);
    ASSERT_EQ(fine.events.size(), coarse.events.size()) << sc.name;
    ASSERT_FALSE(fine.events.empty());
    for (size_t i = 0; i < fine.events.size(); ++i) {
      EXPECT_EQ(ToString(fine.events[i]), ToString(coarse.events[i])) << sc.name << " event " << i;
      EXPECT_NEAR(fine.events[i].t_s, coarse.events[i].t_s, 1e-6) << sc.name << " event " << i;
    }
  }
}

TEST(HybridSimulator, AGrazingTouchOfTheEndStopIsFoundOnceOrNotAtAll) {
  // Undamped slider swinging from delta = -A reaches exactly +A: a stop at
  // A - eps is hit once per swing, a stop at A + eps never.
  const double amplitude = 0.04;
  for (double offset : {-1e-7, +1e-7}) {
    Scenario sc = LevelCruise();
    sc.initial.delta_m = -amplitude;
    sc.slider.rail_min_m = sc.slider.rest_m - amplitude - offset;
    sc.simulation.rtol = 1e-11;
    sc.simulation.atol = 1e-13;
    const double period = 2.0 * std::numbers::pi * std::sqrt(sc.slider.mass_kg / sc.slider.stiffness_npm);
    sc.simulation.duration_s = 0.75 * period;  // one arrival at +A
    const Result r = Simulate(sc);
    EXPECT_EQ(CountEvents(r, "rear_stop_impact"), offset < 0 ? 1 : 0) << "offset " << offset;
  }
}

TEST(HybridSimulator, ThesisFinalDesignDoesNotClimbInTheRigidModel) {
  // MODEL.md: the thesis's own design fails once the physics is consistent.
  const Result r = Simulate(ThesisFinal());
  EXPECT_FALSE(r.Climbed()) << r.FullReport();
  EXPECT_NE(FirstEvent(r, "front_liftoff"), nullptr);
}

TEST(HybridSimulator, NoImpactCreatesEnergyBeyondTheDriveWork) {
  // Plastic landings and stop impacts only dissipate; the drive's horizontal
  // impulse is booked as drive work, not as negative loss. The short-rail
  // variant puts an end-stop impact (with the drive's impulse) in every run;
  // the flat-ground runs below give the landings.
  int landings = 0;
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    for (double gap : {0.3, 0.6, 1.0, 1.313}) {
      for (bool short_rail : {false, true}) {
        Scenario sc = ThesisFinal();
        sc.robot.drive = drive;
        sc.step.gap_m = gap;
        sc.slider.height_m = 0.25;
        sc.slider.mass_kg = 0.9;
        if (short_rail) sc.slider.rail_min_m = sc.slider.rest_m - 0.01;  // rear stop 10 mm behind rest
        const Result r = Simulate(sc);
        int impacts = 0;
        for (const Event& e : r.events) {
          // -1e-7 J: a landing that puts a wheel back onto the step's face or
          // foot after the guards' 1 nm slack moves the body by up to 1 nm
          // (M g 1 nm ~ 3e-8 J); measured -5.8e-9 J (issue 26).
          EXPECT_GE(e.energy_loss_j, -1e-7) << ToString(e) << " at " << e.t_s << " s";
          const bool landing = e.kind == EventKind::kLandingGround || e.kind == EventKind::kLandingTop ||
                               e.kind == EventKind::kWedged;  // a plastic impact into the step's foot
          landings += landing;
          impacts += landing || e.kind == EventKind::kStopImpact;
        }
        if (short_rail) { EXPECT_GE(impacts, 1) << ToString(drive) << " drive, gap " << gap << " m: no impact"; }
        // kTractionExceeded: with the rear-drive robot at gap 0.6 m the rear,
        // released from the corner by the front's landing on the top, moves
        // back into the corner and lands on it (it used to pass through the
        // step unseen, issue 11); rolling over with the front driven on the
        // top then needs mu = 5.0 of the ideal rolling tyre, a warning only.
        testing::ExpectOnlyWarnings(r, {WarningKind::kFrictionCapped, WarningKind::kZenoStop,
                                        WarningKind::kInconsistentImpact, WarningKind::kTractionExceeded});
      }
    }
  }
  // Flat ground, the thesis's slider: the wheelie ends in a front landing.
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    Scenario sc = ThesisFinal();
    sc.robot.drive = drive;
    sc.step.height_m = 0.0;
    const Result r = Simulate(sc);
    for (const Event& e : r.events) {
      EXPECT_GE(e.energy_loss_j, -1e-9) << ToString(e) << " at " << e.t_s << " s";
      landings += e.kind == EventKind::kLandingGround || e.kind == EventKind::kLandingTop;
    }
    // The rear-drive front landing finds no complementary impulse set today
    // (the all-closed fallback, counted): the frictional impact law replaces it.
    testing::ExpectOnlyWarnings(r, {WarningKind::kFrictionCapped, WarningKind::kZenoStop,
                                    WarningKind::kInconsistentImpact});
  }
  EXPECT_GE(landings, 1) << "the test must exercise landings";
}

TEST(HybridSimulator, ResultsAreDeterministic) {
  const Result a = Simulate(ThesisFinal());
  const Result b = Simulate(ThesisFinal());
  // thesis_final's front wheel lands in the ghost pass with no complementary
  // impulse set (the all-closed fallback, now a counted warning).
  testing::ExpectOnlyWarnings(a, {WarningKind::kInconsistentImpact});
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
  EXPECT_EQ(a.margins.climb_margin_m, b.margins.climb_margin_m);
}

}  // namespace
}  // namespace stepsynth

namespace stepsynth {
namespace {

// ---------------------------------------------------------------- issue 14: silent wrong answers

TEST(HybridSimulator, ASliderLeavingItsEndStopAtTheStartIsFree) {
  // Before: a start on the stop zeroed the rail speed, whatever its sign.
  Scenario sc = testing::LevelCruise();
  sc.initial.delta_m = sc.slider.DeltaAtRearStop();
  sc.initial.delta_dot_mps = -0.2;  // moving forward, off the rear stop
  sc.simulation.duration_s = 0.05;
  sc.simulation.sample_rate_hz = 1000.0;
  const Result r = Simulate(sc);
  ASSERT_GE(r.trajectory.size(), 3u) << r.message;
  EXPECT_DOUBLE_EQ(r.trajectory[0].delta_dot_mps, -0.2);
  EXPECT_LT(r.trajectory[2].delta_m, sc.initial.delta_m - 1e-4);
}

TEST(HybridSimulator, TheFrictionPeakIsTheRobotsNotTheOldPhaseContinuedPastAnEvent) {
  // The integrators evaluate the guards at the end of the step in which they
  // locate a root: there the old phase runs on past its event (here the rear
  // wheels keep braking while the front has already landed on the top). Such
  // states set the peak to 1.127 with the default 50 ms step and 0.993 with
  // 0.1 ms; sampled every 10 us, the run's own peak is 0.991.
  Scenario sc = testing::Climber();
  sc.start_speed_mps = 0.0;
  sc.simulation.duration_s = 0.6;
  std::vector<double> peaks;
  for (double max_step : {0.05, 1e-4}) {
    sc.simulation.max_step_s = max_step;
    peaks.push_back(Simulate(sc).peaks.friction_required_max);
  }
  EXPECT_NEAR(peaks[0], peaks[1], 0.005) << "max_step 0.05 s: " << peaks[0] << ", 1e-4 s: " << peaks[1];
  EXPECT_LT(peaks[0], 1.0);
}

TEST(HybridSimulator, AClimbThatNeedsMoreFrictionThanTheTyresHaveIsFlagged) {
  // The climbing design needs 0.68 at its peak: with mu = 0.6 the rigid model
  // (which does not limit traction) still climbs, and says it relied on grip
  // the tyres do not have.
  Scenario sc = testing::Climber();
  sc.robot.tire_friction = 0.6;
  const Result low = Simulate(sc);
  ASSERT_EQ(low.outcome, Outcome::kClimbed) << low.message;
  ASSERT_LT(low.margins.traction_margin, 0.0);
  EXPECT_EQ(low.WarningCount(WarningKind::kTractionExceeded), 1);
  sc.robot.tire_friction = 1.0;
  const Result enough = Simulate(sc);
  ASSERT_EQ(enough.outcome, Outcome::kClimbed) << enough.message;
  EXPECT_GT(enough.margins.traction_margin, 0.0);
  EXPECT_EQ(enough.WarningCount(WarningKind::kTractionExceeded), 0);
}

TEST(HybridSimulator, TheRungeKuttaPairsGoOnFromARootLocatedOnAProfileKnot) {
  // With max_step 1 ms the climber's steps put a guard's root (handled
  // without a restart) on its profile knot at 0.275 s, or within 1e-16 s of
  // it: the next step has no length left before the stop. The stop counts as
  // reached there; the run goes on as CVODE's does.
  Scenario sc = testing::Climber();
  sc.start_speed_mps = 0.0;
  sc.simulation.duration_s = 0.6;
  sc.simulation.max_step_s = 1e-3;
  sc.simulation.integrator = IntegratorKind::kCvode;
  const Result reference = Simulate(sc);
  for (IntegratorKind kind : {IntegratorKind::kDopri5, IntegratorKind::kTsit5}) {
    sc.simulation.integrator = kind;
    const Result r = Simulate(sc);
    EXPECT_EQ(r.outcome, reference.outcome) << ToString(kind) << ": " << r.message;
    EXPECT_NEAR(r.peaks.friction_required_max, reference.peaks.friction_required_max, 1e-5) << ToString(kind);
  }
}

}  // namespace
}  // namespace stepsynth
