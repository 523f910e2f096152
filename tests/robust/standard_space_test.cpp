#include "robust/standard_space.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "robust/sampling.hpp"

namespace stepsynth::robust {
namespace {

Distribution Uniform(double lo, double hi) {
  Distribution d;
  d.kind = Distribution::Kind::kUniform;
  d.lower = lo;
  d.upper = hi;
  return d;
}

Distribution Normal(double mean, double sd, double lo = -INFINITY, double hi = INFINITY) {
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.mean = mean;
  d.sd = sd;
  d.lower = lo;
  d.upper = hi;
  return d;
}

// The map is the sampler's inverse CDF composed with Phi: a standard normal u
// gives the draw the sampler gives for the uniform Phi(u).
TEST(StandardSpace, UniformIsTheInverseCdfOfPhi) {
  const Distribution d = Uniform(-0.01, 0.03);
  EXPECT_NEAR(DrawOfStandard(d, 0.0), 0.01, 1e-15);  // u = 0: the median
  EXPECT_NEAR(DrawOfStandard(d, NormalQuantile(0.25)), -0.01 + 0.25 * 0.04, 1e-14);
  for (double u : {-4.0, -1.3, -0.2, 0.7, 2.5, 6.0}) {
    EXPECT_NEAR(DrawOfStandard(d, u), d.FromUniform(NormalCdf(u)), 1e-14) << u;
    EXPECT_NEAR(StandardOfDraw(d, DrawOfStandard(d, u)), u, 1e-8 * std::max(1.0, std::fabs(u))) << u;
  }
  // Far tails stay inside the support and reach its bounds.
  EXPECT_DOUBLE_EQ(DrawOfStandard(d, 40.0), 0.03);
  EXPECT_DOUBLE_EQ(DrawOfStandard(d, -40.0), -0.01);
}

TEST(StandardSpace, NormalIsAffineAndTruncatedNormalStaysInside) {
  const Distribution n = Normal(0.2, 0.05);
  EXPECT_DOUBLE_EQ(DrawOfStandard(n, 1.5), 0.2 + 0.05 * 1.5);
  EXPECT_DOUBLE_EQ(DrawDerivative(n, -3.0), 0.05);
  const Distribution t = Normal(0.0, 1.0, -3.0, 3.0);  // the default trigger.noise
  EXPECT_NEAR(DrawOfStandard(t, 0.0), 0.0, 1e-12);       // symmetric truncation: the median is the mean
  for (double u : {-9.0, -2.0, -0.5, 0.3, 1.7, 9.0}) {
    const double x = DrawOfStandard(t, u);
    EXPECT_GE(x, -3.0);
    EXPECT_LE(x, 3.0);
    EXPECT_NEAR(x, t.FromUniform(NormalCdf(u)), 1e-9) << u;
  }
  for (double u : {-2.0, -0.5, 0.3, 1.7}) EXPECT_NEAR(StandardOfDraw(t, DrawOfStandard(t, u)), u, 1e-8) << u;
  // An asymmetric truncation moves the median off the mean, towards the wider side.
  const Distribution a = Normal(0.0, 0.005, -0.002, 0.010);
  EXPECT_GT(DrawOfStandard(a, 0.0), 0.0);
}

// d(draw)/du against central differences of the map itself.
TEST(StandardSpace, DerivativeMatchesCentralDifferences) {
  for (const Distribution& d : {Uniform(0.7, 1.0), Normal(0.0, 1.0, -3.0, 3.0), Normal(1.0, 0.2, 0.5, 2.0)}) {
    for (double u : {-2.5, -0.8, 0.0, 0.4, 1.9}) {
      const double h = 1e-6;
      const double fd = (DrawOfStandard(d, u + h) - DrawOfStandard(d, u - h)) / (2 * h);
      EXPECT_NEAR(DrawDerivative(d, u), fd, 1e-6 * std::max(1.0, std::fabs(fd))) << u;
      EXPECT_GT(DrawDerivative(d, u), 0.0);
    }
  }
}

TEST(StandardSpace, DiscreteHasNoMap) {
  Distribution d;
  d.kind = Distribution::Kind::kDiscrete;
  d.values = {0, 1};
  EXPECT_FALSE(HasStandardMap(d));
  EXPECT_THROW(DrawOfStandard(d, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::robust
