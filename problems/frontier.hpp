// A step-height sweep's frontier made monotone: a lower step never needs more
// than a taller one (a design that climbs the taller step is a candidate for
// the lower one). After the sweep's upward pass (each height seeded with the
// answers below it), every point that needs more than its upper neighbour, or
// found nothing where its upper neighbour found a design, is searched again
// seeded with that neighbour's design; a point that stays above it says why.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "problems/questions.hpp"

namespace stepsynth::problems {

/// Objectives within this relative share of each other count as equal: the
/// searches stop at their tolerances, not at the exact optimum.
inline constexpr double kFrontierTolerance = 0.002;

/// The indices i (in increasing step height) whose answer needs more than
/// answer i + 1's feasible one (objective larger by more than
/// kFrontierTolerance), or is infeasible where answer i + 1 is feasible.
std::vector<std::size_t> NonMonotonePoints(const std::vector<Answer>& frontier);

struct FrontierRepairOptions {
  int passes = 2;  ///< downward passes over the frontier at most; each ends early when nothing changed
};

/// What the repair did.
struct FrontierRepair {
  int searches = 0;   ///< SolveProblem calls made
  int improved = 0;   ///< points whose answer they replaced
  std::vector<std::size_t> replaced;            ///< those points' indices, in the order replaced
  std::vector<std::size_t> still_non_monotone;  ///< NonMonotonePoints after the repair
};

/// Repairs `frontier` in place: from the top down, each non-monotone point is
/// solved again by `solve` with its upper neighbour's design as the first seed
/// (then its lower neighbour's and its own), and the new answer replaces it if
/// it is feasible and better. Every point searched again, and every point
/// still non-monotone at the end, gets its Answer::frontier_note (why: the
/// upper neighbour's design simulated at this step height). `interrupted`
/// stops it between searches.
FrontierRepair RepairFrontier(std::vector<Answer>& frontier, const std::function<Answer(const ProblemSpec&)>& solve,
                              const FrontierRepairOptions& options = {},
                              const std::function<bool()>& interrupted = [] { return false; });

}  // namespace stepsynth::problems
