// Small ODE systems with known solutions for the integrator tests.
#pragma once

#include "core/sim/integrator.hpp"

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

}  // namespace stepsynth::testing
