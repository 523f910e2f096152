#include "optimize/history.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

std::vector<HistoryEntry> Descending(int n) {
  std::vector<HistoryEntry> h;
  for (int i = 1; i <= n; ++i) h.push_back({i, 1.0 / i, i % 3 == 0 ? 0.1 : -0.1, true});
  return h;
}

TEST(ThinHistory, KeepsAShortHistoryWholeWithItsBestSoFar) {
  const std::vector<HistoryEntry> h = {{1, 5.0, -1.0, true}, {2, 3.0, 0.5, true}, {3, 4.0, 0.2, true},
                                       {4, 1.0, -0.1, true}, {5, 2.0, 0.0, true}};
  const auto t = ThinHistory(h, 10);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_TRUE(std::isnan(t[0].best_feasible_objective));  // nothing feasible yet
  EXPECT_EQ(t[1].best_feasible_objective, 3.0);
  EXPECT_EQ(t[2].best_feasible_objective, 3.0);  // 4 is worse
  EXPECT_EQ(t[3].best_feasible_objective, 3.0);  // 1 is infeasible
  EXPECT_EQ(t[4].best_feasible_objective, 2.0);
  EXPECT_EQ(t[4].best_worst_constraint, 0.5);
}

TEST(ThinHistory, ALongHistoryKeepsTheEndsEveryImprovementAndStaysInBudget) {
  const auto h = Descending(100000);  // every feasible evaluation improves: 33,333 improvements
  const auto t = ThinHistory(h, 2000);
  EXPECT_LE(t.size(), 2002u);
  EXPECT_GE(t.size(), 1500u);
  EXPECT_EQ(t.front().entry.evaluation, 1);
  EXPECT_EQ(t.back().entry.evaluation, 100000);
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_LT(t[i - 1].entry.evaluation, t[i].entry.evaluation);             // in order
    if (!std::isnan(t[i - 1].best_feasible_objective))  // NaN until the first feasible one
      EXPECT_LE(t[i].best_feasible_objective, t[i - 1].best_feasible_objective);  // best so far never worsens
  }
  // The best so far at the end is the history's best feasible objective.
  EXPECT_DOUBLE_EQ(t.back().best_feasible_objective, 1.0 / 99999);
}

TEST(ThinHistory, FewImprovementsAreAllKept) {
  std::vector<HistoryEntry> h;
  for (int i = 1; i <= 50000; ++i) h.push_back({i, i == 777 ? 2.0 : (i == 40001 ? 1.0 : 9.0), i >= 777 ? 0.0 : -1.0, true});
  const auto t = ThinHistory(h, 500);
  bool saw_777 = false, saw_40001 = false;
  for (const ThinnedEntry& e : t) {
    saw_777 |= e.entry.evaluation == 777;
    saw_40001 |= e.entry.evaluation == 40001;
  }
  EXPECT_TRUE(saw_777);
  EXPECT_TRUE(saw_40001);
  EXPECT_LE(t.size(), 502u);
}

}  // namespace
}  // namespace stepsynth::optimize
