// A sweep's frontier made monotone: a lower step that needs more than the
// taller step above it is searched again from the taller step's design.
#include "problems/frontier.hpp"

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "io/units.hpp"

namespace stepsynth::problems {
namespace {


/// An answer at step height `step_in` whose slider height is `slider_in` (0: none feasible).
Answer Point(double step_in, double slider_in) {
  Answer a;
  a.spec.objective = Objective::kSliderHeight;
  a.spec.base = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  a.spec.base.step.height_m = step_in * kInch;
  a.best = a.spec.base;
  a.summary.feasible = slider_in > 0.0;
  a.summary.objective = slider_in * kInch;
  a.summary.x = {slider_in * kInch};
  return a;
}

TEST(Frontier, APointAboveItsUpperNeighbourOrEmptyBelowAFeasibleOneIsNonMonotone) {
  EXPECT_TRUE(NonMonotonePoints({Point(1.5, 6), Point(1.75, 7), Point(2.0, 9)}).empty());
  EXPECT_EQ(NonMonotonePoints({Point(1.5, 8), Point(1.75, 7), Point(2.0, 9)}), (std::vector<std::size_t>{0}));
  EXPECT_EQ(NonMonotonePoints({Point(1.5, 0), Point(1.75, 7)}), (std::vector<std::size_t>{0}));
  // Nothing feasible above: nothing to compare with.
  EXPECT_TRUE(NonMonotonePoints({Point(1.5, 8), Point(1.75, 0)}).empty());
  // Within the tolerance the searches' own precision: equal.
  EXPECT_TRUE(NonMonotonePoints({Point(1.5, 7.001), Point(1.75, 7)}).empty());
}

TEST(Frontier, RepairSearchesAgainFromTheUpperDesignTopDownAndKeepsOnlyBetterAnswers) {
  // 1.50 in needs 9 in and 1.75 in needs 8 in, above 2.00 in's 7 in: both are searched again.
  std::vector<Answer> frontier = {Point(1.5, 9), Point(1.75, 8), Point(2.0, 7)};
  std::vector<double> first_seeds;
  auto solve = [&](const ProblemSpec& s) {
    first_seeds.push_back(s.seeds.front()[0] / kInch);
    // The fake search finds the seed's slider height again, less 0.5 in, at 1.75 in only.
    const double step_in = s.base.step.height_m / kInch;
    Answer a = Point(step_in, step_in == 1.75 ? s.seeds.front()[0] / kInch - 0.5 : 10.0);
    a.spec = s;
    return a;
  };
  const FrontierRepair r = RepairFrontier(frontier, solve);
  // Pass 1: 1.75 from 2.00's 7 in -> 6.5 in (better); then 1.50 from 1.75's new 6.5 in: the fake gives 10 in (kept 9).
  // Pass 2: 1.50 (9 in) is still above 6.5 in: searched again from 6.5 in, still nothing better.
  ASSERT_EQ(first_seeds, (std::vector<double>{7.0, 6.5, 6.5}));
  EXPECT_EQ(r.searches, 3);
  EXPECT_EQ(r.improved, 1);
  EXPECT_EQ(r.replaced, (std::vector<std::size_t>{1}));
  EXPECT_NEAR(frontier[1].summary.objective / kInch, 6.5, 1e-12);
  EXPECT_NEAR(frontier[0].summary.objective / kInch, 9.0, 1e-12);
  EXPECT_EQ(r.still_non_monotone, (std::vector<std::size_t>{0}));
  EXPECT_NE(frontier[1].frontier_note.find("searched again from the 2.000 in step's design: 8.000 in -> 6.500 in"),
            std::string::npos) << frontier[1].frontier_note;
  // The point left above its neighbour says so, and what the neighbour's design does on its step.
  EXPECT_NE(frontier[0].frontier_note.find("nothing better (10.000 in)"), std::string::npos) << frontier[0].frontier_note;
  EXPECT_NE(frontier[0].frontier_note.find("needs more than the 1.750 in step above it (9.000 in against 6.500 in)"),
            std::string::npos) << frontier[0].frontier_note;
  EXPECT_NE(frontier[0].frontier_note.find("run at 1.500 in, ends "), std::string::npos) << frontier[0].frontier_note;
  EXPECT_TRUE(frontier[2].frontier_note.empty());
}

TEST(Frontier, AMonotoneFrontierIsLeftAloneAndAnInterruptStopsTheRepair) {
  std::vector<Answer> monotone = {Point(1.5, 6), Point(1.75, 7)};
  int calls = 0;
  auto solve = [&](const ProblemSpec& s) { ++calls; Answer a; a.spec = s; return a; };
  EXPECT_EQ(RepairFrontier(monotone, solve).searches, 0);
  std::vector<Answer> broken = {Point(1.5, 9), Point(1.75, 7)};
  EXPECT_EQ(RepairFrontier(broken, solve, {}, [] { return true; }).searches, 0);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace stepsynth::problems
