// `--starts K` (solver.starts) for the synthesis strategy: K independent
// syntheses from seeds seed, seed + 1, ..., seed + K - 1, each with the
// problem's whole budget (solver.max_time, solver.max_evaluations), and the
// best answer, with the spread of the K answers: how far the answer of one
// seed can be trusted to be the answer. (The backend strategy's starts are
// optimize::Solve's multi-start, unchanged.)
#pragma once

#include <vector>

#include "problems/questions.hpp"

namespace stepsynth::problems {

/// SolveWithContinuation once per start (spec.solver.starts; one start: that
/// call alone). The answer is the start with the best objective among the
/// verified ones, else among the feasible ones, else the first; its
/// Answer::starts lists every start's outcome. A stop request ends the run
/// after the start it interrupted.
Answer SolveWithStarts(const ProblemSpec& spec);

/// The spread of the starts' shown objectives (feasible starts only): (max -
/// min) / |median|, 0 with fewer than two feasible starts.
double StartSpread(const std::vector<StartOutcome>& starts);

}  // namespace stepsynth::problems
