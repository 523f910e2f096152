#include "robust/sampling.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace stepsynth::robust {
namespace {

TEST(UniformDraw, PureFunctionOfItsCounters) {
  EXPECT_EQ(UniformDraw(1, 7, ParameterId("step.gap")), UniformDraw(1, 7, ParameterId("step.gap")));
  EXPECT_NE(UniformDraw(1, 7, ParameterId("step.gap")), UniformDraw(2, 7, ParameterId("step.gap")));
  EXPECT_NE(UniformDraw(1, 7, ParameterId("step.gap")), UniformDraw(1, 8, ParameterId("step.gap")));
  EXPECT_NE(UniformDraw(1, 7, ParameterId("step.gap")), UniformDraw(1, 7, ParameterId("step.height")));
}

TEST(UniformDraw, OpenUnitIntervalAndUniformMoments) {
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  int low_decile = 0;
  for (int i = 0; i < n; ++i) {
    const double u = UniformDraw(42, static_cast<std::uint64_t>(i), 99);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u, sum2 += u * u;
    low_decile += u < 0.1 ? 1 : 0;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);              // sd of the mean: 0.002
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12.0, 0.01);
  EXPECT_NEAR(low_decile / double(n), 0.1, 0.01);
}

TEST(NormalQuantile, InvertsTheCdf) {
  for (double z : {-6.0, -3.0, -1.0, -0.1, 0.0, 0.5, 1.96, 4.0}) {
    EXPECT_NEAR(NormalQuantile(NormalCdf(z)), z, 1e-9 * std::max(1.0, std::fabs(z)));
  }
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
}

}  // namespace
}  // namespace stepsynth::robust
