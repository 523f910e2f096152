#include "problems/multi_start.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "optimize/stop.hpp"
#include "problems/continuation.hpp"

namespace stepsynth::problems {

namespace {

/// True when `a` is the better answer: verified beats feasible beats
/// neither, then the lower (minimised) objective.
bool Better(const Answer& a, const Answer& b) {
  auto rank = [](const Answer& x) { return x.verified ? 2 : x.summary.feasible ? 1 : 0; };
  if (rank(a) != rank(b)) return rank(a) > rank(b);
  return rank(a) > 0 && a.summary.objective < b.summary.objective;
}

}  // namespace

double StartSpread(const std::vector<StartOutcome>& starts) {
  std::vector<double> v;
  for (const StartOutcome& s : starts)
    if (s.feasible && std::isfinite(s.objective)) v.push_back(s.objective);
  if (v.size() < 2) return 0.0;
  std::sort(v.begin(), v.end());
  const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return median != 0.0 ? (v.back() - v.front()) / std::abs(median) : 0.0;
}

Answer SolveWithStarts(const ProblemSpec& spec) {
  const int k = spec.strategy == Strategy::kSynthesis ? std::max(1, spec.solver.starts) : 1;
  if (k == 1) return SolveWithContinuation(spec);
  Answer best;
  bool have = false;
  std::vector<StartOutcome> outcomes;
  for (int i = 0; i < k; ++i) {
    ProblemSpec s = spec;
    s.solver.seed = spec.solver.seed + static_cast<unsigned>(i);
    s.solver.starts = 1;
    s.robust.seed = s.solver.seed;  // the search samples follow the start's seed, as one run's do
    if (spec.solver.progress)
      std::cerr << fmt::format("[starts] start {}/{}: seed {}\n", i + 1, k, s.solver.seed);
    const auto t0 = std::chrono::steady_clock::now();
    Answer a = SolveWithContinuation(s);
    StartOutcome o;
    o.seed = s.solver.seed;
    o.status = optimize::ToString(a.summary.status);
    o.feasible = a.summary.feasible;
    o.verified = a.verified;
    o.objective = a.summary.x.empty() ? NAN : ShownObjective(spec.objective, a.summary.objective);
    o.evaluations = a.summary.evaluations;
    o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (a.robust) o.rigid_probability = a.robust->probability;
    if (a.robust_engine) o.engine_probability = a.robust_engine->engine_probability();
    outcomes.push_back(o);
    if (spec.solver.progress)
      std::cerr << fmt::format("[starts] start {}/{}: {} {}, objective {}, {:.1f} s\n", i + 1, k, o.status,
                               o.verified ? "verified" : "not verified",
                               std::isfinite(o.objective) ? ObjectiveText(spec.objective, o.objective, spec.units) : "-",
                               o.wall_time_s);
    if (!have || Better(a, best)) {
      best = std::move(a);
      have = true;
    }
    if (optimize::StopRequested()) break;
  }
  best.starts = std::move(outcomes);
  best.spec.solver.starts = k;  // echo what was asked
  best.spec.solver.seed = spec.solver.seed;
  return best;
}

}  // namespace stepsynth::problems
