#include "robust/robust_margin.hpp"

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "robust/evaluation.hpp"
#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

RobustMarginOptions Options(double p, int threads) {
  RobustMarginOptions o;
  o.success_probability = p;
  o.threads = threads;
  return o;
}

using testing::ClimbingExample;
using testing::Uniform;

TEST(RobustClimbMargin, CountsOnlyTheClimbsThatReachTheSampleClimbMargin) {
  const Scenario sc = ClimbingExample();
  UncertaintyModel m;
  m.inputs = {Uniform(Target::kStepGap, -0.020, 0.020)};  // climbs with margins on both sides of 2 mm
  const RobustSampleSet set(SampleSpace(sc, m), 32, 7);
  EvaluationOptions o;
  o.seed = 7, o.end = 32, o.threads = 1;
  const auto records = EvaluateSamples(set.space(), sc, o).records;
  RobustMarginOptions clear = Options(0.9, 1);
  clear.counting.min_climb_margin_m = 0.002;
  long climbed = 0, clean = 0;
  for (const SampleRecord& r : records) climbed += r.climbed, clean += r.climbed && r.margins.climb_margin_m >= 0.002;
  ASSERT_LT(clean, climbed) << "this test needs climbs below 2 mm among the samples";
  ASSERT_GT(clean, 0);
  EXPECT_EQ(RobustClimbMargin(sc, set, Options(0.9, 1)).climbed, climbed);
  const RobustMargin strict = RobustClimbMargin(sc, set, clear);
  EXPECT_EQ(strict.climbed, clean);
  EXPECT_DOUBLE_EQ(strict.probability, clean / 32.0);
}

TEST(RobustClimbMargin, AgreesWithTheSampledRunAndOrdersTheSurrogates) {
  const Scenario sc = ClimbingExample();
  UncertaintyModel m;
  // +/- 20 mm: with the corner as a contact the example climbs from -12 to +14 mm.
  m.inputs = {Uniform(Target::kStepGap, -0.020, 0.020)};
  const RobustSampleSet set(SampleSpace(sc, m), 16, 7);
  const RobustMargin rm = RobustClimbMargin(sc, set, Options(0.9, 2));
  EvaluationOptions o;
  o.seed = 7, o.end = 16, o.threads = 1;
  const auto records = EvaluateSamples(set.space(), sc, o).records;
  long climbed = 0;
  double lowest = 1e9;
  for (const SampleRecord& r : records) climbed += r.climbed, lowest = std::min(lowest, SampleScore(r));
  EXPECT_EQ(rm.climbed, climbed);
  EXPECT_EQ(rm.samples, 16);
  EXPECT_DOUBLE_EQ(rm.probability, climbed / 16.0);
  // The soft minimum lies below the mean and above the minimum minus tau log n.
  EXPECT_GE(rm.soft_min_score_m, lowest);
  EXPECT_GE(rm.quantile_score_m, lowest);
  // Some samples fail at +/- 20 mm, so the 10 % quantile is a failure's score.
  ASSERT_LT(climbed, 16);
  EXPECT_LT(rm.quantile_score_m, 0.0);
}

TEST(RobustClimbMargin, CommonRandomNumbersMakeItDeterministicAndSmallScatterNearNominal) {
  const Scenario sc = ClimbingExample();
  UncertaintyModel m;
  m.inputs = {Uniform(Target::kStepGap, -0.0001, 0.0001)};
  const RobustSampleSet set(SampleSpace(sc, m), 6, 1);
  const RobustMargin a = RobustClimbMargin(sc, set, Options(0.95, 1));
  const RobustMargin b = RobustClimbMargin(sc, set, Options(0.95, 2));
  EXPECT_EQ(a.quantile_score_m, b.quantile_score_m);
  EXPECT_EQ(a.soft_min_score_m, b.soft_min_score_m);
  Scenario nominal = sc;
  nominal.simulation.sample_rate_hz = 0;
  const Result r = Simulate(nominal);
  ASSERT_TRUE(r.Climbed());
  EXPECT_EQ(a.probability, 1.0);
  // Every sample climbs, so the score is c + margin (c = 1 mm) near the nominal margin.
  ASSERT_GE(r.margins.climb_margin_m, 0.0);
  EXPECT_NEAR(a.quantile_score_m, 0.001 + r.margins.climb_margin_m, 1e-3);
  // A design change is seen through the same draws: a lower slider changes the margin.
  Scenario lower = sc;
  lower.slider.height_m -= 0.005;
  EXPECT_NE(RobustClimbMargin(lower, set, Options(0.95, 1)).quantile_score_m, a.quantile_score_m);
  EXPECT_THROW(RobustClimbMargin(sc, set, Options(1.0, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::robust
