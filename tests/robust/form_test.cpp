#include "robust/form.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "robust/sampling.hpp"
#include "robust/standard_space.hpp"

namespace stepsynth::robust {
namespace {

/// g(u) = b - a . u: its design point is b a / |a|^2, beta = b / |a| exactly.
LimitState Linear(std::vector<double> a, double b) {
  return [a, b](std::span<const double> u) {
    LimitStateValue v;
    v.ok = true;
    v.g = b;
    for (std::size_t i = 0; i < a.size(); ++i) v.g -= a[i] * u[i];
    for (double ai : a) v.gradient.push_back(-ai);
    return v;
  };
}

TEST(Form, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(FormOptions{}.IsValid(&error)) << error;
}

TEST(Form, InvalidOptionsNameTheOption) {
  FormOptions o;
  o.max_iterations = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_iterations"), std::string::npos) << error;
  o = {};
  o.merit_factor = 0.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("merit_factor"), std::string::npos) << error;
  FormSummary s;
  SolveForm(o, 2, Linear({1, 1}, 1), &s);
  EXPECT_EQ(s.termination, FormTermination::kInvalidOptions);
  EXPECT_NE(s.message.find("merit_factor"), std::string::npos);
}

TEST(Form, LinearLimitStateInNormalInputsIsExact) {
  const std::vector<double> a = {0.6, -1.2, 0.3};
  const double b = 2.1;
  const double norm = std::sqrt(0.36 + 1.44 + 0.09);
  FormSummary s;
  SolveForm({}, 3, Linear(a, b), &s);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  EXPECT_NEAR(s.beta, b / norm, 1e-12);
  EXPECT_NEAR(s.failure_probability, NormalCdf(-b / norm), 1e-14);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.design_point[i], b * a[i] / (norm * norm), 1e-12);
    EXPECT_NEAR(s.alpha[i], a[i] / norm, 1e-12);
  }
  EXPECT_LE(s.iterates.size(), 3u);  // one HL-RF step reaches a plane's nearest point
}

// Physical normal inputs x_i ~ N(mu_i, sd_i) through the standard-space map:
// g = c0 + c . x has beta = (c0 + c . mu) / sqrt(sum c_i^2 sd_i^2).
TEST(Form, LinearLimitStateOfMappedNormalsHasTheClosedFormBeta) {
  std::vector<Distribution> d(2);
  d[0].kind = d[1].kind = Distribution::Kind::kNormal;
  d[0].mean = 0.4, d[0].sd = 0.02, d[0].lower = -INFINITY, d[0].upper = INFINITY;
  d[1].mean = 5.0, d[1].sd = 0.5, d[1].lower = -INFINITY, d[1].upper = INFINITY;
  const double c0 = 1.0, c[2] = {-3.0, 0.02};
  LimitState g = [&](std::span<const double> u) {
    LimitStateValue v;
    v.ok = true;
    v.g = c0;
    for (int i = 0; i < 2; ++i) {
      v.g += c[i] * DrawOfStandard(d[i], u[i]);
      v.gradient.push_back(c[i] * DrawDerivative(d[i], u[i]));
    }
    return v;
  };
  FormSummary s;
  SolveForm({}, 2, g, &s);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  const double beta = (c0 + c[0] * 0.4 + c[1] * 5.0) / std::sqrt(std::pow(c[0] * 0.02, 2) + std::pow(c[1] * 0.5, 2));
  EXPECT_NEAR(s.beta, beta, 1e-10);
}

// A failing origin gives a negative beta and P_f > 1/2.
TEST(Form, FailingOriginGivesNegativeBeta) {
  FormSummary s;
  SolveForm({}, 2, Linear({0.0, 2.0}, -1.0), &s);  // g = -1 - 2 u2: fails at 0, safe for u2 < -1/2
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  EXPECT_NEAR(s.beta, -0.5, 1e-12);
  EXPECT_NEAR(s.failure_probability, NormalCdf(0.5), 1e-14);
  EXPECT_NEAR(s.design_point[1], -0.5, 1e-12);
}

// A curved surface, g = 3 - u1 + 0.1 u2^2: the nearest point is (3, 0) (the
// curvature 0.2 < 1/3 keeps it a minimum of |u|), beta = 3; iHL-RF gets there.
TEST(Form, CurvedSurfaceConvergesToTheNearestPoint) {
  LimitState g = [](std::span<const double> u) {
    LimitStateValue v;
    v.ok = true;
    v.g = 3.0 - u[0] + 0.1 * u[1] * u[1];
    v.gradient = {-1.0, 0.2 * u[1]};
    return v;
  };
  FormSummary s;
  SolveForm({}, 2, g, &s);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  EXPECT_NEAR(s.beta, 3.0, 1e-6);
  EXPECT_NEAR(s.design_point[0], 3.0, 1e-5);
}

// Liu and Der Kiureghian's cubic, g = x1^3 + x2^3 - 18 with x_i ~ N(10, 5):
// the design point is x1 = x2 = 9^(1/3), beta = sqrt(2) (10 - 9^(1/3)) / 5 =
// 2.2401. The line search keeps every accepted step lowering the merit function.
TEST(Form, LineSearchConvergesOnTheCubicLimitState) {
  LimitState g = [](std::span<const double> u) {
    LimitStateValue v;
    v.ok = true;
    const double x1 = 10 + 5 * u[0], x2 = 10 + 5 * u[1];
    v.g = x1 * x1 * x1 + x2 * x2 * x2 - 18.0;
    v.gradient = {15 * x1 * x1, 15 * x2 * x2};
    return v;
  };
  FormOptions o;
  o.max_iterations = 100;
  o.g_tolerance = 1e-6;  // of |g(0)| = 1982: the default 1e-3 stops 0.02 short in u
  FormSummary s;
  SolveForm(o, 2, g, &s);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  const double beta = std::sqrt(2.0) * (10.0 - std::cbrt(9.0)) / 5.0;
  EXPECT_NEAR(s.beta, beta, 1e-5);
  for (std::size_t k = 1; k < s.iterates.size(); ++k) EXPECT_LE(s.iterates[k].step, 1.0);
}

TEST(Form, ZeroGradientAndFailedStartAreReported) {
  FormSummary s;
  SolveForm({}, 2, Linear({0.0, 0.0}, 1.0), &s);
  EXPECT_EQ(s.termination, FormTermination::kZeroGradient);
  SolveForm({}, 1, [](std::span<const double>) { return LimitStateValue{false, 0, {}, "no run"}; }, &s);
  EXPECT_EQ(s.termination, FormTermination::kEvaluationFailed);
  EXPECT_NE(s.message.find("no run"), std::string::npos);
  EXPECT_TRUE(std::isnan(s.failure_probability));  // no index, not P_f = 1/2 or 0
}

}  // namespace
}  // namespace stepsynth::robust
