// --starts K for the synthesis strategy: K whole searches from consecutive
// seeds, the best answer, every start listed with the spread of the answers.
#include "problems/multi_start.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/problems/climber_slice.hpp"

namespace stepsynth::problems {
namespace {

ProblemSpec Slice() { return testing::HeightGapSlice(300); }

TEST(MultiStart, RunsOneSearchPerSeedAndAnswersWithTheBest) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 5;
  spec.solver.starts = 3;
  const Answer a = SolveWithStarts(spec);
  ASSERT_EQ(a.starts.size(), 3u);
  double best = INFINITY;
  for (std::size_t i = 0; i < a.starts.size(); ++i) {
    EXPECT_EQ(a.starts[i].seed, 5u + i);
    if (a.starts[i].verified) best = std::min(best, a.starts[i].objective);
  }
  ASSERT_TRUE(std::isfinite(best)) << a.Report();
  EXPECT_TRUE(a.verified);
  EXPECT_DOUBLE_EQ(a.summary.objective, best);  // the best verified start is the answer
  // Each start is the single-start answer of its seed.
  ProblemSpec one = Slice();
  one.solver.seed = 6;
  EXPECT_DOUBLE_EQ(SolveWithStarts(one).summary.objective, a.starts[1].objective);
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_EQ(j["starts"].size(), 3u);
  EXPECT_GE(j["start_spread"].get<double>(), 0.0);
  EXPECT_NE(a.Report().find("starts: 3 (seeds 5 to 7)"), std::string::npos) << a.Report();
}

TEST(MultiStart, SpreadIsTheRangeOverTheMedianOfTheFeasibleAnswers) {
  std::vector<StartOutcome> s(4);
  const double objective[] = {1.0, 1.2, 2.0, 0.5};
  for (int i = 0; i < 4; ++i) s[i] = {static_cast<unsigned>(i), "", i != 3, i != 3, objective[i]};
  EXPECT_DOUBLE_EQ(StartSpread(s), (2.0 - 1.0) / 1.2);  // the infeasible 0.5 does not count
  EXPECT_DOUBLE_EQ(StartSpread({s[0]}), 0.0);
}

}  // namespace
}  // namespace stepsynth::problems
