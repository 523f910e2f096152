#include "robust/statistics.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth::robust {
namespace {

// Newcombe (1998), "Two-sided confidence intervals for the single proportion",
// Statistics in Medicine 17:857, Table I, method 3 (Wilson score, no
// continuity correction), to the 4 decimals printed there.
TEST(WilsonInterval, MatchesNewcombeTable) {
  struct Case { long x, n; double lo, hi; };
  for (const Case c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605},
                       Case{0, 20, 0.0, 0.1611}, Case{1, 29, 0.0061, 0.1718}}) {
    const auto [lo, hi] = WilsonInterval(c.x, c.n);
    EXPECT_NEAR(lo, c.lo, 5e-5) << c.x << "/" << c.n;
    EXPECT_NEAR(hi, c.hi, 5e-5) << c.x << "/" << c.n;
  }
}

TEST(WilsonInterval, EdgesAndSymmetry) {
  const auto [lo, hi] = WilsonInterval(10, 10);
  EXPECT_EQ(hi, 1.0);
  EXPECT_NEAR(lo, 1.0 - WilsonInterval(0, 10).second, 1e-15);
  const auto [a, b] = WilsonInterval(50, 100);
  EXPECT_NEAR(a + b, 1.0, 1e-15);
  EXPECT_NEAR(a, 0.4038, 5e-5);
  EXPECT_EQ(WilsonInterval(0, 0), std::make_pair(0.0, 1.0));
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);
}

TEST(SortedQuantile, InterpolatesLikeRType7) {
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_EQ(SortedQuantile(v, 0.0), 1.0);
  EXPECT_EQ(SortedQuantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.25), 1.75);
  EXPECT_TRUE(std::isnan(SortedQuantile(std::vector<double>{}, 0.5)));
}

TEST(Spearman, RanksTiesAndMonotoneMaps) {
  const std::vector<double> ranks = AverageRanks(std::vector<double>{3.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(ranks, (std::vector<double>{3.5, 1.0, 3.5, 2.0}));
  const std::vector<double> x = {0.1, 0.5, 0.2, 0.9, 0.3};
  std::vector<double> y, z;
  for (double v : x) y.push_back(std::exp(5 * v)), z.push_back(-v * v * v);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation(x, y), 1.0);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation(x, z), -1.0);
  EXPECT_EQ(SpearmanCorrelation(x, std::vector<double>(5, 2.0)), 0.0);
}

TEST(IncompleteBeta, KnownClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, x), x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(3, 1, x), x * x * x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(2, 2, x), x * x * (3 - 2 * x), 1e-14);
  }
}

TEST(HarrellDavis, SymmetricSampleMedianAndContinuity) {
  const std::vector<double> v = {-2, -1, 0, 1, 2};
  EXPECT_NEAR(HarrellDavisQuantile(v, 0.5), 0.0, 1e-14);
  // Every sample value carries weight: moving the largest one moves the 5 % quantile.
  std::vector<double> w = v;
  w.back() = 3.0;
  const double q = HarrellDavisQuantile(v, 0.05), qw = HarrellDavisQuantile(w, 0.05);
  EXPECT_GT(qw, q);
  EXPECT_LT(qw - q, 1e-3);
  EXPECT_LT(q, -1.5);
}

}  // namespace
}  // namespace stepsynth::robust
