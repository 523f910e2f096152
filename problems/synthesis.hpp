// The synthesis strategy: find the climbing designs that exist with no
// climbing start point, then the best of them. Feasibility first, then the
// objective:
//   1. a space-filling design of experiments (a scrambled Sobol sample of the
//      box, plus any seed points, e.g. the problem's initial point or the
//      answer of an easier problem);
//   2. differential evolution from the best of that sample, ranked by Deb's
//      rules on constraints whose first one is the continuous progress through
//      the climb (problems/progress.hpp), so that runs that get further, and
//      then runs with larger margins, win until designs climb, after which
//      the objective decides;
//   3. local polishing of the objective under the constraints from several
//      distinct good points: by default a gradient method (SLSQP, or Ipopt or
//      MMA, SynthesisOptions::polish) on the climb's exact gradients, held to
//      each point's event sequence, with COBYLA where a point has none;
//   4. the best design that survives re-simulation at tolerances 100x
//      tighter (Verify) and, with SynthesisOptions::confirm, MuJoCo's second
//      opinion (VerifyAndConfirm) is the answer: feasible candidates are tried
//      in order of merit, at most SynthesisOptions::verify_candidates of them.
// Seeded: the same seed gives the same answer with any number of threads and
// on any machine while options.max_evaluations (a problem file's default:
// problems/problem_spec.cpp) or convergence ends the search; when
// options.max_time_s, the cap, ends it, the summary says so (stopped_by
// "time", "ended by the wall-clock cap ...: not reproducible").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/scenario/enum_names.hpp"
#include "optimize/differential_evolution.hpp"
#include "optimize/gradient_polish.hpp"
#include "optimize/problem.hpp"
#include "optimize/solver.hpp"
#include "problems/climb_problem.hpp"
#include "problems/confirmation.hpp"

namespace stepsynth::problems {

/// ClimbProblem with the staircase `climbed` constraint replaced by the
/// continuous progress: climbed = ClimbProgress - kClimbStages, in stages
/// (0 for a climb, down to -8 for a run that did not even unload the front
/// wheel; one stage weighs as much as 1 cm of climb margin). The other
/// constraints are ClimbProblem's.
class SynthesisProblem final : public optimize::Problem {
 public:
  /// landing_m = {lower, upper} with lower < upper: search where the front
  /// wheel lands past the riser (problems/gap_parametrisation.hpp) instead of
  /// step.gap, which must be free; the gap follows, clamped into its bounds.
  SynthesisProblem(const ClimbProblem& climb, std::pair<double, double> landing_m = {0.0, 0.0});
  std::vector<optimize::Variable> Variables() const override;
  std::vector<std::string> ConstraintNames() const override { return climb_.ConstraintNames(); }
  optimize::Evaluation Evaluate(const std::vector<double>& x) const override;
  /// x in this problem's variables -> the ClimbProblem's (the gap from the landing).
  std::vector<double> ToDesign(const std::vector<double>& x) const;

 private:
  const ClimbProblem& climb_;
  int gap_index_ = -1;  ///< the free step.gap replaced by the landing distance, -1 if none
  std::pair<double, double> landing_m_;
};

/// The synthesis's local polish (SynthesisOptions::polish, solver.polish,
/// --polish), by the names of PolishMethodNames: on exact gradients, held to
/// each candidate's event sequence (optimize/gradient_polish.hpp), kGradient
/// with NLopt's LD_SLSQP, kIpopt with Ipopt (limited-memory Hessian), kMma
/// with NLopt's LD_MMA; kCobyla: COBYLA alone (the polish until issue 24).
enum class PolishMethod { kGradient, kIpopt, kMma, kCobyla };
STEPSYNTH_ENUM_NAMES(PolishMethod, "gradient", "ipopt", "mma", "cobyla")
const char* ToString(PolishMethod m);
/// The method of a name of EnumNames(PolishMethod{}); nullopt for any other.
std::optional<PolishMethod> PolishMethodNamed(std::string_view name);
/// "gradient", "ipopt", "mma" or "cobyla", quoted, for error messages.
std::string PolishMethodChoices();
/// The gradient polish's algorithm (GradientPolishOptions::algorithm) of a
/// method on gradients: "LD_SLSQP", "ipopt" or "LD_MMA"; nullptr for kCobyla.
const char* GradientAlgorithm(PolishMethod m);

/// Tuning of the strategy; every default is meant for any problem file (none
/// is tuned to one landscape). The budget and the seed are optimize::Options'.
struct SynthesisOptions {
  double global_fraction = 0.8;  ///< share of max_evaluations for phases 1-2; the polish gets the rest
  /// The second opinion a candidate that verifies must also pass. SolveProblem
  /// sets it from ProblemSpec::confirm; the default asks none (rigid only).
  ConfirmPolicy confirm{.required = false, .engine = {}};
  int sobol_points = 0;          ///< 0: 32 per free variable, in [128, 1024], rounded up to a power of 2
  int population = 0;            ///< 0: 5 per free variable, in [20, 60]
  int polish_starts = 4;         ///< distinct points polished (best first)
  /// solver.polish: the local polish of phase 3. kGradient (LD_SLSQP),
  /// kIpopt, kMma (LD_MMA): on the climb's exact gradients, held to each
  /// candidate's event sequence (optimize/gradient_polish.hpp), falling back
  /// to COBYLA for a candidate it cannot start from (no climb, a margin with
  /// no gradient, the landing parametrisation); kCobyla: COBYLA alone.
  PolishMethod polish = PolishMethod::kGradient;
  /// The gradient polish's tuning; its `algorithm` is GradientAlgorithm(polish).
  optimize::GradientPolishOptions gradient_polish;
  double polish_step = 0.02;     ///< COBYLA's initial step, share of each range
  int verify_candidates = 8;     ///< feasible designs tried per round, best first, until one verifies
  /// Rounds of the whole strategy, each with what is left of the budget:
  /// after the first verified design, each later round searches again (fresh
  /// Sobol sample, the next seed, the best design as a seed) under the extra
  /// constraint objective <= best - step x |best|, and the first round that
  /// finds no better verified design ends the run; while no candidate has
  /// verified (e.g. MuJoCo refused them all), a round searches again from a
  /// fresh sample with the next seed. 1: a single round.
  int max_rounds = 8;
  double ratchet_step = 0.03;    ///< the share by which each later round must improve the objective
  /// solver.landing: search the front wheel's landing distance past the riser
  /// in [first, second] m instead of step.gap (off when first >= second).
  std::pair<double, double> landing_m{0.0, 0.0};
  optimize::DeOptions de;        ///< its seed is set from optimize::Options::seed
};

/// What happened on the way, for reports and the figures of the closing note.
struct SynthesisTrace {
  int first_feasible_evaluation = 0;   ///< 0: none
  double first_feasible_time_s = 0.0;
  int answer_evaluation = 0;           ///< the evaluation (1-based) that found the answer
  int confirmations = 0, confirmed = 0; ///< verified candidates asked MuJoCo (SynthesisOptions::confirm), and confirmed by it
  int sobol_points = 0, generations = 0, polishes = 0, verifications = 0;
  int gradient_polishes = 0;           ///< polishes on exact gradients (SynthesisOptions::polish)
  int polish_fallbacks = 0;            ///< of them, fallen back to COBYLA (the phase line says why)
  /// Each gradient polish's last sub-solve status, in order: NLopt's result
  /// name or Ipopt's ApplicationReturnStatus name (GradientPolishOutcome::solver_status).
  std::vector<std::string> polish_ends;
  int rounds = 0;                      ///< later rounds run (SynthesisOptions::max_rounds)
  std::string phases;                  ///< one line per phase
};

/// Solves `problem` by the strategy above within options' budget
/// (max_evaluations in all, max_time_s), starting from `seeds` (SI points,
/// may be empty) and the problem's initial point. The summary's point is
/// the best verified design when one exists (else the best feasible one, else
/// the best infeasible one); backend = "synthesis (...)".
optimize::Summary Synthesise(const ClimbProblem& problem, const optimize::Options& options, const SynthesisOptions& tuning,
                             const std::vector<std::vector<double>>& seeds, SynthesisTrace* trace = nullptr);

}  // namespace stepsynth::problems
