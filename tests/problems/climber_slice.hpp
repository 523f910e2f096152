// The reduced real problem several synthesis tests share: the climbing
// design with slider height and start gap free (from an infeasible start),
// searched nominally in the rigid model on one thread.
#pragma once

#include "optimize/problem.hpp"
#include "problems/problem_spec.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems::testing {

inline ProblemSpec HeightGapSlice(int max_evaluations) {
  ProblemSpec spec;
  spec.name = "height/gap slice from an infeasible start";
  spec.base = stepsynth::testing::Climber();
  spec.parameters = {{"slider.height", 0.20, 0.28, 0.20}, {"step.gap", 0.30, 0.50, 0.30}};
  spec.requirements.accel_limit_mps2 = spec.requirements.brake_limit_mps2 = 0.7 * kStandardGravity;
  spec.objective = Objective::kSliderHeight;
  spec.strategy = Strategy::kSynthesis;
  spec.solver.progress = false;
  spec.solver.max_evaluations = max_evaluations;
  spec.solver.threads = 1;
  spec.confirm.required = false;          // the rigid search; MuJoCo's confirmation is tested with fake engines
  spec.robust.success_probability = 0.0;  // the nominal synthesis (robust_synthesis_test.cpp: the robust one)
  return spec;
}

/// Every constraint met by an evaluation that ran.
inline bool Feasible(const optimize::Evaluation& e) {
  if (!e.ok) return false;
  for (double c : e.constraints)
    if (c < 0) return false;
  return true;
}

}  // namespace stepsynth::problems::testing
