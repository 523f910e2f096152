#include "robust/importance_sampling.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "robust/climb_reliability.hpp"
#include "robust/sampling.hpp"
#include "robust/standard_space.hpp"
#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

using testing::ClimbingExample;

ImportanceSamplingOptions Draws(long n, int threads = 1) {
  ImportanceSamplingOptions o;
  o.samples = n;
  o.threads = threads;
  return o;
}

TEST(ImportanceSampling, TheWeightIsTheStandardNormalOverTheMixture) {
  const std::vector<std::vector<double>> centres{{2.0}};
  for (double u : {-1.0, 0.0, 0.7, 2.0, 3.5}) {
    const double phi = NormalDensity(u);
    const double h = 0.2 * phi + 0.8 * NormalDensity(u - 2.0);
    EXPECT_NEAR(ImportanceWeight(std::vector<double>{u}, centres, 0.2), phi / h, 1e-12 * phi / h) << "u = " << u;
    EXPECT_LE(ImportanceWeight(std::vector<double>{u}, centres, 0.2), 1.0 / 0.2 + 1e-12);
  }
  EXPECT_EQ(ImportanceWeight(std::vector<double>{1.0}, {}, 0.2), 1.0);
}

TEST(ImportanceSampling, WithoutACentreItIsPlainMonteCarlo) {
  const ImportanceSamplingEstimate e =
      EstimateByImportanceSampling(1, {}, Draws(4000), [](std::span<const double> u, long) { return u[0] > 1.0; });
  EXPECT_EQ(e.samples, 4000);
  EXPECT_DOUBLE_EQ(e.probability, static_cast<double>(e.failing_draws) / 4000.0);
  EXPECT_NEAR(e.probability, NormalCdf(-1.0), 4.0 * e.standard_error);
}

// A failure probability of 2.3e-4 (beta 3.5): 2000 plain draws see about
// half a failure; about the design point the estimate is within a few per cent.
TEST(ImportanceSampling, OnALinearLimitStateItFindsWhatPlainSamplingCannotSee) {
  const double beta = 3.5;
  const double s = 1.0 / std::numbers::sqrt2;
  auto fails = [&](std::span<const double> u, long) { return beta - s * (u[0] + u[1]) < 0.0; };
  const double exact = NormalCdf(-beta);
  const ImportanceSamplingEstimate is = EstimateByImportanceSampling(2, {{beta * s, beta * s}}, Draws(2000), fails);
  EXPECT_NEAR(is.probability, exact, 3.0 * is.standard_error);
  EXPECT_NEAR(is.probability, exact, 0.1 * exact);
  EXPECT_GT(is.failing_draws, 500);  // about 40 % of the mixture's draws fail
  const ImportanceSamplingEstimate mc = EstimateByImportanceSampling(2, {}, Draws(2000), fails);
  EXPECT_LE(mc.failing_draws, 3);
}

// Two design points on opposite sides (a band that fails when too short and
// too long): each mixture component covers one, and the defensive share keeps
// the weights of the other's draws bounded.
TEST(ImportanceSampling, TwoOppositeFailureModesAreBothCounted) {
  auto fails = [](std::span<const double> u, long) { return std::abs(u[0]) > 2.5; };
  const double exact = 2.0 * NormalCdf(-2.5);
  const ImportanceSamplingEstimate both =
      EstimateByImportanceSampling(2, {{2.5, 0.0}, {-2.5, 0.0}}, Draws(2000), fails);
  EXPECT_NEAR(both.probability, exact, 3.0 * both.standard_error);
  EXPECT_NEAR(both.probability, exact, 0.1 * exact);
  // With one centre only the other mode rests on the plain draws: still
  // unbiased, with a wider interval.
  const ImportanceSamplingEstimate one = EstimateByImportanceSampling(2, {{2.5, 0.0}}, Draws(2000), fails);
  EXPECT_NEAR(one.probability, exact, 3.0 * one.standard_error);
  EXPECT_GT(one.standard_error, both.standard_error);
}

TEST(ImportanceSampling, TheSameDrawsOnAnyNumberOfThreads) {
  auto fails = [](std::span<const double> u, long) { return u[0] + 0.3 * u[1] * u[1] > 2.0; };
  const ImportanceSamplingEstimate one = EstimateByImportanceSampling(2, {{2.0, 0.0}}, Draws(500, 1), fails);
  const ImportanceSamplingEstimate two = EstimateByImportanceSampling(2, {{2.0, 0.0}}, Draws(500, 2), fails);
  EXPECT_EQ(one.probability, two.probability);
  EXPECT_EQ(one.failing_draws, two.failing_draws);
}

TEST(ImportanceSampling, InvalidOptionsNameTheField) {
  auto never = [](std::span<const double>, long) { return false; };
  ImportanceSamplingOptions o = Draws(0);
  try {
    EstimateByImportanceSampling(1, {}, o, never);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
  }
  o = Draws(10);
  o.defensive_share = 0.0;
  try {
    EstimateByImportanceSampling(1, {}, o, never);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("defensive_share"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EstimateByImportanceSampling(2, {{1.0}}, Draws(10), never), std::invalid_argument);
}

// On a real run with a known answer: climbing.toml with the start gap alone,
// uniform -10 to +4 mm, fails below one border (bisected with whole runs, as
// the reliability test does); the estimate about FORM's design point holds
// the exact fraction within its interval.
TEST(ImportanceSampling, OnTheStartGapAloneItHoldsTheBisectedFraction) {
  const Scenario s = ClimbingExample();
  constexpr double kLow = -0.010, kHigh = 0.004;
  UncertaintyModel m;
  m.inputs = {testing::Uniform(Target::kStepGap, kLow, kHigh)};
  const SampleSpace space(s, m);
  auto clear = [&](double gap) {
    Scenario t = s;
    t.step.gap_m = gap;
    t.simulation.sample_rate_hz = 0.0;
    const Result r = Simulate(t);
    return ClearClimbCounting().Counts(r.Climbed(), r.margins);
  };
  double lo = s.step.gap_m + kLow, hi = s.step.gap_m;
  ASSERT_FALSE(clear(lo));
  ASSERT_TRUE(clear(hi));
  while (hi - lo > 1e-7) (clear(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  const double exact = (0.5 * (lo + hi) - (s.step.gap_m + kLow)) / (kHigh - kLow);

  const ClimbReliability form = AnalyseClimbReliability(s, space);
  ASSERT_TRUE(form.form.converged()) << form.form.message;
  const ImportanceSamplingEstimate e =
      EstimateFailureByImportanceSampling(s, space, ClearClimbCounting(), form, Draws(300, 2));
  ASSERT_EQ(e.centres.size(), 1u);
  EXPECT_EQ(e.samples, 300);
  EXPECT_EQ(e.invalid, 0);
  EXPECT_NEAR(e.probability, exact, 3.0 * e.standard_error + 1e-3) << "exact " << exact;
  EXPECT_GT(e.failing_draws, 60);  // the mixture puts draws on both sides of the border
}

}  // namespace
}  // namespace stepsynth::robust
