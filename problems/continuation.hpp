// Continuation: when a target is infeasible from scratch, climb a ladder of
// easier problems (lower steps, from the wheel radius up to the target) and
// seed each rung's synthesis with the last rung's answer, then the target.
// Sweep (questions.hpp) seeds each step height from the last answer the same way.
#pragma once

#include "problems/questions.hpp"

namespace stepsynth::problems {

struct ContinuationOptions {
  int rungs = 3;  ///< easier step heights below the target: wheel_radius + (H - wheel_radius) k / rungs, k = 0..rungs-1
};

/// SolveProblem; if the synthesis ends infeasible (not interrupted), the
/// step is above the wheel radius and (for a robust requirement) the answer
/// does not even climb nominally, the ladder above, each rung with
/// spec.solver.max_evaluations / 2 evaluations and the target again with the
/// full budget, seeded. The answer's verdict says which rungs climbed.
/// spec.solver.max_time_s bounds the whole run: each solve after the first
/// gets the wall time left, and the ladder stops when none is.
Answer SolveWithContinuation(const ProblemSpec& spec, const ContinuationOptions& options = {});

}  // namespace stepsynth::problems
