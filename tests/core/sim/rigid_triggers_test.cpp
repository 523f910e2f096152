// The phased drive profile in the rigid model (core/sim/rigid_triggers.cpp,
// core/sim/trigger_guards.cpp): triggers are exact events with exact delays, fire
// once, fall back on their time-out, reproduce a clock-timed profile, and make
// the climb independent of the start gap.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/core/warning_expectations.hpp"

namespace stepsynth {
namespace {

using testing::Climber;
using testing::ExpectOnlyWarnings;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kClimbAccel = 6.864655;  // m/s^2, examples/climbing.toml

DrivePhase Level(std::string name, std::vector<AccelerationProfile::Knot> knots) {
  DrivePhase p;
  p.name = std::move(name);
  p.level = AccelerationProfile(std::move(knots));
  return p;
}
DrivePhase Until(DrivePhase p, TriggerKind kind, double threshold, double delay_s = 0.0) {
  p.until = Trigger{kind, threshold, delay_s, 0.0};
  return p;
}

std::vector<Event> Triggers(const Result& r) {
  std::vector<Event> out;
  for (const Event& e : r.events)
    if (e.kind == EventKind::kTrigger) out.push_back(e);
  return out;
}
std::vector<Event> WithoutTriggers(const Result& r) {
  std::vector<Event> out;
  for (const Event& e : r.events)
    if (e.kind != EventKind::kTrigger) out.push_back(e);
  return out;
}
const Sample* SampleAt(const Result& r, double t) {
  for (const Sample& s : r.trajectory)
    if (s.t_s == t) return &s;
  return nullptr;
}

/// Climber()'s four levels as phases; `first_until` ends the acceleration.
/// The later phases are the reference's 1 ms ramps and levels, clock-timed.
constexpr double kBrakeTime = 0.2075, kReaccel = 5.0, kReaccelTime = 0.2;  // Climber()'s defaults
Scenario PhasedClimber(Trigger first_until) {
  const double a = kClimbAccel;
  Scenario sc = Climber();
  sc.profile = AccelerationProfile();
  DrivePhase accelerate = Level("accelerate", {{0.0, a}});
  accelerate.until = first_until;
  sc.drive_phases = {accelerate,
                     Until(Level("brake", {{0.0, a}, {1e-3, -a}}), TriggerKind::kElapsed, kBrakeTime + 1e-3),
                     Until(Level("reaccelerate", {{0.0, -a}, {1e-3, kReaccel}}), TriggerKind::kElapsed,
                           kReaccelTime + 1e-3),
                     Level("coast", {{0.0, kReaccel}, {1e-3, 0.0}})};
  return sc;
}

TEST(RigidTriggers, PitchTriggerFiresAtItsThresholdAndSwitchesExactlyTheDelayLater) {
  const double threshold = 8.0 * kDeg;
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kPitchAbove, threshold, 0.0, 0.0});
  sc.simulation.sample_rate_hz = 0.0;  // samples only at events: the one at the trigger
  const Result now = Simulate(sc);
  const std::vector<Event> fired = Triggers(now);
  ASSERT_GE(fired.size(), 1u);
  EXPECT_EQ(fired[0].detail, "accelerate -> brake (pitch_above)");
  const Sample* at = SampleAt(now, fired[0].t_s);
  ASSERT_NE(at, nullptr);
  EXPECT_NEAR(at->theta_rad, threshold, 1e-8) << "the root of theta - threshold";
  EXPECT_GT(fired[0].t_s, 0.05);

  const double delay = 0.005;
  sc.drive_phases[0].until->delay_s = delay;
  const Result later = Simulate(sc);
  const std::vector<Event> fired_later = Triggers(later);
  ASSERT_GE(fired_later.size(), 1u);
  EXPECT_NEAR(fired_later[0].t_s - fired[0].t_s, delay, 1e-6) << "the switch comes exactly the delay later";
}

/// The accelerate phase of Climber() with its whole clock-timed profile as
/// the level and a trigger with a long delay: the pitch rises through the
/// threshold, falls back through it (and the front lands on the top) while
/// the switch is pending.
Result RunWithPendingSwitch(Trigger until) {
  const double a = kClimbAccel;
  Scenario sc = PhasedClimber(until);
  const double t2 = 0.275 + kBrakeTime;
  sc.drive_phases[0].level = AccelerationProfile({{0.0, a}, {0.274, a}, {0.275, -a}, {t2, -a}, {t2 + 1e-3, kReaccel}});
  sc.simulation.sample_rate_hz = 1000.0;
  return Simulate(sc);
}

int SignChanges(const Result& r, double t0, double t1, double (*value)(const Sample&)) {
  int changes = 0;
  double last = 0.0;
  for (const Sample& s : r.trajectory) {
    if (s.t_s < t0 || s.t_s > t1 || value(s) == 0.0) continue;
    if (last != 0.0 && (last > 0.0) != (value(s) > 0.0)) ++changes;
    last = value(s);
  }
  return changes;
}

TEST(RigidTriggers, ATriggerFiresOnceWhileItsSwitchIsPending) {
  const double threshold = 2.0 * kDeg, delay = 0.4;
  const Result r = RunWithPendingSwitch(Trigger{TriggerKind::kPitchAbove, threshold, delay, 0.0});
  const std::vector<Event> fired = Triggers(r);
  ASSERT_GE(fired.size(), 1u);
  EXPECT_EQ(fired[0].detail, "accelerate -> brake (pitch_above)");
  const double t_cross = fired[0].t_s - delay;
  static double th = threshold;
  EXPECT_GE(SignChanges(r, t_cross + 1e-3, fired[0].t_s, [](const Sample& s) { return s.theta_rad - th; }), 1)
      << "the pitch must fall back through the threshold while the switch is pending";
  int accelerate_ends = 0;
  for (const Event& e : fired) accelerate_ends += e.detail.rfind("accelerate ->", 0) == 0;
  EXPECT_EQ(accelerate_ends, 1);
}

TEST(RigidTriggers, APitchRateTriggerFiresOnceThroughALandingThatZeroesThePitchRate) {
  // theta' falls through -0.05 rad/s just after the wheelie's peak (0 would
  // hold at rest: conditions are inclusive); the front's landing on the top
  // sets theta' = 0 and it goes negative again: no second firing.
  const Result r = RunWithPendingSwitch(Trigger{TriggerKind::kPitchRateBelow, -0.05, 0.2, 0.0});
  const std::vector<Event> fired = Triggers(r);
  ASSERT_GE(fired.size(), 1u);
  EXPECT_EQ(fired[0].detail, "accelerate -> brake (pitch_rate_below)");
  bool landed_while_pending = false;
  for (const Event& e : r.events)
    landed_while_pending |= e.kind == EventKind::kLandingTop && e.t_s > fired[0].t_s - 0.2 && e.t_s < fired[0].t_s;
  EXPECT_TRUE(landed_while_pending) << "the test needs a landing while the switch is pending";
  int accelerate_ends = 0;
  for (const Event& e : fired) accelerate_ends += e.detail.rfind("accelerate ->", 0) == 0;
  EXPECT_EQ(accelerate_ends, 1);
}

TEST(RigidTriggers, TimeOutEndsThePhaseWhenTheTriggerNeverComes) {
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kPitchAbove, 60.0 * kDeg, 0.0, 0.0});
  sc.drive_phases[0].timeout_s = 0.274;
  const Result r = Simulate(sc);
  const std::vector<Event> fired = Triggers(r);
  ASSERT_GE(fired.size(), 1u);
  EXPECT_EQ(fired[0].t_s, 0.274);
  EXPECT_EQ(fired[0].detail, "accelerate -> brake (timeout)");
}

/// Same events (kind, side, time) and the same states at the common sample
/// times. The run's end is not compared: "at rest for settle_time" is checked
/// at the integrator's step ends, which the extra restarts at the switches move
/// (measured: 0.6 ms at t = 3.86 s, while the robot rolls on at 1.5 m/s).
void ExpectSameRun(const Result& a, const Result& b, double time_tol) {
  EXPECT_EQ(a.outcome, b.outcome);
  const std::vector<Event> ea = WithoutTriggers(a), eb = WithoutTriggers(b);
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ToString(ea[i]), ToString(eb[i])) << i;
    EXPECT_NEAR(ea[i].t_s, eb[i].t_s, time_tol) << ToString(ea[i]);
  }
  int compared = 0;
  for (const Sample& s : a.trajectory) {
    const Sample* other = SampleAt(b, s.t_s);
    if (other == nullptr) continue;
    ++compared;
    EXPECT_NEAR(s.x_m, other->x_m, 1e3 * time_tol) << "t = " << s.t_s;
    EXPECT_NEAR(s.theta_rad, other->theta_rad, 1e3 * time_tol) << "t = " << s.t_s;
    EXPECT_NEAR(s.delta_m, other->delta_m, 1e3 * time_tol) << "t = " << s.t_s;
  }
  EXPECT_GT(compared, 300) << "the runs must share their regular samples";
  EXPECT_NEAR(a.margins.climb_margin_m, b.margins.climb_margin_m, 1e3 * time_tol);
}

TEST(RigidTriggers, ElapsedTimeTriggersReproduceTheClockTimedProfile) {
  Scenario reference = Climber();
  reference.simulation.sample_rate_hz = 100.0;
  const Result clock = Simulate(reference);
  ASSERT_EQ(clock.outcome, Outcome::kClimbed);
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kElapsed, 0.274, 0.0, 0.0});
  sc.simulation.sample_rate_hz = 100.0;
  const Result phased = Simulate(sc);
  EXPECT_EQ(phased.warnings.size(), clock.warnings.size()) << "the same warnings as the reference";
  EXPECT_EQ(Triggers(phased).size(), 3u);
  ExpectSameRun(clock, phased, 1e-9);
}

TEST(RigidTriggers, APitchTriggerAtTheReferencePitchReproducesTheClockTimedProfile) {
  Scenario reference = Climber();
  reference.simulation.sample_rate_hz = 1000.0;  // a sample at t = 0.274 s from the dense output
  const Result clock = Simulate(reference);
  const Sample* at = nullptr;
  for (const Sample& s : clock.trajectory)
    if (std::abs(s.t_s - 0.274) < 1e-9) at = &s;
  ASSERT_NE(at, nullptr);
  ASSERT_GT(at->theta_dot_radps, 0.0) << "rising through the threshold at the reference time";
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kPitchAbove, at->theta_rad, 0.0, 0.0});
  sc.simulation.sample_rate_hz = 1000.0;
  const Result phased = Simulate(sc);
  const std::vector<Event> fired = Triggers(phased);
  ASSERT_EQ(fired.size(), 3u);
  EXPECT_NEAR(fired[0].t_s, 0.274, 1e-6);
  ExpectSameRun(clock, phased, 1e-5);
}

}  // namespace
}  // namespace stepsynth

namespace stepsynth {
namespace {

/// Climber() with a range-sensor start: cruise at the start speed until the
/// front wheel is `range` m from the riser (seen `delay` s late), then the
/// reference's four levels, clock-timed from there.
Scenario RangeStartedClimber(double gap, double range, double delay) {
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kElapsed, 0.274, 0.0, 0.0});
  sc.step.gap_m = gap;
  sc.simulation.duration_s = 10.0;
  sc.drive_phases.insert(sc.drive_phases.begin(),
                         Until(Level("approach", {{0.0, 0.0}}), TriggerKind::kRangeBelow, range, delay));
  return sc;
}

TEST(RigidTriggers, ARangeTriggeredStartClimbsAcrossStartGapsWhereTheClockTimedDesignFails) {
  // The sensor reads 0.383 m, 5 ms late at 0.098 m/s: 0.38251 m, the
  // reference's start gap 0.3825 m (to 0.01 mm).
  const double range = 0.383, delay = 0.005;
  // Measured with 1 mm steps (duration 10 s): the clock-timed design climbs
  // for start gaps 0.377 .. 0.399 m (flipped forward outside); the triggered
  // one from 0.378 m (below its sensing range it starts 5 ms after t = 0,
  // like the clock-timed one) to at least 0.800 m (0.02 m steps).
  for (double gap = 0.378; gap <= 0.700 + 1e-9; gap += 0.004) {
    EXPECT_EQ(Simulate(RangeStartedClimber(gap, range, delay)).outcome, Outcome::kClimbed) << "gap " << gap;
  }
  for (double gap : {0.370, 0.376, 0.400, 0.450, 0.500, 0.600}) {
    Scenario clock = Climber();
    clock.step.gap_m = gap;
    clock.simulation.duration_s = 10.0;
    EXPECT_NE(Simulate(clock).outcome, Outcome::kClimbed) << "gap " << gap;
  }
  Scenario at_design = Climber();
  at_design.simulation.duration_s = 10.0;
  EXPECT_EQ(Simulate(at_design).outcome, Outcome::kClimbed);
}

}  // namespace
}  // namespace stepsynth
