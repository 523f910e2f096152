// The variational equation over one segment from Jacobians at its step points
// only (core/sensitivity/variational_segment.hpp): against closed forms, its
// order in the step, and its refusals.
#include "core/sensitivity/variational_segment.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

/// s(t) = 2 + sin(2t) solves s' = a(t) s + b(t) with a = cos t and
/// b = 2 cos 2t - cos t (2 + sin 2t), in row 0 of the one column; row 1 is
/// s1' = s0 (A(1, 0) = 1), so s1(t) = s1(0) + 2t + (1 - cos 2t) / 2.
std::vector<JacobianPoint> Points(const std::vector<double>& times) {
  std::vector<JacobianPoint> p(times.size());
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double t = times[j];
    p[j].t = t;
    p[j].a(0, 0) = std::cos(t);
    p[j].a(1, 0) = 1.0;
    p[j].b = SensitivityMatrix::Zero(kStateSize, 1);
    p[j].b(0, 0) = 2 * std::cos(2 * t) - std::cos(t) * (2 + std::sin(2 * t));
  }
  return p;
}

double S0(double t) { return 2 + std::sin(2 * t); }
double S1(double t) { return 2 * t + (1 - std::cos(2 * t)) / 2; }

/// Steps of growing length over [0, 1.5]: n of them, the last 3 times the
/// first (a fixed grading, so that doubling n halves every step).
std::vector<double> GrowingSteps(int n) {
  const double ratio = std::pow(3.0, 1.0 / n);
  std::vector<double> t = {0.0};
  double h = 1.0, total = 0.0;
  for (int i = 0; i < n; ++i) total += h, h *= ratio;
  h = 1.5 / total;
  for (int i = 0; i < n; ++i) t.push_back(t.back() + h), h *= ratio;
  return t;
}

/// The worst error over the steps with the Jacobians at every `stride`-th step time.
double WorstError(int steps, int interpolation_points, int stride = 1,
                  SegmentScheme scheme = SegmentScheme::kDormandPrince) {
  const std::vector<double> times = GrowingSteps(steps);
  std::vector<double> at;
  for (std::size_t j = 0; j < times.size(); ++j)
    if (j % stride == 0 || j + 1 == times.size()) at.push_back(times[j]);
  const std::vector<JacobianPoint> p = Points(at);
  SensitivityMatrix s = SensitivityMatrix::Zero(kStateSize, 1);
  s(0, 0) = S0(0.0);
  std::vector<SensitivityMatrix> s_at;
  IntegrateVariationalSegment(p, times, interpolation_points, s, s_at, scheme);
  EXPECT_EQ(s_at.size(), times.size());
  double worst = 0.0;
  for (std::size_t j = 0; j < times.size(); ++j) {
    worst = std::max(worst, std::abs(s_at[j](0, 0) - S0(times[j])));
    worst = std::max(worst, std::abs(s_at[j](1, 0) - S1(times[j])));
    for (int r = 2; r < kStateSize; ++r) EXPECT_EQ(s_at[j](r, 0), 0.0);
  }
  EXPECT_EQ(s(0, 0), s_at.back()(0, 0));
  return worst;
}

TEST(VariationalSegment, CubicInterpolationOfTheJacobiansFollowsTheClosedFormToFourthOrder) {
  const double coarse = WorstError(20, 4), fine = WorstError(40, 4);
  EXPECT_LT(coarse, 1e-4);  // measured 3.4e-5 and 2.0e-6
  // Halving the steps divides the error by about 2^4 (measured 16.7).
  EXPECT_GT(coarse / fine, 11.0) << coarse << " " << fine;
  std::printf("cubic: %.3g at 20 steps, %.3g at 40\n", coarse, fine);
  EXPECT_LT(fine, 5e-6);
}

TEST(VariationalSegment, MorePointsAreMoreAccurateAndTwoAreSecondOrder) {
  const double linear = WorstError(40, 2), cubic = WorstError(40, 4), quintic = WorstError(40, 6);
  const double linear_fine = WorstError(80, 2);
  std::printf("linear %.3g (80 steps %.3g), cubic %.3g, quintic %.3g at 40 steps\n", linear, linear_fine, cubic, quintic);
  EXPECT_GT(linear / linear_fine, 3.0);  // second order: ~4
  EXPECT_LT(cubic, linear / 100);
  EXPECT_LT(quintic, cubic);
}

TEST(VariationalSegment, JacobiansAtEveryOtherStepWithSixPointsBeatCubicAtEveryStep) {
  // The interpolant's error is O(H^P) in the Jacobians' spacing H: six points
  // 2h apart against four h apart, 64 / 16 ... measured below.
  const double cubic = WorstError(40, 4), sextic_2 = WorstError(40, 6, 2), cubic_2 = WorstError(40, 4, 2);
  std::printf("every step, 4 points %.3g; every other step, 4 points %.3g, 6 points %.3g\n", cubic, cubic_2, sextic_2);
  EXPECT_GT(cubic_2, 8 * cubic);  // fourth order in H: ~16
  EXPECT_LT(sextic_2, cubic);
}

TEST(VariationalSegment, AConstantJacobianIsIntegratedToTheMethodsOwnOrder) {
  // s'' = -w^2 s as s0' = s1, s1' = -w^2 s0 over 30 steps: interpolation is
  // exact, the error is Dormand-Prince's fifth order alone.
  const double w = 3.0;
  std::vector<JacobianPoint> p(31);
  for (int j = 0; j <= 30; ++j) {
    p[j].t = 0.05 * j;
    p[j].a(0, 1) = 1.0;
    p[j].a(1, 0) = -w * w;
    p[j].b = SensitivityMatrix::Zero(kStateSize, 2);
  }
  SensitivityMatrix s = SensitivityMatrix::Zero(kStateSize, 2);
  s(0, 0) = 1.0;  // column 0: cos, column 1: sin / w
  s(1, 1) = 1.0;
  std::vector<SensitivityMatrix> s_at;
  std::vector<double> times;
  for (const JacobianPoint& q : p) times.push_back(q.t);
  IntegrateVariationalSegment(p, times, 4, s, s_at);
  const double T = 1.5;
  EXPECT_NEAR(s(0, 0), std::cos(w * T), 1e-7);
  EXPECT_NEAR(s(1, 0), -w * std::sin(w * T), 1e-6);
  EXPECT_NEAR(s(0, 1), std::sin(w * T) / w, 1e-7);
  EXPECT_NEAR(s(1, 1), std::cos(w * T), 1e-7);
}

TEST(VariationalSegment, TheClassicRungeKuttaOnTheCubicInterpolantIsFourthOrderToo) {
  // Its stages lie at the step's ends and midpoint: one interpolation per
  // step. Fourth order as the cubic interpolant is, so the error stays near
  // Dormand-Prince's on the same interpolant.
  const SegmentScheme rk4 = SegmentScheme::kRungeKutta4;
  const double coarse = WorstError(20, 4, 1, rk4), fine = WorstError(40, 4, 1, rk4);
  const double dp_fine = WorstError(40, 4);
  std::printf("rk4, cubic: %.3g at 20 steps, %.3g at 40 (Dormand-Prince %.3g)\n", coarse, fine, dp_fine);
  EXPECT_GT(coarse / fine, 11.0) << coarse << " " << fine;
  EXPECT_LT(fine, 3 * dp_fine);
}

TEST(VariationalSegment, AConstantJacobianIsIntegratedToTheClassicRungeKuttasOwnOrder) {
  // s'' = -w^2 s: exact interpolation, RK4's error alone, fourth order in h.
  const double w = 3.0, T = 1.5;
  const auto error = [w, T](int steps) {
    std::vector<JacobianPoint> p(steps + 1);
    std::vector<double> times;
    for (int j = 0; j <= steps; ++j) {
      p[j].t = T * j / steps;
      p[j].a(0, 1) = 1.0;
      p[j].a(1, 0) = -w * w;
      p[j].b = SensitivityMatrix::Zero(kStateSize, 1);
      times.push_back(p[j].t);
    }
    SensitivityMatrix s = SensitivityMatrix::Zero(kStateSize, 1);
    s(0, 0) = 1.0;
    std::vector<SensitivityMatrix> s_at;
    IntegrateVariationalSegment(p, times, 4, s, s_at, SegmentScheme::kRungeKutta4);
    return std::abs(s(0, 0) - std::cos(w * T));
  };
  const double coarse = error(30), fine = error(60);
  std::printf("rk4, constant Jacobian: %.3g at 30 steps, %.3g at 60\n", coarse, fine);
  EXPECT_NEAR(coarse / fine, 16.0, 3.0);
  EXPECT_LT(coarse, 1e-4);
}

TEST(VariationalSegment, ATinyStepBesideLongOnesDoesNotAmplifyTheJacobiansNoise) {
  // A first step of 1e-9 s (a restart's), then steps of 0.05 s; the
  // Jacobians carry a relative noise of 1e-7 (forward differences): the
  // interpolant skips the close point instead of differencing across it.
  std::vector<double> times = {0.0, 1e-9};
  for (int j = 1; j <= 30; ++j) times.push_back(1e-9 + 0.05 * j);
  std::vector<JacobianPoint> p = Points(times);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double noise = 1e-7 * ((j % 2) ? 1.0 : -1.0);
    p[j].a(0, 0) *= 1 + noise;
    p[j].b(0, 0) *= 1 + noise;
  }
  SensitivityMatrix s = SensitivityMatrix::Zero(kStateSize, 1);
  s(0, 0) = S0(0.0);
  std::vector<SensitivityMatrix> s_at;
  IntegrateVariationalSegment(p, times, 4, s, s_at);
  EXPECT_NEAR(s(0, 0), S0(p.back().t), 1e-5);
}

/// A rigid-model-like segment: the positions' rows are dq/dt = q' (A(i, 4 + i)
/// alone in rows 0..3), the columns of x and z are 0 (a run on flat contacts:
/// core/sensitivity/rhs_structure.hpp), the rest smooth in t; 15 columns.
std::vector<JacobianPoint> RigidLikePoints(const std::vector<double>& times, bool structured) {
  std::vector<JacobianPoint> p(times.size());
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double t = times[j];
    p[j].t = t;
    for (int r = 0; r < 4; ++r) p[j].a(r, 4 + r) = 1.0 + 1e-9 * std::sin(t + r);
    for (int r = 4; r < kStateSize; ++r)
      for (int c = 2; c < 8; ++c) p[j].a(r, c) = std::cos(0.7 * r + 1.3 * c + t) / (1 + r + c);
    p[j].b.resize(kStateSize, 15);
    for (int r = 0; r < kStateSize; ++r)
      for (int k = 0; k < 15; ++k) p[j].b(r, k) = r < 4 ? 0.0 : std::sin(0.3 * r + 0.9 * k + 2 * t);
    // A value far below every product's rounding breaks both shapes: the
    // general product then runs over the same numbers.
    if (!structured && j == 1) p[j].a(0, 0) = p[j].a(1, 1) = p[j].b(0, 3) = 1e-300;
  }
  return p;
}

TEST(VariationalSegment, TheProductsShapeSkipsExactZerosOnlyTheSameSBitForBit) {
  // The integration skips the positions' rows' zeros (in A and B) and the
  // columns of x and z where every point has them 0; against the general product on the
  // same numbers (the structure broken by a 1e-300 entry) S is the same to
  // the bit, with either scheme.
  const std::vector<double> times = GrowingSteps(25);
  for (SegmentScheme scheme : {SegmentScheme::kDormandPrince, SegmentScheme::kRungeKutta4}) {
    SensitivityMatrix s0(kStateSize, 15);
    for (int r = 0; r < kStateSize; ++r)
      for (int k = 0; k < 15; ++k) s0(r, k) = std::cos(r + 0.5 * k);
    SensitivityMatrix fast = s0, general = s0;
    std::vector<SensitivityMatrix> fast_at, general_at;
    IntegrateVariationalSegment(RigidLikePoints(times, true), times, 4, fast, fast_at, scheme);
    IntegrateVariationalSegment(RigidLikePoints(times, false), times, 4, general, general_at, scheme);
    ASSERT_EQ(fast_at.size(), general_at.size());
    for (std::size_t j = 0; j < fast_at.size(); ++j)
      for (int r = 0; r < kStateSize; ++r)
        for (int k = 0; k < 15; ++k) ASSERT_EQ(fast_at[j](r, k), general_at[j](r, k)) << j << " " << r << " " << k;
    EXPECT_TRUE((fast.array() != s0.array()).any());  // S moved
    // The columns of x and z do matter where they are not 0: the broken
    // shape with a real entry there gives another S.
    std::vector<JacobianPoint> other = RigidLikePoints(times, true);
    for (JacobianPoint& p : other) p.a(5, 0) = 0.5;
    SensitivityMatrix moved = s0;
    IntegrateVariationalSegment(other, times, 4, moved, general_at, scheme);
    EXPECT_GT((moved - fast).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(VariationalSegment, RefusesTooFewInterpolationPointsStepsOutOfOrderAndMissingEnds) {
  std::vector<JacobianPoint> p = Points({0.0, 0.1, 0.2});
  std::vector<double> times = {0.0, 0.05, 0.1, 0.2};
  SensitivityMatrix s = SensitivityMatrix::Zero(kStateSize, 1);
  std::vector<SensitivityMatrix> s_at;
  try {
    IntegrateVariationalSegment(p, times, 1, s, s_at);
    FAIL() << "1 interpolation point accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("interpolation_points must be in [2, 8]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(IntegrateVariationalSegment(p, times, 9, s, s_at), std::invalid_argument);
  EXPECT_NO_THROW(IntegrateVariationalSegment(p, times, 4, s, s_at));
  // A Jacobian point between two step times, the last end missing, times out of order.
  p[1].t = 0.07;
  EXPECT_THROW(IntegrateVariationalSegment(p, times, 4, s, s_at), std::invalid_argument);
  p[1].t = 0.1;
  EXPECT_THROW(IntegrateVariationalSegment({p[0], p[1]}, times, 4, s, s_at), std::invalid_argument);
  std::swap(times[1], times[2]);
  EXPECT_THROW(IntegrateVariationalSegment(p, times, 4, s, s_at), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
