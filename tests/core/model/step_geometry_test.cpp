// Signed distances of a wheel circle to the step block and the clearance.
#include "core/model/step_geometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

const StepGeometry kStep{1.0, 0.05, 0.04};  // riser at x = 1 m, 50 mm high, 40 mm wheels

TEST(StepGeometry, GapToStepInEachRegion) {
  EXPECT_NEAR(kStep.GapToStep(1.2, 0.09), 0.0, 1e-15);   // resting on the top face
  EXPECT_NEAR(kStep.GapToStep(0.9, 0.02), 0.06, 1e-15);  // facing the riser: 0.1 - r
  EXPECT_NEAR(kStep.GapToStep(0.97, 0.09), std::hypot(0.03, 0.04) - 0.04, 1e-15);  // the corner
  EXPECT_LT(kStep.GapToStep(0.98, 0.02), 0.0);           // inside the riser
  EXPECT_FALSE(StepGeometry{}.HasStep());
}

TEST(StepGeometry, ClearanceIsContinuousAtTheCornerHeight) {
  for (double x : {0.8, 0.9, 0.96}) {
    EXPECT_NEAR(kStep.Clearance(x, 0.05 - 1e-12), kStep.Clearance(x, 0.05 + 1e-12), 1e-9) << x;
  }
  // Below the top a lower wheel scores lower.
  EXPECT_LT(kStep.Clearance(0.9, 0.02), kStep.Clearance(0.9, 0.04));
}

TEST(StepGeometry, RatesAreTheTimeDerivatives) {
  const double h = 1e-7, vx = 0.3, vz = -0.2;
  for (auto [x, z] : {std::pair{0.9, 0.02}, std::pair{0.97, 0.09}, std::pair{1.2, 0.1}}) {
    const double fd_gap = (kStep.GapToStep(x + h * vx, z + h * vz) - kStep.GapToStep(x - h * vx, z - h * vz)) / (2 * h);
    EXPECT_NEAR(kStep.GapToStepRate(x, z, vx, vz), fd_gap, 1e-6) << x << " " << z;
    const double fd_cl = (kStep.Clearance(x + h * vx, z + h * vz) - kStep.Clearance(x - h * vx, z - h * vz)) / (2 * h);
    EXPECT_NEAR(kStep.ClearanceRate(x, z, vx, vz), fd_cl, 1e-6) << x << " " << z;
  }
}

}  // namespace
}  // namespace stepsynth
