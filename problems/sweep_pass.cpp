#include "problems/sweep_pass.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/unit_system.hpp"
#include "optimize/solver.hpp"

namespace stepsynth::problems {

std::vector<double> SweepHeights(const SweepSpec& sweep) {
  const int n = static_cast<int>(std::floor((sweep.to - sweep.from) / sweep.step + 1e-9)) + 1;
  std::vector<double> heights;
  for (int i = 0; i < n; ++i) heights.push_back(sweep.from + i * sweep.step);
  return heights;
}

ProblemSpec SpecAtHeight(const ProblemSpec& spec, double height_m) {
  ProblemSpec s = spec;
  s.base.step.height_m = height_m;
  s.name = fmt::format("{} (step {})", spec.name, ShowLength(height_m, spec.units));
  return s;
}

std::vector<Answer> SweepUpward(const ProblemSpec& spec, const std::vector<double>& heights, std::size_t first,
                                std::size_t end, const std::vector<PriorDesign>& priors) {
  if (first > end || end > heights.size()) throw std::invalid_argument("SweepUpward: heights [first, end) out of range");
  std::vector<Answer> out;
  for (std::size_t i = first; i < end; ++i) {
    ProblemSpec s = SpecAtHeight(spec, heights[i]);
    if (spec.solver.progress)
      std::cerr << fmt::format("sweep {}/{}: step height {}\n", i + 1, heights.size(),
                               ShowLength(s.base.step.height_m, spec.units));
    try {
      Validate(s.base);
    } catch (const std::invalid_argument& e) {
      Answer a;
      a.spec = s;
      a.best = s.base;
      a.verdict = std::string("invalid at this step height: ") + e.what();
      out.push_back(a);
      continue;
    }
    // Continuation: every design found below this height, the tallest first;
    // the pass's own answers before a prior found at the same height.
    std::vector<PriorDesign> below;
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (it->summary.feasible && !it->summary.x.empty())
        below.push_back({it->spec.base.step.height_m, it->summary.x});
    for (const PriorDesign& p : priors) {
      const bool shadowed = std::any_of(below.begin(), below.end(),
                                        [&](const PriorDesign& b) { return b.step_height_m == p.step_height_m; });
      if (p.step_height_m < s.base.step.height_m && !shadowed) below.push_back(p);
    }
    std::stable_sort(below.begin(), below.end(),
                     [](const PriorDesign& a, const PriorDesign& b) { return a.step_height_m > b.step_height_m; });
    for (const PriorDesign& p : below) s.seeds.push_back(p.x);
    out.push_back(SolveProblem(s));
    if (out.back().summary.status == optimize::Status::kInterrupted) return out;
  }
  return out;
}

}  // namespace stepsynth::problems
