// The evaluation history of a search, thinned for output: a 100,000-evaluation
// run keeps every evaluation in memory (Summary::history), but a JSON answer
// or a report needs only the path of the best so far and an even sample of
// the rest to draw convergence (best so far against evaluations).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "optimize/solver.hpp"

namespace stepsynth::optimize {

/// One kept evaluation with the best so far at that point.
struct ThinnedEntry {
  HistoryEntry entry;
  /// The best objective of the feasible evaluations (worst_constraint >= 0,
  /// ok) up to and including this one; NaN while none is feasible.
  double best_feasible_objective = 0.0;
  /// The largest worst_constraint so far (how close the search came to
  /// feasibility); NaN before the first ok evaluation.
  double best_worst_constraint = 0.0;
};

/// Keeps at most about `max_entries` of `history` (at least the first and the
/// last evaluation, every one that improved a best-so-far value, and an even
/// stride of the others; when the improvements alone exceed the budget, an
/// even stride of them). The order is the history's; `max_entries` >= 2.
/// Objectives are minimised (the Summary's convention).
std::vector<ThinnedEntry> ThinHistory(std::span<const HistoryEntry> history, std::size_t max_entries);

/// The answers' default budget: a convergence plot of 2,000 points is smooth,
/// and the JSON stays well under 1 MB.
inline constexpr std::size_t kHistoryEntriesKept = 2000;

}  // namespace stepsynth::optimize
