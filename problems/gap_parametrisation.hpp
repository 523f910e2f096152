// "No needle in the gap": the start gap and the profile's timing together
// decide where the front wheel comes down, so that in (gap, timing) the
// climbing designs are a thin diagonal sliver. Searching instead where the
// front wheel lands past the riser, with the gap following, turns that
// sliver into a band across the landing coordinate.
//
// The gap for a landing distance comes from one probe run of the same design
// on flat ground (the step out of reach): until the front wheel reaches the
// step the real run is the same, so the probe says how far the front axle has
// travelled when its wheel comes back down through the step's height; the
// gap that puts that point `landing` past the riser is
//     gap = travel - wheel_radius - landing
// (the gap is measured from the wheel's foremost point). A design whose front
// wheel never rises by the step height takes the travel at its highest point.
#pragma once

#include "core/scenario/scenario.hpp"

namespace stepsynth::problems {

struct FrontLandingProbe {
  bool rises = false;     ///< the front wheel rose by the step height and came back down through it
  double travel_m = 0.0;  ///< front axle's horizontal travel from t = 0 to that moment (else to its highest point)
};

/// One simulation of `scenario` on flat ground (sampled at >= 200 Hz).
FrontLandingProbe ProbeFrontLanding(const Scenario& scenario);

/// The start gap that lands the front wheel `landing_m` past the riser (may be negative: no such gap).
double GapForLanding(const Scenario& scenario, double landing_m);

}  // namespace stepsynth::problems
