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

// A wheel touching the corner at angle psi from the vertical above it:
// centre at (riser - r sin psi, height + r cos psi).
double TouchAt(double psi, double vx, double vz) {
  const double r = kStep.wheel_radius_m;
  return kStep.TouchMargin(1.0 - r * std::sin(psi), 0.05 + r * std::cos(psi), vx, vz);
}

TEST(StepGeometry, TouchMarginIsZeroForAGrazeThatPassesOverTheCorner) {
  // Moving along the tangent at the touch point (forward and up over the
  // corner), the corner lies exactly one radius below the line of motion.
  for (double psi : {0.2, 0.7, 1.2}) EXPECT_NEAR(TouchAt(psi, std::cos(psi), std::sin(psi)), 0.0, 1e-15) << psi;
}

TEST(StepGeometry, TouchMarginOfAHorizontalHitIsTheMissingHeight) {
  // Horizontal motion: the centre must rise by r - (z - height) to pass.
  for (double psi : {0.3, 0.9, 1.4}) {
    const double r = kStep.wheel_radius_m;
    EXPECT_NEAR(TouchAt(psi, 0.5, 0.0), r * std::cos(psi) - r, 1e-15) << psi;
  }
  // A head-on hit along the normal scores no better than a horizontal one
  // (the missing height still counts), and one heading up along the
  // tangent scores better than both.
  EXPECT_LE(TouchAt(0.8, std::sin(0.8), -std::cos(0.8)), TouchAt(0.8, 1.0, 0.0));
  EXPECT_LT(TouchAt(0.8, 1.0, 0.0), TouchAt(0.8, std::cos(0.8) + 1.0, std::sin(0.8)));
}

TEST(StepGeometry, TouchMarginMeetsATopLandingAndTheFaceContinuously) {
  // Falling straight down onto the corner with the centre almost over it:
  // nearly a landing on the top, whose clearance is 0.
  EXPECT_NEAR(TouchAt(1e-9, 0.0, -1.0), 0.0, 1e-12);
  // At the corner's height the corner and the face formulas are one function
  // of the state: a face touch a hair below scores like a corner touch a hair above.
  const double r = kStep.wheel_radius_m;
  for (auto [vx, vz] : {std::pair{0.5, 0.0}, std::pair{0.4, -0.3}, std::pair{0.4, 0.2}}) {
    EXPECT_NEAR(kStep.TouchMargin(1.0 - r, 0.05 - 1e-12, vx, vz), kStep.TouchMargin(1.0 - r, 0.05 + 1e-12, vx, vz),
                1e-9);
  }
  // Lower on the face scores lower.
  EXPECT_LT(kStep.TouchMargin(1.0 - r, 0.02, 0.5, 0.0), kStep.TouchMargin(1.0 - r, 0.04, 0.5, 0.0));
  // Every touch is at most 0, and without a velocity the height term rules.
  EXPECT_LE(TouchAt(0.5, -0.3, -0.4), 0.0);
  EXPECT_NEAR(TouchAt(0.5, 0.0, 0.0), r * std::cos(0.5) - r, 1e-15);
}

}  // namespace
}  // namespace stepsynth
