#include "problems/continuation.hpp"

#include <iostream>

#include <fmt/format.h>

#include "optimize/stop.hpp"

namespace stepsynth::problems {

Answer SolveWithContinuation(const ProblemSpec& spec, const ContinuationOptions& o) {
  Answer first = SolveProblem(spec);
  const double H = spec.base.step.height_m, r = spec.base.robot.wheel_radius_m;
  if (first.summary.feasible || spec.strategy != Strategy::kSynthesis || optimize::StopRequested() || !(H > r) ||
      o.rungs < 1)
    return first;
  std::vector<std::vector<double>> seeds;
  std::string ladder;
  for (int k = 0; k < o.rungs && !optimize::StopRequested(); ++k) {
    ProblemSpec rung = spec;
    rung.base.step.height_m = r + (H - r) * k / o.rungs;
    rung.solver.max_evaluations = std::max(50, spec.solver.max_evaluations / 2);
    rung.seeds = seeds;
    if (spec.solver.progress)
      std::cerr << fmt::format("[continuation] rung {}/{}: step height {:.3f} in\n", k + 1, o.rungs, rung.base.step.height_m / 0.0254);
    const Answer a = SolveProblem(rung);
    ladder += fmt::format("{}{:.3f} in {}", ladder.empty() ? "" : ", ", rung.base.step.height_m / 0.0254,
                          a.summary.feasible ? "climbs" : "infeasible");
    if (a.summary.feasible) seeds.insert(seeds.begin(), a.summary.x);
  }
  if (seeds.empty() || optimize::StopRequested()) {
    first.verdict += "; continuation: no easier rung climbed either (" + ladder + ")";
    return first;
  }
  ProblemSpec target = spec;
  target.seeds = seeds;
  Answer a = SolveProblem(target);
  a.verdict += "; by continuation from " + ladder;
  return a;
}

}  // namespace stepsynth::problems
