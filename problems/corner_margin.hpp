// The climb margin as the synthesis sees it, continued below 0 for a climb
// over the step's corner. A wheel that rolls over the corner touches it, so
// its clearance, and the run's climb_margin, is exactly 0 (docs/model.md),
// whatever the design: with a required margin > 0 every such climb scores
// the same violation, a plateau the search cannot leave (measured:
// docs/synthesis.md). Here a wheel that touched the corner scores minus
// kCornerTravelWeight times the distance its centre travelled while touching,
// which goes to 0 as the touch shrinks to a graze: continuous with the
// clearance (>= 0) of a wheel that never touched. Search only: the answer
// is verified on the real climb_margin.
#pragma once

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::problems {

/// 1 cm rolled on the corner scores -1 mm: a long roll ranks near, not far
/// below, a bare graze (one climb stage weighs 1 cm of margin).
inline constexpr double kCornerTravelWeight = 0.1;
/// A sampled clearance at or below this is a touch of the corner or riser, m.
inline constexpr double kCornerTouch_m = 1e-6;

/// min over both wheels of: its clearance margin if it never touched the
/// corner in the samples, else -kCornerTravelWeight x the horizontal distance
/// its centre travelled over consecutive touching samples (m). Without
/// trajectory samples: the run's climb_margin.
double CornerAwareClimbMargin(const Result& result, const Scenario& scenario);

}  // namespace stepsynth::problems
