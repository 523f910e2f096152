#include "optimize/history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stepsynth::optimize {

std::vector<ThinnedEntry> ThinHistory(std::span<const HistoryEntry> history, std::size_t max_entries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  max_entries = std::max<std::size_t>(max_entries, 2);
  const std::size_t n = history.size();
  // Pass 1: best so far at every evaluation and which ones improved it.
  std::vector<ThinnedEntry> all(n);
  std::vector<bool> improved(n, false);
  double best_objective = nan, best_worst = nan;
  for (std::size_t i = 0; i < n; ++i) {
    const HistoryEntry& h = history[i];
    if (h.ok && std::isfinite(h.worst_constraint) && (std::isnan(best_worst) || h.worst_constraint > best_worst)) {
      best_worst = h.worst_constraint;
      improved[i] = true;
    }
    if (h.ok && h.worst_constraint >= 0.0 && std::isfinite(h.objective) &&
        (std::isnan(best_objective) || h.objective < best_objective)) {
      best_objective = h.objective;
      improved[i] = true;
    }
    all[i] = ThinnedEntry{h, best_objective, best_worst};
  }
  if (n <= max_entries) return all;
  // Pass 2: the improvements (thinned evenly if they alone are too many),
  // then an even stride of the rest with half the budget.
  std::vector<std::size_t> improvements;
  for (std::size_t i = 0; i < n; ++i)
    if (improved[i]) improvements.push_back(i);
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  const std::size_t improvement_budget = max_entries / 2;
  if (improvements.size() <= improvement_budget) {
    for (std::size_t i : improvements) keep[i] = true;
  } else {
    for (std::size_t k = 0; k < improvement_budget; ++k)
      keep[improvements[k * improvements.size() / improvement_budget]] = true;
    keep[improvements.back()] = true;
  }
  const std::size_t stride_budget = max_entries - improvement_budget - 2;
  const std::size_t stride = stride_budget > 0 ? (n + stride_budget - 1) / stride_budget : n;
  for (std::size_t i = 0; i < n; i += stride) keep[i] = true;
  std::vector<ThinnedEntry> out;
  out.reserve(max_entries + 2);
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(all[i]);
  return out;
}

}  // namespace stepsynth::optimize
