// The upward pass of a step-height sweep (`--sweep step.height=FROM:TO:STEP`),
// over all its heights or over one shard's (`--shard K/N`, problems/sweep_shards.hpp):
// each height is solved seeded with every feasible design found at a lower
// height, nearest first (the continuation of problems/continuation.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "problems/questions.hpp"

namespace stepsynth::problems {

/// The step heights of `sweep`, SI, lowest first: FROM + i STEP for
/// i = 0 .. floor((TO - FROM) / STEP) (1e-9 of a step of slack for TO itself).
std::vector<double> SweepHeights(const SweepSpec& sweep);

/// The problem Sweep solves at one height: `spec` with step.height_m set and
/// " (step H)" appended to its name (H in spec.units).
ProblemSpec SpecAtHeight(const ProblemSpec& spec, double height_m);

/// A feasible design found before this pass at a step height (another
/// shard's answer, a sweep's point, an answer file; `--seed-from`).
struct PriorDesign {
  double step_height_m = 0.0;  ///< where it was found, m
  std::vector<double> x;       ///< the problem's free variables, in DesignSpace order, SI
};

/// Solves heights[first, end) upwards. Each height's seeds: the feasible
/// answers of this pass and the `priors`, at strictly lower heights, tallest
/// first (a prior at the height of an answer of this pass gives way to it).
/// With first = 0 and no priors this is Sweep's pass before its repair; with
/// the priors of every lower height of a single sweep, a shard's answers are
/// that sweep's (before its repair). The progress line says "sweep i/n" with
/// i counted over all of `heights`. Stops after an interrupted search.
std::vector<Answer> SweepUpward(const ProblemSpec& spec, const std::vector<double>& heights, std::size_t first,
                                std::size_t end, const std::vector<PriorDesign>& priors = {});

}  // namespace stepsynth::problems
