// A sweep point's answer made by hand, for the tests of what reads sweeps
// (frontier_curves_test, report_payloads_test): no search runs.
#pragma once

#include "io/units.hpp"
#include "problems/questions.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems::testing {

/// A sweep point at `step_m` whose answer is `slider_m` (feasible), verified
/// and confirmed by MuJoCo as asked, under the limits given in g.
inline Answer SweepPointAnswer(double step_m, double slider_m, double accel_g, double brake_g, bool verified,
                               bool confirmed, Objective objective = Objective::kSliderHeight) {
  Answer a;
  a.spec.name = "frontier test";
  a.spec.objective = objective;
  a.spec.base.step.height_m = step_m;
  a.spec.requirements.accel_limit_mps2 = accel_g * kStandardGravity;
  a.spec.requirements.brake_limit_mps2 = brake_g * kStandardGravity;
  a.best = stepsynth::testing::Climber();
  a.summary.x = {slider_m};
  a.summary.objective = slider_m;
  a.summary.feasible = true;
  a.verified = verified;
  SecondOpinion o;
  o.engine = "MuJoCo 2.2.2";
  o.outcome = confirmed ? Outcome::kClimbed : Outcome::kFlippedForward;
  a.mujoco = o;
  return a;
}

}  // namespace stepsynth::problems::testing
