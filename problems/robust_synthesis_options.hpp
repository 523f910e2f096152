// The budget and tuning of the robust synthesis (problems/robust_synthesis.hpp),
// a ProblemSpec member (ProblemSpec::robust_synthesis) so that a problem's
// default budget is part of its spec. None of it is fitted to one problem.
//
// The budget is counted, not timed: every stage ends by its own count of
// evaluations (or at convergence), so the same seed gives the same answer on
// an idle or a loaded machine and with any number of threads. solver.max_time
// is only a safety cap above it (ProblemSpec: kDefaultMaxTimeCap); the time
// shares below apply to that cap, and an answer whose search the cap ended
// says so ("ended by the wall-clock cap ...: not reproducible").
// The default counts were chosen for the default 0.5 g problem
// (examples/problems/shortest_slider_0.5g.toml) to take about the 300 s of
// the former time budget on an idle 2-core machine; measured, they take
// about 450 s (half their CPU time): docs/robustness.md, "A budget of counts".
#pragma once

namespace stepsynth::problems {

/// solver.max_evaluations when a problem gives none (ProblemSpec), and the
/// CLI's largest: no cap in all; the robust synthesis's stages then end by
/// the counts below.
inline constexpr int kUnboundedEvaluations = 100000000;

struct RobustSynthesisOptions {
  /// Stage 1 (nominal climbing region): rounds of nominal_round_evaluations
  /// each until screen_points distinct climbers are found or this many
  /// nominal evaluations are used, once a climber has been found ...
  int nominal_evaluations = 100000;
  /// ... else this many (the later stages have nothing to work on without a climber).
  int nominal_evaluations_without_climbers = 300000;
  /// With an explicit solver.max_evaluations M (below kUnboundedEvaluations),
  /// M replaces the counts here: stage 1 gets at most max(100, this share of
  /// M) and stages 2-3 the rest (stage 4 is never counted).
  double nominal_evaluation_share = 0.5;
  int nominal_round_evaluations = 20000;  ///< the budget of each of stage 1's rounds (evolution and polish)
  /// Stages 2 (screen) and 3 (robust evolution) together: designs evaluated
  /// on the search samples. With racing a design's cost varies (16, 64 or all
  /// the search samples), so the sampled runs and the time per evaluation
  /// vary between problems and seeds; the count does not depend on the machine.
  int robust_evaluations = 12000;
  int screen_points = 0;             ///< stage 2: distinct nominal climbers run on the samples; 0: the population size
  double screen_spacing = 0.05;      ///< their least distance in the unit cube of the variables
  /// Safety shares of solver.max_time (the cap, not the budget): stage 1
  /// stops at nominal_time_share of it once it has found a climber (at
  /// nominal_time_share_without_climbers before), stages 2-3 when
  /// verify_time_share of it is left. With the default cap they bind only
  /// on a machine several times slower than the counts were measured on,
  /// or with a short explicit max_time.
  double nominal_time_share = 0.2;
  double nominal_time_share_without_climbers = 0.5;
  double verify_time_share = 0.2;
  /// Stage 4: robust-feasible designs verified at most, best first (a
  /// candidate's verification, MuJoCo's samples included, takes about a
  /// minute on 2 cores); a later candidate is not started when it would
  /// overrun the cap (the first always is).
  int verify_candidates = 4;
  /// Stage 3b: when the objective is one free variable (slider.height for the
  /// shortest slider, step.height for the tallest step), the best
  /// robust-feasible design is moved along that variable alone towards its
  /// better bound, in this many rounds of two points each (the interval to
  /// the nearest infeasible point shrinks threefold per round); 0: off.
  int objective_line_rounds = 6;
};

}  // namespace stepsynth::problems
