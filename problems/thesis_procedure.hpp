// The thesis's hand-tuning procedure (end of Section 2.9, MODEL.md) run as
// an automated baseline: start from its starting rules (HandTuned), simulate,
// read the verdict, apply the rule for that verdict, repeat.
//
//   verdict (from the progress stage reached)        rule, one change per iteration, in turn
//   no lift-off: the front does not get onto the     lower the stiffness (x stiffness_factor),
//     step (stages 0-2)                              raise the slider (+ height_step), add mass (x mass_factor)
//   lift-off but no pop-up: front on the top, the    lower the slider (- height_step), move the rest
//     rear does not unload (stage 3), or it tipped     forward (+ rest_step), lighten (/ mass_factor)
//     over backwards
//   rear up but not onto the step (stages 4-6)       more start speed (+ speed_step)
//   climbs the step but flips forward (stage 7, or   brake less (brake_time x brake_factor), or accelerate
//     flipped_forward)                               again on the top (after + after_step)
//
// A change to a parameter the problem fixes, or one its bounds stop, is
// skipped for the next in turn. It stops at the first climb that meets every
// requirement, or when the simulation budget is used up.
#pragma once

#include <string>
#include <vector>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "problems/problem_spec.hpp"

namespace stepsynth::problems {

struct ThesisProcedureOptions {
  int max_simulations = 60;          ///< iteration budget (one simulation each)
  double stiffness_factor = 0.8;     ///< "lower the stiffness": k x this
  double height_step_m = 0.0127;     ///< raise / lower the slider by 0.5 in
  double mass_factor = 1.1;          ///< add mass: m x this; lighten: m / this
  double rest_step_m = 0.0127;       ///< move the rest position forward by 0.5 in ("moderately")
  double speed_step_mps = 0.05;      ///< more start speed
  double brake_factor = 0.9;         ///< brake less: braking time x this
  double after_step_mps2 = 0.05 * kStandardGravity;  ///< accelerate again on the top: after + this
};

struct ThesisProcedureStep {
  int simulation = 0;        ///< 1-based
  std::string verdict;       ///< e.g. "lift-off but no pop-up (front on the top)"
  std::string change;        ///< e.g. "slider.height 0.2000 -> 0.1873 m"; empty for the last
  Outcome outcome = Outcome::kTimeout;
  double progress = 0.0;     ///< ClimbProgress of the run
};

struct ThesisProcedureResult {
  Scenario design;           ///< the last design simulated
  Result result;
  bool met = false;          ///< climbed with every requirement met (Verify)
  int simulations = 0;
  std::vector<ThesisProcedureStep> steps;
  /// The steps as printed, the slider height in `units` (io/unit_system.hpp).
  std::string Report(UnitSystem units) const;
};

/// Runs the procedure on `spec`'s robot, step and free parameters (their
/// bounds and the acceleration limits hold), from the thesis's starting rules
/// (HandTuned) and the problem's initial profile.
ThesisProcedureResult RunThesisProcedure(const ProblemSpec& spec, const ThesisProcedureOptions& options = {});

}  // namespace stepsynth::problems
