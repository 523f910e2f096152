// Shards of a step-height sweep (problems/sweep_shards.hpp, problems/sweep_pass.hpp):
// the heights are split into contiguous blocks, a shard seeded with every
// lower height's design gives the single sweep's answers, and the merge
// rejects overlapping, missing and mismatched shards, naming the file.
#include "problems/sweep_shards.hpp"

#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "problems/frontier.hpp"
#include "tests/problems/climber_slice.hpp"
#include "io/units.hpp"

namespace stepsynth::problems {
namespace {

using nlohmann::json;

TEST(SweepShards, ShardsCutTheHeightsIntoContiguousBlocksThatCoverEveryHeightOnce) {
  for (std::size_t n = 1; n <= 9; ++n) {
    for (int shards = 1; shards <= static_cast<int>(n); ++shards) {
      std::size_t next = 0;
      for (int k = 1; k <= shards; ++k) {
        const auto [first, end] = SweepShardRange(n, k, shards);
        EXPECT_EQ(first, next) << k << "/" << shards << " of " << n;
        EXPECT_LT(first, end) << "shard " << k << "/" << shards << " of " << n << " has no height";
        next = end;
      }
      EXPECT_EQ(next, n);
    }
  }
  EXPECT_EQ(SweepShardRange(7, 2, 3), (std::pair<std::size_t, std::size_t>{2, 4}));
}

TEST(SweepShards, TheHeightsAreTheSweepsWithItsEndIncluded) {
  const SweepSpec sweep{.key = "step.height", .from = 1.5 * kInch, .to = 2.0 * kInch, .step = 0.25 * kInch};
  const std::vector<double> h = SweepHeights(sweep);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[2], 1.5 * kInch + 2 * (0.25 * kInch));
}

/// The reduced real problem at four step heights around the climber's 1.625 in.
std::vector<double> SliceHeights() { return {1.55 * kInch, 1.60 * kInch, 1.65 * kInch, 1.70 * kInch}; }

TEST(SweepShards, AShardSeededWithTheLowerHeightsDesignsGivesTheSingleSweepsAnswersOnAnyThreadCount) {
  const ProblemSpec spec = testing::HeightGapSlice(60);
  const std::vector<double> heights = SliceHeights();
  const std::vector<Answer> single = SweepUpward(spec, heights, 0, heights.size());
  std::vector<PriorDesign> lower;
  for (std::size_t i = 0; i < 2; ++i)
    if (single[i].summary.feasible) lower.push_back({heights[i], single[i].summary.x});
  ASSERT_FALSE(lower.empty()) << "the slice found nothing below 1.65 in: no seed to pass on";
  ProblemSpec threaded = spec;
  threaded.solver.threads = 2;
  const std::vector<Answer> shard = SweepUpward(threaded, heights, 2, 4, lower);
  ASSERT_EQ(shard.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(shard[i].spec.base.step.height_m, heights[2 + i]);
    EXPECT_EQ(shard[i].spec.name, single[2 + i].spec.name);
    EXPECT_EQ(shard[i].summary.feasible, single[2 + i].summary.feasible) << i;
    EXPECT_EQ(shard[i].summary.x, single[2 + i].summary.x) << i;
    EXPECT_EQ(shard[i].summary.objective, single[2 + i].summary.objective) << i;
    EXPECT_EQ(shard[i].summary.evaluations, single[2 + i].summary.evaluations) << i;
  }
  // The seeds were those of the single sweep: tallest first, only the lower heights'.
  // A prior at a height at or above the shard's is no seed of it.
  const std::vector<Answer> above_only = SweepUpward(spec, heights, 0, 1, {{heights[3], single[3].summary.x}});
  EXPECT_EQ(above_only[0].summary.x, single[0].summary.x);
  EXPECT_EQ(above_only[0].summary.evaluations, single[0].summary.evaluations);
}

/// An answer at `step_in` with no point (its JSON point has "answer": null).
Answer Empty(double step_in) {
  Answer a;
  a.spec.objective = Objective::kSliderHeight;
  a.spec.name = "p";
  a.spec.base.step.height_m = step_in * kInch;
  a.verdict = "nothing";
  return a;
}

struct ShardSet {
  SweepSpec sweep{.key = "step.height", .from = 1.5 * kInch, .to = 2.0 * kInch, .step = 0.125 * kInch};  // 5 heights
  json header;
  std::vector<Answer> answers;
  ShardSet() {
    ProblemSpec spec;
    header = SweepShardBaseHeader(spec, sweep);
    header["inputs_digest"] = "0123456789abcdef";
    for (double h : SweepHeights(sweep)) answers.push_back(Empty(h / kInch));
  }
  json Shard(int k, int n) const {
    const auto [first, end] = SweepShardRange(answers.size(), k, n);
    return SweepShardToJson(header, k, n, std::vector<Answer>(answers.begin() + first, answers.begin() + end), sweep,
                            json::array());
  }
};

std::string MergeError(const std::vector<json>& shards, const std::vector<std::string>& names) {
  try {
    MergeSweepShards(shards, names);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepShards, MergedShardsInAnyOrderAreTheSweepsJson) {
  const ShardSet set;
  const MergedSweep merged = MergeSweepShards({set.Shard(3, 3), set.Shard(1, 3), set.Shard(2, 3)}, {"c", "a", "b"});
  EXPECT_EQ(MergedSweepJson(merged), SweepToJson(set.answers, set.sweep));
  EXPECT_NE(MergedSweepTable(merged).find("nothing"), std::string::npos);
}

// `stepsynth merge --units`: the table in the system asked for, else in the shards' own.
TEST(SweepShards, TheMergedTableIsInTheUnitsAskedForElseInTheShards) {
  const ShardSet set;  // a default ProblemSpec's shards: SI
  const MergedSweep merged = MergeSweepShards({set.Shard(1, 2), set.Shard(2, 2)}, {"a", "b"});
  const std::string own = MergedSweepTable(merged), imperial = MergedSweepTable(merged, UnitSystem::kImperial);
  EXPECT_NE(own.find("step [mm]"), std::string::npos) << own;
  EXPECT_NE(own.find("38.100"), std::string::npos) << own;  // 1.5 in
  EXPECT_NE(imperial.find("step [in]"), std::string::npos) << imperial;
  EXPECT_NE(imperial.find("1.500"), std::string::npos) << imperial;
  EXPECT_EQ(MergedSweepTable(merged, UnitSystem::kSi), own);
}

TEST(SweepShards, MergeRejectsOverlappingMissingAndMismatchedShardsNamingTheFile) {
  const ShardSet set;
  EXPECT_NE(MergeError({set.Shard(1, 2), set.Shard(1, 2)}, {"one.json", "again.json"})
                .find("again.json: shard 1/2 given twice (also one.json)"),
            std::string::npos);
  EXPECT_NE(MergeError({set.Shard(1, 3), set.Shard(3, 3)}, {"a.json", "c.json"}).find("missing sweep shard(s) 2/3"),
            std::string::npos);
  EXPECT_NE(MergeError({set.Shard(1, 2), set.Shard(2, 3)}, {"a.json", "b.json"}).find("b.json: a shard of 3 shards"),
            std::string::npos);
  ShardSet other;
  other.header["inputs_digest"] = "fedcba9876543210";
  EXPECT_NE(MergeError({set.Shard(1, 2), other.Shard(2, 2)}, {"a.json", "other.json"}).find("other.json: from another sweep"),
            std::string::npos);
  json interrupted = set.Shard(2, 2);
  interrupted["complete"] = false;
  EXPECT_NE(MergeError({set.Shard(1, 2), interrupted}, {"a.json", "cut.json"}).find("cut.json: shard 2/2 is incomplete"),
            std::string::npos);
  json short_of_one = set.Shard(2, 2);
  short_of_one["frontier"].erase(0);
  EXPECT_NE(MergeError({set.Shard(1, 2), short_of_one}, {"a.json", "short.json"}).find("short.json: 2 points where shard 2/2 has 3"),
            std::string::npos);
  json moved = set.Shard(2, 2);
  moved["frontier"][0]["step_height"] = 1.0;
  EXPECT_NE(MergeError({set.Shard(1, 2), moved}, {"a.json", "moved.json"}).find("moved.json: point 0 is at step height"),
            std::string::npos);
  EXPECT_NE(MergeError({SweepToJson(set.answers, set.sweep)}, {"whole.json"}).find("whole.json: a whole sweep"),
            std::string::npos);
}

/// A sweep point with a feasible design of slider height `slider_in`.
json FeasiblePoint(double step_in, double slider_in) {
  return {{"step_height", step_in * kInch}, {"feasible", true}, {"verified", true}, {"mujoco_confirmed", nullptr},
          {"objective", slider_in * kInch}, {"verdict", "found"}, {"frontier_note", nullptr},
          {"answer", {{"kind", "optimise"}, {"feasible", true},
                      {"variables", json::array({{{"name", "slider.height"}, {"value", slider_in * kInch}}})}}}};
}

TEST(SweepShards, TheMergeNotesANonMonotonePointAndHowToSearchItAgain) {
  ShardSet set;
  MergedSweep merged;
  merged.header = set.header;
  merged.points = {FeasiblePoint(1.5, 6), FeasiblePoint(1.625, 8), FeasiblePoint(1.75, 7), FeasiblePoint(1.875, 7.5),
                   FeasiblePoint(2.0, 9)};
  EXPECT_EQ(NoteNonMonotone(merged, "HINT"), (std::vector<std::size_t>{1}));
  const std::string note = merged.points[1]["frontier_note"].get<std::string>();
  EXPECT_NE(note.find("needs more than the 44.45 mm step above it"), std::string::npos) << note;
  EXPECT_NE(note.find("HINT"), std::string::npos) << note;
  EXPECT_TRUE(merged.points[0]["frontier_note"].is_null());
}

TEST(SweepShards, SeedsComeFromFeasiblePointsOfTheSameFreeVariablesOnly) {
  ProblemSpec spec;
  spec.parameters = {{"slider.height", 0.1, 0.3, 0.2}};
  json sweep = {{"kind", "sweep"}, {"frontier", json::array({FeasiblePoint(1.5, 6), FeasiblePoint(1.625, 8)})}};
  sweep["frontier"][1]["feasible"] = false;
  const std::vector<PriorDesign> priors = PriorDesignsFromJson(sweep, spec, "s.json");
  ASSERT_EQ(priors.size(), 1u);
  EXPECT_EQ(priors[0].step_height_m, 1.5 * kInch);
  EXPECT_EQ(priors[0].x, (std::vector<double>{6 * kInch}));
  ProblemSpec other = spec;
  other.parameters = {{"slider.mass", 0.5, 1.5, 1.0}};
  try {
    PriorDesignsFromJson(sweep, other, "s.json");
    FAIL() << "a design of other variables was taken as a seed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: its designs' free variables (slider.height) are not this problem's "
                                         "(slider.mass)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(PriorDesignsFromJson(json{{"kind", "compare"}}, spec, "c.json"), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::problems
