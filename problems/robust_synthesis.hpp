// The robust synthesis: the best design (lowest slider, least acceleration)
// that climbs with probability >= P under the scatter of
// requirements.success_probability, judged by both engines. Stages:
//   1. nominal: the synthesis's global phase (problems/synthesis_phases.hpp)
//      on the nominal problem finds the climbing region: designs that climb
//      without scatter, each a cheap single run;
//   2. screen: up to `screen_points` distinct nominal climbers are run on the
//      search samples (common random numbers, racing: a design that is far
//      from P after the first samples stops there);
//   3. robust evolution: differential evolution on the robust problem (the
//      success_probability constraint on the search samples, racing), seeded
//      with the screened designs, Deb's rules: feasible by objective first;
//   4. verification, in order of objective among the robust-feasible designs
//      of stage 3 (at least 2 % of the box apart): the nominal run at
//      tolerances / 100 and in MuJoCo, then P(climbed) on fresh samples
//      (RobustRequirement::verification_samples, seed + 1, disjoint from the
//      search's) in the rigid model and on the first engine_samples of them in
//      MuJoCo (in parallel). The first candidate that passes all of them is the
//      answer; if none does, the best candidate, not verified, with the reason.
// Seeded: the same seed gives the same answer with any number of threads and
// on any machine, since counts of evaluations (problems/robust_synthesis_options.hpp)
// or convergence end the stages; only solver.max_time, a safety cap, can
// end one by the wall clock, and then the answer says so.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "optimize/solver.hpp"
#include "problems/climb_problem.hpp"
#include "problems/confirmation.hpp"
#include "problems/problem_spec.hpp"
#include "problems/robust_synthesis_options.hpp"
#include "problems/synthesis.hpp"
#include "robust/engine_agreement.hpp"
#include "robust/robust_margin.hpp"

namespace stepsynth::problems {

/// Stage 4's checks of one design.
struct RobustCheck {
  bool ran = false;      ///< CheckRobustDesign ran (false: no candidate was checked, e.g. after a stop request)
  bool passed = false;
  Unverified reason = Unverified::kNone;  ///< the first check that failed (kNone: passed)
  std::string why;                        ///< in words
  Result verification;                    ///< the nominal run at tolerances / 100
  std::optional<SecondOpinion> mujoco;    ///< MuJoCo's nominal run (when asked)
  std::optional<robust::RobustMargin> rigid;     ///< P(climbed) on the fresh samples, rigid model
  std::optional<robust::EngineAgreement> engine; ///< MuJoCo on the first engine_samples of them
};

/// The checks of stage 4 on `design`, in order of cost, stopping at the first
/// that fails: Verify + MuJoCo's nominal run (VerifyAndConfirm), the rigid
/// P(climbed) on fresh samples >= P, then (with spec.confirm.required and
/// spec.robust.engine_samples > 0) MuJoCo's P(climbed) on the first of them,
/// whose 95 % Wilson lower bound must reach P - spec.robust.engine_allowance.
RobustCheck CheckRobustDesign(const ProblemSpec& spec, const Scenario& design);

struct RobustSynthesisResult {
  optimize::Summary summary;       ///< x: the answer (verified when check.passed), in the problem's variables
  SynthesisTrace trace;            ///< every stage's line
  RobustCheck check;               ///< stage 4's checks of the answer (unset parts: not run)
  /// Stage 3's best design by merit (the problem's variables), before stage 4
  /// tried it: the answer when it verifies, else a lower objective than the answer's.
  std::vector<double> search_best;
  int nominal_climbers = 0;        ///< distinct nominal climbers stage 1 found
  int screened = 0, screened_feasible = 0;  ///< stage 2
  double stage_seconds[4] = {0, 0, 0, 0};   ///< wall time of each stage
  int stage_evaluations[3] = {0, 0, 0};     ///< designs evaluated in stages 1-3
  long stage_samples[3] = {0, 0, 0};        ///< sampled runs in stages 2-3 (index 1, 2) and verification (0 unused)
  /// The stages the wall-clock cap (solver.max_time) ended, in words ("stage
  /// 3 (robust evolution)"); empty: counts or convergence ended every stage,
  /// and the answer is reproducible from its seed.
  std::string time_capped;
};

/// Runs the four stages for `spec` (with spec.robust.enabled()) from `seeds`
/// (SI points of the free variables) and the problem's initial point, within
/// spec.robust_synthesis's counts (or an explicit spec.solver.max_evaluations
/// in all) under the cap spec.solver.max_time_s.
RobustSynthesisResult RobustSynthesise(const ProblemSpec& spec, const std::vector<std::vector<double>>& seeds);

}  // namespace stepsynth::problems
