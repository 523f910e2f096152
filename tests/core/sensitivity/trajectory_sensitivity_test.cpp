// The sensitivities of a run (core/sensitivity/trajectory_sensitivity.hpp)
// against closed forms: the spring-mass slider, the flat-ground wheelie's
// onset, a drop onto the ground; and the sensitivities' own contracts.
#include "core/sensitivity/trajectory_sensitivity.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sensitivity/difference_check.hpp"
#include "tests/core/sensitivity/sensitivity_check.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {
using testing::Key;
using testing::Output;

/// Level ground at rest, both wheels down, no drive: the slider alone
/// oscillates, delta(t) = delta0 cos(w t), w = sqrt(k / m).
Scenario FreeSlider() {
  Scenario sc = testing::LevelCruise(0.0);
  sc.initial.delta_m = 0.02;
  sc.simulation.duration_s = 1.3;  // not a multiple of the half period: sin(w T) != 0
  sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13;
  return sc;
}

TEST(TrajectorySensitivity, TheFreeSlidersPhaseMovesWithStiffnessAndMassAsTheClosedFormSays) {
  const Scenario sc = FreeSlider();
  const std::vector<SensitivityParameter> ps = {
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("initial.delta", sc, [](Scenario& s) { return &s.initial.delta_m; }),
  };
  const SensitivityResult r = ComputeSensitivities(sc, ps);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  const double k = sc.slider.stiffness_npm, m = sc.slider.mass_kg, d0 = sc.initial.delta_m;
  const double w = std::sqrt(k / m), T = sc.simulation.duration_s;
  const OutputSensitivity* delta = Output(r, "end.delta");
  const OutputSensitivity* rate = Output(r, "end.delta_dot");
  ASSERT_TRUE(delta && rate && delta->known && rate->known);
  EXPECT_NEAR(delta->value, d0 * std::cos(w * T), 1e-9);
  // d/dk of d0 cos(w T) with dw/dk = w / (2 k); d/dm with dw/dm = -w / (2 m).
  const double dd_dw = -d0 * std::sin(w * T) * T, dv_dw = -d0 * (std::sin(w * T) + w * T * std::cos(w * T));
  const double tol = 1e-6;
  EXPECT_NEAR(delta->gradient[0], dd_dw * w / (2 * k), tol * std::abs(dd_dw * w / (2 * k)));
  EXPECT_NEAR(delta->gradient[1], -dd_dw * w / (2 * m), tol * std::abs(dd_dw * w / (2 * m)));
  EXPECT_NEAR(delta->gradient[2], std::cos(w * T), tol);
  EXPECT_NEAR(rate->gradient[0], dv_dw * w / (2 * k), tol * std::abs(dv_dw * w / (2 * k)));
  EXPECT_NEAR(rate->gradient[1], -dv_dw * w / (2 * m), tol * std::abs(dv_dw * w / (2 * m)));
  // The rail travel left is least at the slider's rearmost point, rest - rail_min - d0
  // (RigidModel: delta_rear_stop = rest - rail_min): -1 per metre of delta0, 0 per unit k.
  const OutputSensitivity* travel = Output(r, "travel_margin");
  ASSERT_TRUE(travel && travel->known) << (travel ? travel->note : "");
  EXPECT_NEAR(travel->gradient[2], -1.0, tol);
  EXPECT_NEAR(travel->gradient[0], 0.0, 1e-9);
}

TEST(TrajectorySensitivity, ForwardDifferencesAndAKeyAtItsLowerBoundGiveTheClosedFormToo) {
  // SensitivityOptions::central = false: every key forward; and the damping
  // at its lower bound 0 (a central difference would leave its domain) is
  // differenced forward in any case.
  Scenario sc = FreeSlider();
  sc.slider.damping_nspm = 0.0;
  SensitivityParameter damping = Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; });
  damping.lower = 0.0;
  const std::vector<SensitivityParameter> ps = {
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }), damping};
  SensitivityOptions o;
  o.central = false;
  const SensitivityResult r = ComputeSensitivities(sc, ps, o);
  const double k = sc.slider.stiffness_npm, m = sc.slider.mass_kg, d0 = sc.initial.delta_m;
  const double w = std::sqrt(k / m), T = sc.simulation.duration_s;
  const double expected = -d0 * std::sin(w * T) * T * w / (2 * k);
  EXPECT_NEAR(Output(r, "end.delta")->gradient[0], expected, 1e-5 * std::abs(expected));
  // With a damper b: delta = d0 exp(-g t) (cos(wd t) + g / wd sin(wd t)), g = b / 2m, wd^2 = w^2 - g^2,
  // so at b = 0 (dwd/db = 0): d delta(T)/db = d0 (sin(w T) / w - T cos(w T)) / (2 m).
  const double decay = d0 * (std::sin(w * T) / w - T * std::cos(w * T)) / (2 * m);
  EXPECT_NEAR(Output(r, "end.delta")->gradient[1], decay, 1e-4 * std::abs(decay) + 1e-9);
}

TEST(TrajectorySensitivity, TheWheeliesOnsetTimeUnderARampMovesWithTheRampsLevelAndTime) {
  // a(t) = A t / T, and the front lifts when a reaches the threshold a*,
  // which the geometry alone sets (slider locked, both wheels down: no motion
  // but the axle's): t* = a* T / A, so dt*/dA = -t*/A and dt*/dT = t*/T.
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.locked = true;
  sc.simulation.duration_s = 2.0;
  sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13;
  const double A = 12.0, T = 3.0;
  sc.profile = AccelerationProfile({{0.0, 0.0}, {T, A}});
  const std::vector<SensitivityParameter> ps = {
      {"ramp.level", A, A, [T](Scenario& s, double a) { s.profile = AccelerationProfile({{0.0, 0.0}, {T, a}}); }},
      {"ramp.time", T, T, [A](Scenario& s, double t) { s.profile = AccelerationProfile({{0.0, 0.0}, {t, A}}); }},
  };
  const SensitivityResult r = ComputeSensitivities(sc, ps);
  const OutputSensitivity* lift = testing::FirstEvent(r, "front_liftoff");
  ASSERT_NE(lift, nullptr);
  const double t = lift->value;
  ASSERT_GT(t, 0.1);
  EXPECT_NEAR(lift->gradient[0], -t / A, 1e-7 * t / A);
  EXPECT_NEAR(lift->gradient[1], t / T, 1e-7 * t / T);
}

/// The front wheel dropped from a pitch of 0.15 rad onto the ground, the
/// rear axle on the ground and at rest (no drive), slider locked.
Scenario Drop() {
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.locked = true;
  sc.initial.theta_rad = 0.15;
  sc.simulation.duration_s = 0.6;
  sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13;
  return sc;
}

TEST(TrajectorySensitivity, ADropsLandingTimeAndTheImpactsJumpMatchWholeRuns) {
  const Scenario sc = Drop();
  const std::vector<SensitivityParameter> ps = {Key("initial.theta", sc, [](Scenario& s) { return &s.initial.theta_rad; })};
  const SensitivityResult r = ComputeSensitivities(sc, ps);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  const OutputSensitivity* land = testing::FirstEvent(r, "front_landing_ground");
  ASSERT_NE(land, nullptr);
  // From higher it falls for longer.
  EXPECT_GT(land->gradient[0], 0.0);
  // The implicit function theorem's value against converged central
  // differences of whole runs (the same sequence on both sides, two steps agreeing).
  const auto checks = CheckAgainstDifferences(sc, ps, r, 1e-4);
  int seen = 0;
  for (const DifferenceCheck& c : checks) {
    if (c.output != land->name && c.output != "end.x_dot" && c.output != "end.x") continue;
    ++seen;
    ASSERT_TRUE(c.stable) << c.output;
    EXPECT_NEAR(c.gradient, *c.difference, 1e-6 * std::max(std::abs(*c.difference), 1.0)) << c.output;
  }
  EXPECT_EQ(seen, 3);
  // The landing is plastic and leaves both wheels down: the pitch and its rate
  // after it are 0 whatever theta0, so the jump through the impact sends their
  // sensitivities to exactly 0 (S+ = R_y (S- + f- dt) - f+ dt with R's pitch rows 0).
  EXPECT_EQ(Output(r, "end.theta")->gradient[0], 0.0);
  EXPECT_EQ(Output(r, "end.theta_dot")->gradient[0], 0.0);
}

TEST(TrajectorySensitivity, AnUnknownMarginHasNoGradientAndSaysWhy) {
  // Flat ground: nothing to clear, the clearance margins are infinite.
  const Scenario sc = FreeSlider();
  const SensitivityResult r =
      ComputeSensitivities(sc, {Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; })});
  const OutputSensitivity* climb = Output(r, "climb_margin");
  ASSERT_NE(climb, nullptr);
  EXPECT_FALSE(climb->known);
  EXPECT_FALSE(climb->note.empty());
}

TEST(TrajectorySensitivity, TheThesisModelIsRefused) {
  Scenario sc = FreeSlider();
  sc.simulation.model = ModelFamily::kThesis;
  EXPECT_THROW(ComputeSensitivities(sc, {}), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
