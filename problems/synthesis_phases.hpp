// The phases the synthesis strategies share (problems/synthesis.hpp and
// problems/robust_synthesis.hpp): the space-filling design of experiments
// followed by differential evolution, the local polish, and the helpers that
// rank and thin candidate points. Internal to problems/.
#pragma once

#include <string>
#include <vector>

#include "optimize/evaluator.hpp"
#include "problems/synthesis.hpp"

namespace stepsynth::problems::synthesis_phases {

using optimize::PointPtr;

/// The population of the evolution for n free variables (SynthesisOptions::population).
int AutoPopulation(const SynthesisOptions& o, int n);

/// a before b by merit (optimize::Better); a null point is last.
bool ByMerit(const PointPtr& a, const PointPtr& b);

/// Up to `count` points from `ranked` (best first) at least `spacing` apart
/// in the unit cube of `vars`; points that failed to evaluate are skipped.
std::vector<PointPtr> Distinct(const std::vector<PointPtr>& ranked, const std::vector<optimize::Variable>& vars,
                               int count, double spacing);

/// Notes the evaluator's first feasible point in the trace (once).
void NoteFeasible(const optimize::Evaluator& ev, SynthesisTrace& trace, const optimize::Options& o);

/// One line of the trace, echoed as "[synthesis] LINE" on stderr with o.progress.
void Phase(SynthesisTrace& trace, const optimize::Options& o, const std::string& line);

/// What a phase works with: the evaluator of one round and its budget.
struct Run {
  optimize::Evaluator& ev;
  const optimize::Options& options;
  const SynthesisOptions& tuning;
  SynthesisTrace& trace;
  optimize::StopReason stop = optimize::StopReason::kNone;  ///< set when the budget, the time or a stop request ended a phase
  /// The exact gradients of ev's problem (problems/design_gradients.hpp) for
  /// the gradient polish; empty: none (the polish is COBYLA, and says why).
  optimize::GradientOracle gradients = {};
  std::string no_gradients_reason = "no gradients for this problem";  ///< said when `gradients` is empty
};

/// Phases 1 and 2: a scrambled Sobol sample (after `seeds` and the
/// variables' initial point), then differential evolution from its best,
/// within `budget` evaluations. Returns the final population, best first.
std::vector<PointPtr> GlobalPhase(Run& run, const std::vector<std::vector<double>>& seeds, int budget);

/// Phase 3: from up to tuning.polish_starts distinct good points of
/// `population`, sharing `budget`, the polish of tuning.polish: the gradient
/// polish on run.gradients, falling back to COBYLA (or BOBYQA) for a start it
/// cannot proceed from; or COBYLA alone. Returns the best point of each.
std::vector<PointPtr> PolishPhase(Run& run, const std::vector<PointPtr>& population, int budget);

/// "; the gradient polishes' solvers ended: Solve_Succeeded x 2, XTOL_REACHED"
/// (trace.polish_ends, counted in order of first appearance), "" when no
/// gradient polish proceeded: the tail of an answer's message.
std::string PolishEnds(const SynthesisTrace& trace);

/// The seed of round k (k >= 1) of a run seeded `seed`: a SplitMix64 mix, so
/// that no round of one seed's run repeats a round of another seed's (with
/// seed + k, seed 1's second round was seed 2's first, and the runs shared answers).
unsigned RoundSeed(unsigned seed, int k);

/// How a synthesis ended, written into `s` (whose evaluations, feasible and
/// worst_constraint_name are set): the status, the message's first clause and
/// stopped_by, from what stopped the search and whether the evaluation budget
/// was used up; `feasible` names a feasible answer ("feasible",
/// "robust-feasible"). A stop by kMaxTime is the wall-clock cap: the message
/// says "ended by the wall-clock cap (solver.max_time = X s[, in WHERE]): not
/// reproducible" (CapClause), whatever else it says. With o.progress, the last
/// progress line on stderr.
void Conclude(optimize::Summary& s, const optimize::Options& o, optimize::StopReason stop, bool evaluations_used_up,
              bool verified, const char* feasible, double worst_constraint, const std::string& where = "");

/// "ended by the wall-clock cap (solver.max_time = 60 s, in stage 3 (robust
/// evolution)): not reproducible" (`where` may be empty).
std::string CapClause(const optimize::Options& o, const std::string& where);

}  // namespace stepsynth::problems::synthesis_phases
