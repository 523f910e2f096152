// Small ODE systems with known solutions for the integrator tests, and the
// stepping and checks every adaptive integrator's test shares.
#pragma once

#include "core/sim/integrator.hpp"
#include <cmath>
#include <gtest/gtest.h>

namespace stepsynth::testing {

/// y' = -y, y(0) = 1; guards: g0 = y - 0.5 (root at ln 2, decreasing),
/// g1 = t - 0.25 (increasing), g2 = 0.75 - t (decreasing).
class Decay final : public OdeSystem {
 public:
  int Rhs(double, const double* y, double* ydot) override {
    ydot[0] = -y[0];
    ++rhs;
    return 0;
  }
  int Guards(double t, const double* y, double* g) override {
    g[0] = y[0] - 0.5;
    g[1] = t - 0.25;
    g[2] = 0.75 - t;
    return 0;
  }
  long rhs = 0;
};

/// Steps until the integrator reports a root, the stop or a failure (at most
/// 100000 steps).
inline StepStatus StepUntilEvent(Integrator& in, double* t, double* y) {
  StepStatus s = StepStatus::kStepped;
  for (int i = 0; i < 100000 && s == StepStatus::kStepped; ++i) s = in.Step(t, y);
  return s;
}

/// Integrates Decay from y(0) = 1 to t_end (< 0.25: no guard crosses) and
/// checks the end value and the dense output in the middle of the last step
/// against exp(-t) within `tolerance`. Call through ASSERT_NO_FATAL_FAILURE.
inline void ExpectDecayAndDenseOutput(Integrator& in, double t_end, double tolerance) {
  double y = 1.0, t = 0.0;
  in.Restart(0.0, &y, GuardDirections(3, GuardDirection::kBoth), t_end);
  double t_before = t;
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) {
    t_before = t;
    s = in.Step(&t, &y);
  }
  ASSERT_EQ(s, StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, t_end);
  EXPECT_NEAR(y, std::exp(-t_end), tolerance);
  const double tm = 0.5 * (t_before + t);
  double yi = 0.0;
  in.Interpolate(tm, &yi);  // dense output inside the last step
  EXPECT_NEAR(yi, std::exp(-tm), tolerance);
}

}  // namespace stepsynth::testing
