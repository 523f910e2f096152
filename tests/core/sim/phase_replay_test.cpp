// ReplayedProfile (core/sim/phase_replay.cpp): a triggered run's phases at its
// switch instants, as a clock-timed profile, drive the same run.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/phase_replay.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

DrivePhase Level(const char* name, std::vector<AccelerationProfile::Knot> knots, std::optional<Trigger> until) {
  DrivePhase p;
  p.name = name;
  p.level = AccelerationProfile(std::move(knots));
  p.until = until;
  return p;
}

TEST(PhaseReplay, KnotsFollowTheSwitchInstants) {
  const std::vector<DrivePhase> phases = {
      Level("a", {{0.0, 2.0}}, Trigger{TriggerKind::kPitchAbove, 0.1, 0.0, 0.0}),
      Level("b", {{0.0, 2.0}, {0.01, -3.0}}, Trigger{TriggerKind::kElapsed, 0.2, 0.0, 0.0}),
      Level("c", {{0.0, 0.0}}, std::nullopt)};
  std::vector<Event> events(2);
  events[0] = Event{0.3, EventKind::kTrigger, Side::kNone, {}, {}, 0.0, "a -> b (pitch_above)"};
  events[1] = Event{0.5, EventKind::kTrigger, Side::kNone, {}, {}, 0.0, "b -> c (elapsed)"};
  const AccelerationProfile p = ReplayedProfile(phases, events);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.29), 2.0);
  EXPECT_NEAR(p.Acceleration(0.305), 2.0 - 5.0 * 0.005 / 0.01, 1e-12) << "on the level's own ramp";
  EXPECT_DOUBLE_EQ(p.Acceleration(0.4), -3.0);
  EXPECT_DOUBLE_EQ(p.Acceleration(0.6), 0.0);
  EXPECT_TRUE(ReplayedProfile({}, events).knots().empty());
}

TEST(PhaseReplay, TheReplayedProfileDrivesTheTriggeredRun) {
  constexpr double a = 6.864655, kDeg = std::numbers::pi / 180.0;
  Scenario sc = testing::Climber();
  sc.profile = AccelerationProfile();
  sc.drive_phases = {Level("accelerate", {{0.0, a}}, Trigger{TriggerKind::kPitchAbove, 8.0 * kDeg, 0.003, 0.0}),
                     Level("brake", {{0.0, a}, {1e-3, -a}}, Trigger{TriggerKind::kElapsed, 0.2085, 0.0, 0.0}),
                     Level("reaccelerate", {{0.0, -a}, {1e-3, 5.0}}, Trigger{TriggerKind::kElapsed, 0.201, 0.0, 0.0}),
                     Level("coast", {{0.0, 5.0}, {1e-3, 0.0}}, std::nullopt)};
  const Result triggered = Simulate(sc);
  Scenario replay = sc;
  replay.profile = ReplayedProfile(sc.drive_phases, triggered.events);
  replay.drive_phases.clear();
  const Result clock = Simulate(replay);
  EXPECT_EQ(clock.outcome, triggered.outcome);
  std::vector<Event> te;
  for (const Event& e : triggered.events)
    if (e.kind != EventKind::kTrigger) te.push_back(e);
  ASSERT_EQ(te.size(), clock.events.size());
  for (size_t i = 0; i < te.size(); ++i) {
    EXPECT_EQ(ToString(te[i]), ToString(clock.events[i]));
    EXPECT_NEAR(te[i].t_s, clock.events[i].t_s, 1e-5) << ToString(te[i]);
  }
}

}  // namespace
}  // namespace stepsynth
