// One test per thesis equation (2.5, 2.7, 2.9, 2.11, 2.12, the pop-up tire
// analogue, 2.13, the inertias) against a state evaluated by hand from the
// printed equations (values computed independently of core/, see the comments).
#include "core/thesis/thesis_equations.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace stepsynth::thesis {
namespace {

// Round numbers: M = 2, m = 1, K = 10, B = 1, K_tire = 1000, B_tire = 10,
// mu = 0.1, L = 0.2, h = 0.1, r = 0.04, (a_x, a_y) = (0.08, 0.05),
// (c_x, c_y) = (0.12, 0.05), b_x0 = 0.15, b_y = 0.2, I_M1 = 0.03, I_M2 = 0.02,
// I_m = 0.001. State: theta = 0.1, omega = 0.5, alpha = 2, a = 3,
// delta = 0.05, delta_dot = 0.2, sign = +1, b_x = 0.1, d_x = 0.1.
Params Hand() {
  Params p;
  p.M = 2, p.m = 1, p.I_m = 0.001, p.K = 10, p.B = 1, p.K_tire = 1000, p.B_tire = 10;
  p.mu = 0.1, p.L = 0.2, p.h = 0.1, p.r = 0.04;
  p.b_x0 = 0.15, p.b_y0 = 0.2, p.d_x0 = 0.05, p.d_y0 = 0.2;
  p.a_x = 0.08, p.a_y = 0.05, p.c_x = 0.12, p.c_y = 0.05;
  p.L_a = std::sqrt(0.08 * 0.08 + 0.05 * 0.05);
  p.L_c = std::sqrt(0.12 * 0.12 + 0.05 * 0.05);
  p.I_M1 = 0.03, p.I_M2 = 0.02;
  p.inertia = ThesisInertia::kGiven;
  return p;
}
constexpr double th = 0.1, w = 0.5, al = 2, a = 3, de = 0.05, dd = 0.2, bx = 0.1, by = 0.2, dx = 0.1, dy = 0.2;
constexpr double kTol = 1e-12;

TEST(ThesisEquations, Eq25SliderLiftoff) {
  // (m g sin + m a cos - K de - B dd - mu s (m g cos - m a sin) - m al (b_y + b_x mu s)
  //  + m w^2 (b_y mu s - b_x)) / m
  EXPECT_NEAR(Eq25SliderLiftoff(Hand(), th, w, al, a, de, dd, bx, by, 1), 1.878228136445368, kTol);
  Params c = Hand();
  c.coriolis = true;  // + 2 mu s w dd
  EXPECT_NEAR(Eq25SliderLiftoff(c, th, w, al, a, de, dd, bx, by, 1), 1.898228136445368, kTol);
}

TEST(ThesisEquations, Eq29SliderPopup) {
  // ... - m al (d_y - d_x mu s) + m w^2 (d_y mu s + d_x)
  EXPECT_NEAR(Eq29SliderPopup(Hand(), th, w, al, a, de, dd, dx, dy, 1), 1.968228136445368, kTol);
}

TEST(ThesisEquations, NormalForces) {
  EXPECT_NEAR(NormalForceLiftoff(Hand(), th, w, al, a, bx, by, dd), 9.608157347483266, kTol);
  EXPECT_NEAR(NormalForcePopup(Hand(), th, w, al, a, dx, dy, dd), 9.208157347483267, kTol);
  Params c = Hand();
  c.coriolis = true;  // - 2 m w dd
  EXPECT_NEAR(NormalForceLiftoff(c, th, w, al, a, bx, by, dd), 9.408157347483266, kTol);
}

TEST(ThesisEquations, Eq27TorqueLiftoff) {
  // R2 = 5 N, damper torque 0.3 N m, alpha_prev = 1.5 in the extra - m alpha L_a^2.
  const Params p = Hand();
  const double n = NormalForceLiftoff(p, th, w, al, a, bx, by, dd);
  EXPECT_NEAR(Eq27TorqueLiftoff(p, th, a, de, dd, bx, by, n, 1, 5.0, 0.3, 1.5), -0.1949849497514472, kTol);
  Params q = p;
  q.extra_inertia_term = false;  // the term m alpha_prev L_a^2 = 1.5 * 0.0089 goes
  EXPECT_NEAR(Eq27TorqueLiftoff(q, th, a, de, dd, bx, by, n, 1, 5.0, 0.3, 1.5),
              -0.1949849497514472 + 1.5 * 0.0089, kTol);
}

TEST(ThesisEquations, Eq211TorquePopup) {
  // R1 = 4 N, damper torque 0.3 N m, alpha_prev = 1.5 in - M alpha L_c^2.
  const Params p = Hand();
  const double n = NormalForcePopup(p, th, w, al, a, dx, dy, dd);
  EXPECT_NEAR(Eq211TorquePopup(p, th, a, de, dd, dx, dy, n, 1, 4.0, 0.3, 1.5), 3.028559458738513, kTol);
}

TEST(ThesisEquations, Eq212RearEquilibrium) {
  const Params p = Hand();
  const double n = NormalForceLiftoff(p, th, w, al, a, bx, by, dd);
  EXPECT_NEAR(Eq212RearEquilibrium(p, th, w, al, de, dd, n, 1, 5.0), 24.60882769937503, kTol);
}

TEST(ThesisEquations, FrontEquilibriumPopup) {
  const Params p = Hand();
  const double n = NormalForcePopup(p, th, w, al, a, dx, dy, dd);
  EXPECT_NEAR(FrontEquilibriumPopup(p, th, w, al, de, dd, n, 1, 4.0), 24.460746072698946, kTol);
}

TEST(ThesisEquations, Eq213TireAcceleration) {
  // (20 - 1000 * 0.01 - 10 * 0.05) / 3
  EXPECT_NEAR(Eq213TireAcceleration(Hand(), 20.0, 0.01, 0.05), 3.1666666666666665, kTol);
}

TEST(ThesisEquations, Inertias) {
  Params p = Hand();
  EXPECT_NEAR(p.J1(bx), 0.081, kTol);  // I_M1 + I_m + m (b_x^2 + b_y^2)
  EXPECT_NEAR(p.J2(dx), 0.071, kTol);
  p.slider_in_inertia = false;
  EXPECT_NEAR(p.J1(bx), 0.031, kTol);
  p = Hand();
  p.inertia = ThesisInertia::kBox;  // M L_a^2 + m L_b^2 + M (L^2 + h^2) / 12, no I_m
  EXPECT_NEAR(p.J1(bx), 0.07613333333333334, kTol);
  // Appendix B's parts lists (lb in^2 * 0.00029264), c_x = c_y = 0 at static init.
  EXPECT_NEAR(CalcIM1By7(0, 0), 0.032410867659999995, kTol);
  EXPECT_NEAR(CalcIM2By7(0, 0), 0.02334396596, kTol);
}

TEST(ThesisEquations, ProgramProfileAndSign) {
  const std::vector<AccelerationProfile::Knot> k = {{0, 3.65}, {0.63, 3.65}, {0.631, -4.8}, {0.94, -4.8}, {0.941, 0}};
  EXPECT_DOUBLE_EQ(ProgramAcceleration(k, 0.3), 3.65);
  EXPECT_NEAR(ProgramAcceleration(k, 0.6305), (3.65 - 4.8) / 2, 1e-9);
  EXPECT_DOUBLE_EQ(ProgramAcceleration(k, 2.0), 0.0);
  bool found = true;
  EXPECT_DOUBLE_EQ(ProgramAcceleration({{0.1, 1.0}}, 0.05, &found), 0.0);  // before the first knot
  EXPECT_FALSE(found);
  EXPECT_EQ(SignOf(0.0005, 0.001), 0);
  EXPECT_EQ(SignOf(-0.0005, 0.001), 0);
  EXPECT_EQ(SignOf(0.002, 0.001), 1);
  EXPECT_EQ(SignOf(-0.002, 0.001), -1);
}

}  // namespace
}  // namespace stepsynth::thesis
