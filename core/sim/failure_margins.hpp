// A failed run's margin of its failure is negative, always (README "Outcomes
// and margins": margins are negative when violated). The measures behind the
// margins cannot always see the failure that ended the run: a flip decided the
// instant theta reaches the tip limit (or when the body touches the ground
// behind, below it) leaves tip_limit - theta_max at 0 or above; a robot that
// stalls before the step never came near the corner, and its least distance
// to it reads as a clearance. MarkFailedMargins makes the margin that names
// the outcome negative:
//   flipped_backward: tip_margin;   flipped_forward: nose_margin;
//   front_blocked: front_clearance; rear_blocked, fell_back: rear_clearance;
//   stalled: the clearance of the first wheel that did not get onto the top,
//            negated (it stopped that far from passing the corner);
// a margin that is already negative is kept, one at or above zero becomes
// -kUnmeasuredViolation (violated by an amount the measure does not give);
// climb_margin is then min(front_clearance, rear_clearance) again. Climbs,
// timeouts, airborne runs, solver failures (margins unknown) and NaN
// clearances (flat ground: nothing to clear) are left as they are.
// tests/core/sim/failure_margins_test.cpp holds these rules.
#pragma once

#include "core/sim/result.hpp"

namespace stepsynth {

/// The value of a violated margin the run did not measure (rad or m): above
/// the optimiser's constraint tolerance (1e-7) in every normalised unit.
inline constexpr double kUnmeasuredViolation = 1e-6;

/// `front_on_top`: the front wheel reached the step top during the run.
void MarkFailedMargins(Outcome outcome, bool front_on_top, Margins& margins);

/// MarkFailedMargins on a Result (front on the top: its last phase's front
/// wheel is on the top); nothing when its margins are unknown.
void MarkFailedMargins(Result& result);

}  // namespace stepsynth
