// A phased drive (profile.phases) as the clock-timed profile one run of it
// executed: each phase's level from the instant its trigger event switched it
// in. What an engine without the triggers (MuJoCo's cross-check) drives, and
// what a clock-timed design would have to command to match a triggered run.
#pragma once

#include <vector>

#include "core/scenario/drive_phases.hpp"
#include "core/scenario/profile.hpp"
#include "core/sim/result.hpp"

namespace stepsynth {

/// Phase i's level starts at the i-th kTrigger event of `events` (phase 0 at
/// t = 0); a phase never reached is left out. A switch is a step in a(t):
/// written as a knot at the switch and one `kSwitchRamp_s` later. Empty
/// `phases` give an empty profile.
AccelerationProfile ReplayedProfile(const std::vector<DrivePhase>& phases, const std::vector<Event>& events);

/// Duration of the ramp that stands for a step at a phase switch (s).
inline constexpr double kSwitchRamp_s = 1e-9;

}  // namespace stepsynth
