// The phased drive profile in the rigid model (core/rigid_triggers.cpp,
// core/trigger_guards.cpp): triggers are exact events with exact delays, fire
// once, fall back on their time-out, reproduce a clock-timed profile, and make
// the climb independent of the start gap.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/hybrid_simulator.hpp"
#include "test_scenarios.hpp"
#include "warning_expectations.hpp"

namespace stepsynth {
namespace {

using testing::Climber;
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
Scenario PhasedClimber(Trigger first_until, double brake_time = 0.23) {
  const double a = kClimbAccel;
  Scenario sc = Climber(brake_time);
  sc.profile = AccelerationProfile();
  DrivePhase accelerate = Level("accelerate", {{0.0, a}});
  accelerate.until = first_until;
  sc.drive_phases = {accelerate,
                     Until(Level("brake", {{0.0, a}, {1e-3, -a}}), TriggerKind::kElapsed, brake_time),
                     Until(Level("reaccelerate", {{0.0, -a}, {1e-3, 5.8}}), TriggerKind::kElapsed, 0.5),
                     Level("coast", {{0.0, 5.8}, {1e-3, 0.0}})};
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

TEST(RigidTriggers, ATriggerFiresOnceEvenWhenTheConditionRecrossesDuringItsDelay) {
  // A small threshold crossed on the way up and again on the way down (the
  // front lands during the long delay), then up again: one switch only.
  const double threshold = 0.5 * kDeg;
  Scenario sc = PhasedClimber(Trigger{TriggerKind::kPitchAbove, threshold, 0.0, 0.0});
  sc.drive_phases[0].level = AccelerationProfile({{0.0, 3.0}, {0.15, 3.0}, {0.16, -3.0}, {0.3, -3.0}, {0.31, 3.0}});
  sc.drive_phases[0].until->delay_s = 0.45;
  sc.simulation.sample_rate_hz = 1000.0;
  const Result r = Simulate(sc);
  int crossings = 0;
  for (size_t i = 1; i < r.trajectory.size() && r.trajectory[i].t_s < 0.45; ++i)
    crossings += (r.trajectory[i - 1].theta_rad - threshold) * (r.trajectory[i].theta_rad - threshold) < 0.0;
  EXPECT_GE(crossings, 3) << "the test needs the pitch to recross the threshold during the delay";
  const std::vector<Event> fired = Triggers(r);
  ASSERT_GE(fired.size(), 1u);
  EXPECT_EQ(fired[0].detail, "accelerate -> brake (pitch_above)");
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

/// Same events (kind, side, time) and the same end state.
void ExpectSameRun(const Result& a, const Result& b, double time_tol) {
  EXPECT_EQ(a.outcome, b.outcome);
  const std::vector<Event> ea = WithoutTriggers(a), eb = WithoutTriggers(b);
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ToString(ea[i]), ToString(eb[i])) << i;
    EXPECT_NEAR(ea[i].t_s, eb[i].t_s, time_tol) << ToString(ea[i]);
  }
  ASSERT_FALSE(a.trajectory.empty());
  ASSERT_FALSE(b.trajectory.empty());
  EXPECT_NEAR(a.trajectory.back().x_m, b.trajectory.back().x_m, 1e3 * time_tol);
  EXPECT_NEAR(a.trajectory.back().theta_rad, b.trajectory.back().theta_rad, 1e3 * time_tol);
  EXPECT_NEAR(a.margins.climb_margin_m, b.margins.climb_margin_m, 1e3 * time_tol);
}

TEST(RigidTriggers, ElapsedTimeTriggersReproduceTheClockTimedProfile) {
  const Result clock = Simulate(Climber());
  ASSERT_EQ(clock.outcome, Outcome::kClimbed);
  const Result phased = Simulate(PhasedClimber(Trigger{TriggerKind::kElapsed, 0.274, 0.0, 0.0}));
  ExpectOnlyWarnings(phased);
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
