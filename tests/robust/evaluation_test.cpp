#include "robust/evaluation.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "robust/shards.hpp"
#include "robust/statistics.hpp"
#include "robust/summary.hpp"
#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

using testing::ClimbingExample;
using testing::Uniform;

std::vector<SampleRecord> Evaluate(const SampleSpace& space, const Scenario& sc, std::uint64_t seed, long first,
                              long end, int threads) {
  EvaluationOptions o;
  o.seed = seed, o.first = first, o.end = end, o.threads = threads;
  return EvaluateSamples(space, sc, o).records;
}

void ExpectSame(const SampleRecord& a, const SampleRecord& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.climbed, b.climbed);
  EXPECT_EQ(a.margins.climb_margin_m, b.margins.climb_margin_m);
  EXPECT_EQ(a.margins.traction_margin, b.margins.traction_margin);
  EXPECT_EQ(a.margins.tip_margin_rad, b.margins.tip_margin_rad);
}

TEST(EvaluateSamples, SameSamplesWithOneTwoThreadsAndThreeShards) {
  const Scenario sc = ClimbingExample();
  const SampleSpace space(sc, DefaultUncertainty());
  const long n = 10;
  const auto serial = Evaluate(space, sc, 3, 0, n, 1);
  const auto two = Evaluate(space, sc, 3, 0, n, 2);
  std::vector<SampleRecord> sharded;
  for (int k = 1; k <= 3; ++k) {
    const auto [a, b] = ShardRange(n, k, 3);
    for (SampleRecord& r : Evaluate(space, sc, 3, a, b, 2)) sharded.push_back(std::move(r));
  }
  ASSERT_EQ(serial.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(two.size(), serial.size());
  ASSERT_EQ(sharded.size(), serial.size());
  for (long i = 0; i < n; ++i) {
    ExpectSame(serial[i], two[i]);
    ExpectSame(serial[i], sharded[i]);
  }
  // Another seed draws other samples.
  const auto other = Evaluate(space, sc, 4, 0, 2, 1);
  EXPECT_NE(other[0].values, serial[0].values);
  EXPECT_NE(other[1].values, serial[1].values);
}

TEST(EvaluateSamples, WorstSamplesReproduceWithSimulate) {
  const Scenario sc = ClimbingExample();
  const SampleSpace space(sc, DefaultUncertainty());
  const auto records = Evaluate(space, sc, 1, 0, 12, 2);
  const std::vector<long> worst = WorstIndices(records, 4);
  ASSERT_EQ(worst.size(), 4u);
  for (long i : worst) {
    const std::string toml = ScenarioToToml(SampleScenario(space, sc, 1, i));
    const Result again = Simulate(ParseScenarioToml(toml));
    EXPECT_EQ(ToString(again.outcome), records[i].outcome) << "sample " << i;
    EXPECT_NEAR(again.margins.climb_margin_m, records[i].margins.climb_margin_m, 1e-9) << "sample " << i;
  }
  // Worst first: the scores do not decrease along the list, nor the climb
  // margins among failures.
  for (std::size_t k = 1; k < worst.size(); ++k) {
    const SampleRecord& a = records[worst[k - 1]];
    const SampleRecord& b = records[worst[k]];
    EXPECT_LE(SampleScore(a), SampleScore(b));
    if (a.climbed == b.climbed) { EXPECT_LE(a.margins.climb_margin_m, b.margins.climb_margin_m); }
  }
}

SampleRecord Record(bool climbed, double climb_margin_m) {
  SampleRecord r;
  r.climbed = climbed;
  r.outcome = climbed ? "climbed" : "flipped_forward";
  r.margins.climb_margin_m = climb_margin_m;
  return r;
}

TEST(SampleScore, EveryClimbScoresAboveEveryFailureHoweverDeepItsCornerTouch) {
  // A climb over the corner records a negative touch margin (tens of mm for a
  // wheel rolling over it); a failure can have cleared the corner first.
  const double deep_corner_climb = SampleScore(Record(true, -0.050));
  EXPECT_GT(deep_corner_climb, 0.0);
  EXPECT_LT(SampleScore(Record(false, +0.020)), 0.0);
  EXPECT_LT(SampleScore(Record(false, +0.020)), deep_corner_climb);
  EXPECT_DOUBLE_EQ(SampleScore(Record(false, +0.020)), -0.001);
  EXPECT_DOUBLE_EQ(SampleScore(Record(false, -0.030)), -0.001);
  // A clear climb scores c + margin.
  EXPECT_DOUBLE_EQ(SampleScore(Record(true, 0.004)), 0.005);
  SampleRecord invalid;
  invalid.valid = false;
  EXPECT_EQ(SampleScore(invalid), -INFINITY);
}

TEST(SampleScore, IsContinuousAndIncreasingAcrossTheCornerBorderOfAClimb) {
  double previous = SampleScore(Record(true, -0.010));
  for (double m = -0.010 + 1e-4; m <= 0.010; m += 1e-4) {
    const double s = SampleScore(Record(true, m));
    EXPECT_GT(s, previous) << m;
    EXPECT_LT(s - previous, 1.0001e-4) << m;  // slope at most 1
    previous = s;
  }
  EXPECT_NEAR(SampleScore(Record(true, -1e-9)), SampleScore(Record(true, 1e-9)), 3e-9);
}

/// Whether the climbing example climbs with the front wheel `gap` from the riser.
bool ClimbsAtGap(Scenario sc, double gap) {
  sc.step.gap_m = gap;
  sc.simulation.sample_rate_hz = 0.0;
  return Simulate(sc).Climbed();
}

/// The border between a climbing gap `in` and a failing gap `out`, to 1 um.
double Border(const Scenario& sc, double in, double out) {
  while (std::fabs(out - in) > 1e-6) {
    const double mid = 0.5 * (in + out);
    (ClimbsAtGap(sc, mid) ? in : out) = mid;
  }
  return 0.5 * (in + out);
}

// The success region in the gap alone is an interval [lo, hi] around the
// nominal gap (found here by bisection); sampling the gap uniformly over an
// interval twice as wide must give P(climbed) = (hi - lo) / range within its
// Wilson interval.
TEST(EvaluateSamples, GapWindowGivesTheAnalyticProbability) {
  const Scenario sc = ClimbingExample();
  const double g0 = sc.step.gap_m;
  ASSERT_TRUE(ClimbsAtGap(sc, g0));
  double below = g0, above = g0;
  for (int k = 0; k < 30 && ClimbsAtGap(sc, below); ++k) below -= 0.002;
  for (int k = 0; k < 30 && ClimbsAtGap(sc, above); ++k) above += 0.002;
  ASSERT_FALSE(ClimbsAtGap(sc, below));
  ASSERT_FALSE(ClimbsAtGap(sc, above));
  const double lo = Border(sc, g0, below), hi = Border(sc, g0, above);
  const double width = hi - lo;
  ASSERT_GT(width, 0.001);

  UncertaintyModel m;
  m.inputs = {Uniform(Target::kStepGap, lo - 0.4 * width, hi + 0.6 * width, Mode::kAbsolute)};
  const SampleSpace space(sc, m);
  const long n = 120;
  const auto records = Evaluate(space, sc, 11, 0, n, 2);
  long climbed = 0;
  for (const SampleRecord& r : records) {
    climbed += r.climbed ? 1 : 0;
    // Each sample is on the side of the border the bisection found.
    const double gap = r.values[0];
    if (gap < lo - 1e-5 || gap > hi + 1e-5) {
      EXPECT_FALSE(r.climbed) << gap;
    }
    if (gap > lo + 1e-5 && gap < hi - 1e-5) {
      EXPECT_TRUE(r.climbed) << gap;
    }
  }
  const double expected = width / (2.0 * width);
  const auto [wlo, whi] = WilsonInterval(climbed, n);
  EXPECT_LE(wlo, expected);
  EXPECT_GE(whi, expected);
  RecordProperty("gap_window_mm", std::to_string(1e3 * width));
}

}  // namespace
}  // namespace stepsynth::robust
