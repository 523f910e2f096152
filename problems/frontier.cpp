#include "problems/frontier.hpp"

#include <iostream>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth::problems {

namespace {

constexpr double kInchM = 0.0254;

bool NeedsMoreThan(const Answer& lower, const Answer& upper) {
  if (!upper.summary.feasible || upper.summary.x.empty()) return false;
  if (!lower.summary.feasible) return true;
  return lower.summary.objective > upper.summary.objective * (1.0 + kFrontierTolerance);
}

bool Improves(const Answer& candidate, const Answer& current) {
  if (!candidate.summary.feasible || candidate.summary.x.empty()) return false;
  if (!current.summary.feasible) return true;
  return candidate.summary.objective < current.summary.objective * (1.0 - kFrontierTolerance);
}

std::string ObjectiveText(const Answer& a) {
  if (!a.summary.feasible) return "none feasible";
  return a.spec.objective == Objective::kSliderHeight ? fmt::format("{:.3f} in", a.summary.objective / kInchM)
                                                      : fmt::format("{:.4g}", a.summary.objective);
}

/// Why `lower` stays above `upper`: does the upper design climb the lower step?
std::string WhyStillAbove(const Answer& lower, const Answer& upper) {
  Scenario sc = upper.best;
  sc.step.height_m = lower.spec.base.step.height_m;
  std::string outcome;
  try {
    Validate(sc);
    outcome = ToString(Simulate(sc).outcome);
  } catch (const std::exception& e) {
    outcome = std::string("invalid (") + e.what() + ")";
  }
  return fmt::format("needs more than the {:.3f} in step above it ({} against {}): that step's design, "
                     "run at {:.3f} in, ends {}",
                     upper.spec.base.step.height_m / kInchM, ObjectiveText(lower), ObjectiveText(upper),
                     lower.spec.base.step.height_m / kInchM, outcome);
}

}  // namespace

std::vector<std::size_t> NonMonotonePoints(const std::vector<Answer>& frontier) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i + 1 < frontier.size(); ++i)
    if (NeedsMoreThan(frontier[i], frontier[i + 1])) out.push_back(i);
  return out;
}

FrontierRepair RepairFrontier(std::vector<Answer>& frontier, const std::function<Answer(const ProblemSpec&)>& solve,
                              const FrontierRepairOptions& options, const std::function<bool()>& interrupted) {
  FrontierRepair repair;
  for (int pass = 0; pass < options.passes && !interrupted(); ++pass) {
    bool changed = false;
    // From the top down: a point repaired from above can then repair the one below it.
    for (std::size_t k = frontier.size(); k-- > 1 && !interrupted();) {
      Answer& lower = frontier[k - 1];
      const Answer& upper = frontier[k];
      if (!NeedsMoreThan(lower, upper)) continue;
      ProblemSpec s = lower.spec;
      s.seeds.clear();
      s.seeds.push_back(upper.summary.x);
      if (k >= 2 && frontier[k - 2].summary.feasible && !frontier[k - 2].summary.x.empty())
        s.seeds.push_back(frontier[k - 2].summary.x);
      if (!lower.summary.x.empty()) s.seeds.push_back(lower.summary.x);
      if (lower.spec.solver.progress)
        std::cerr << fmt::format("sweep repair: the {:.3f} in step needs more than the {:.3f} in step above it ({} "
                                 "against {}): searching it again from that design\n",
                                 lower.spec.base.step.height_m / kInchM, upper.spec.base.step.height_m / kInchM,
                                 ObjectiveText(lower), ObjectiveText(upper));
      Answer again = solve(s);
      ++repair.searches;
      const std::string before = ObjectiveText(lower);
      if (Improves(again, lower)) {
        again.frontier_note = fmt::format("searched again from the {:.3f} in step's design: {} -> {}",
                                          upper.spec.base.step.height_m / kInchM, before, ObjectiveText(again));
        lower = std::move(again);
        ++repair.improved;
        repair.replaced.push_back(k - 1);
        changed = true;
      } else {
        lower.frontier_note = fmt::format("searched again from the {:.3f} in step's design: nothing better ({})",
                                          upper.spec.base.step.height_m / kInchM, ObjectiveText(again));
      }
    }
    if (!changed) break;
  }
  repair.still_non_monotone = NonMonotonePoints(frontier);
  for (std::size_t i : repair.still_non_monotone) {
    const std::string why = WhyStillAbove(frontier[i], frontier[i + 1]);
    frontier[i].frontier_note += (frontier[i].frontier_note.empty() ? "" : "; ") + why;
  }
  return repair;
}

}  // namespace stepsynth::problems
