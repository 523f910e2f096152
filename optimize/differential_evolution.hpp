// Differential evolution (current-to-pbest/1/bin, as in JADE, with fixed F
// and CR) over an Evaluator: NLopt has no population method that ranks by
// feasibility first. Selection uses optimize::Better (Deb's rules: a feasible
// point beats an infeasible one, feasible ones by objective, infeasible ones
// by total violation), so the population first climbs toward feasibility and
// then down the objective. Every generation's trials are evaluated as one
// batch (in parallel on the evaluator's pool); the random draws depend only on
// the seed, so the answer is the same with any number of threads.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "optimize/evaluator.hpp"

namespace stepsynth::optimize {

struct DeOptions {
  double weight = 0.6;             ///< F, the mutation's step factor
  double crossover = 0.9;          ///< CR, the binomial crossover's rate
  double pbest_share = 0.2;        ///< p: the donor is drawn from the best p * population
  /// When the best point has not improved for this many generations: stop if
  /// it is feasible, else keep the better half and draw the other half afresh.
  int stall_generations = 25;
  double stall_tolerance = 1e-3;   ///< relative change below which the best "has not improved" (the polish refines)
  unsigned seed = 1;
  std::function<void()> on_generation;  ///< called after each generation (e.g. progress notes); may be empty
};

struct DeResult {
  std::vector<PointPtr> population;  ///< the final population, best first
  int generations = 0;
  int restarts = 0;                  ///< partial restarts after stalling short of feasibility
  StopReason stop = StopReason::kNone;  ///< budget, time or interrupt; kNone: stalled
};

/// Evolves `initial` (at least 4 evaluated points) until ctx's budget, the
/// wall time or the stall criterion (at a feasible best) ends it.
DeResult RunDifferentialEvolution(Evaluator& evaluator, StartContext& ctx, std::vector<PointPtr> initial,
                                  const DeOptions& options);

}  // namespace stepsynth::optimize
