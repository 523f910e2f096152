#include "problems/continuation.hpp"

#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "optimize/stop.hpp"

namespace stepsynth::problems {

Answer SolveWithContinuation(const ProblemSpec& spec, const ContinuationOptions& o) {
  // solver.max_time is the wall-clock budget of the whole run, the ladder
  // included: each later solve gets what is left (below 1 ms, none is run).
  const auto start = std::chrono::steady_clock::now();
  auto time_left = [&] {
    return spec.solver.max_time_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  constexpr double kLeastTime = 1e-3;  // s, the smallest solver.max_time
  Answer first = SolveProblem(spec);
  const double H = spec.base.step.height_m, r = spec.base.robot.wheel_radius_m;
  if (first.summary.feasible || spec.strategy != Strategy::kSynthesis || optimize::StopRequested() || !(H > r) ||
      o.rungs < 1)
    return first;
  std::vector<std::vector<double>> seeds;
  std::string ladder;
  bool out_of_time = false;
  for (int k = 0; k < o.rungs && !optimize::StopRequested(); ++k) {
    if (time_left() < kLeastTime) {
      out_of_time = true;
      break;
    }
    ProblemSpec rung = spec;
    rung.solver.max_time_s = time_left();
    rung.base.step.height_m = r + (H - r) * k / o.rungs;
    rung.solver.max_evaluations = std::max(50, spec.solver.max_evaluations / 2);
    rung.seeds = seeds;
    rung.confirm.required = false;  // a rung's answer is only a seed; the target's answer is confirmed
    if (spec.solver.progress)
      std::cerr << fmt::format("[continuation] rung {}/{}: step height {:.3f} in\n", k + 1, o.rungs, rung.base.step.height_m / 0.0254);
    const Answer a = SolveProblem(rung);
    ladder += fmt::format("{}{:.3f} in {}", ladder.empty() ? "" : ", ", rung.base.step.height_m / 0.0254,
                          a.summary.feasible ? "climbs" : "infeasible");
    if (a.summary.feasible) seeds.insert(seeds.begin(), a.summary.x);
  }
  if (seeds.empty() || optimize::StopRequested() || time_left() < kLeastTime) {
    if (out_of_time || time_left() < kLeastTime)
      first.verdict += fmt::format("; continuation: the wall-time budget of {:g} s (solver.max_time) ran out{}",
                                   spec.solver.max_time_s, ladder.empty() ? "" : " after " + ladder);
    else
      first.verdict += "; continuation: no easier rung climbed either (" + ladder + ")";
    return first;
  }
  ProblemSpec target = spec;
  target.solver.max_time_s = time_left();
  target.seeds = seeds;
  Answer a = SolveProblem(target);
  a.verdict += "; by continuation from " + ladder;
  return a;
}

}  // namespace stepsynth::problems
