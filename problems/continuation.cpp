#include "problems/continuation.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <iostream>

#include <fmt/format.h>

#include "io/unit_system.hpp"
#include "optimize/stop.hpp"

namespace stepsynth::problems {

Answer SolveWithContinuation(const ProblemSpec& spec, const ContinuationOptions& o) {
  // solver.max_time is the wall-clock cap of the whole run, the ladder
  // included: each later solve gets what is left (below 1 ms, none is run).
  // The counts (solver.max_evaluations, halved for a rung) are the budget.
  const auto start = std::chrono::steady_clock::now();
  auto time_left = [&] {
    return spec.solver.max_time_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  constexpr double kLeastTime = 1e-3;  // s, the smallest solver.max_time
  Answer first = SolveProblem(spec);
  long evaluations = first.summary.evaluations;  // of the whole run: target, rungs, target again
  const double H = spec.base.step.height_m, r = spec.base.robot.wheel_radius_m;
  // The ladder finds designs that climb nominally; a robust answer whose
  // nominal run climbs has found that region already (its search fell short
  // of the probability, which easier steps would not tell).
  const bool climbing_region_found = spec.robust.enabled() && first.result.Climbed();
  // The tallest step moves the step height itself: a ladder of fixed lower
  // steps has nothing to add (its own search starts at the lower bound).
  if (first.summary.feasible || spec.strategy != Strategy::kSynthesis || optimize::StopRequested() || !(H > r) ||
      o.rungs < 1 || climbing_region_found || spec.question == Question::kTallestStep)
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
      std::cerr << fmt::format("[continuation] rung {}/{}: step height {}\n", k + 1, o.rungs, ShowLength(rung.base.step.height_m, spec.units));
    const Answer a = SolveProblem(rung);
    evaluations += a.summary.evaluations;
    ladder += fmt::format("{}{} {}", ladder.empty() ? "" : ", ", ShowLength(rung.base.step.height_m, spec.units),
                          a.summary.feasible ? "climbs" : "infeasible");
    if (a.summary.feasible) seeds.insert(seeds.begin(), a.summary.x);
  }
  if (seeds.empty() || optimize::StopRequested() || time_left() < kLeastTime) {
    if (out_of_time || time_left() < kLeastTime)
      first.verdict += fmt::format("; continuation: the wall-clock cap of {:g} s (solver.max_time) ran out{}: not reproducible",
                                   spec.solver.max_time_s, ladder.empty() ? "" : " after " + ladder);
    else
      first.verdict += "; continuation: no easier rung climbed either (" + ladder + ")";
    return first;
  }
  ProblemSpec target = spec;
  target.solver.max_time_s = time_left();
  target.seeds = seeds;
  Answer a = SolveProblem(target);
  evaluations += a.summary.evaluations;
  // The summary counts the whole run, so that its budget figures are honest;
  // the evaluation numbers inside its message are the last solve's.
  a.summary.evaluations = static_cast<int>(std::min<long>(evaluations, std::numeric_limits<int>::max()));
  a.summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  a.summary.message += "; evaluation numbers above count from the last, seeded solve of the continuation";
  a.verdict += fmt::format("; by continuation from {} ({} evaluations in {:.1f} s in all)", ladder,
                           a.summary.evaluations, a.summary.wall_time_s);
  return a;
}

}  // namespace stepsynth::problems
