// A continuous measure of how far a run got through the climb, for searches
// that must move toward feasibility instead of facing a flat penalty.
//
// The climb is a sequence of eight milestones (ClimbStage). Progress is
//     P = (milestones reached in order) + f,   f in [0, 1)
// where f continues the run inside the stage it stopped in by the signed
// quantity that decides the next milestone (the least front load, the pitch
// gained, the clearance to the corner, the least rear load, the rear lift,
// the time spent on the top). P = kClimbStages exactly iff the outcome is
// `climbed`; P increases across every stage boundary because f < 1.
#pragma once

#include <string>
#include <vector>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::problems {

/// The milestones of a climb, in order. A run "reaches" stage k when
/// milestones 1..k all happened in this order.
enum class ClimbStage {
  kNone = 0,
  kFrontLifts,       ///< the front wheel leaves the ground (front_liftoff)
  kFrontOverRiser,   ///< the front wheel passes the riser line (front_over_riser)
  kFrontOnTop,       ///< the front wheel lands on the step top (front_landing_top)
  kRearUnloads,      ///< then the rear wheel's load reaches 0 (rear_liftoff, or rear_skid_start for a driven rear wheel)
  kRearLifts,        ///< the rear axle rises by the step height
  kRearOverCorner,   ///< the rear wheel passes the riser line (rear_over_riser)
  kRearOnTop,        ///< the rear wheel lands on the step top (rear_landing_top)
  kAtRest,           ///< outcome `climbed`: at rest on the top
};
constexpr int kClimbStages = 8;
const char* ToString(ClimbStage stage);

/// The whole measure with its parts, for reports and tests.
struct ClimbProgressParts {
  ClimbStage stage = ClimbStage::kNone;  ///< last milestone reached
  double fraction = 0.0;                 ///< continuation inside the next stage, [0, 1)
  double value = 0.0;                    ///< stage + fraction, [0, kClimbStages]
};

/// The progress of a run of `scenario` (the step height and wheelbase scale
/// the continuations). Uses the events and, where present, the trajectory
/// samples (loads, rear axle height); with no samples the continuations that
/// need them are 0, so the measure stays monotone but coarser.
ClimbProgressParts MeasureClimbProgress(const Result& result, const Scenario& scenario);
inline double ClimbProgress(const Result& result, const Scenario& scenario) {
  return MeasureClimbProgress(result, scenario).value;
}

/// The names of the milestones reached, in order ("front lifts", ...).
std::vector<std::string> ClimbStageNames(const Result& result, const Scenario& scenario);

}  // namespace stepsynth::problems
