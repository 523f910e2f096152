// The sensitivities of a run (core/sensitivity/trajectory_sensitivity.hpp)
// against closed forms: the spring-mass slider, the flat-ground wheelie's
// onset, a drop onto the ground; and the sensitivities' own contracts.
#include "core/sensitivity/trajectory_sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "core/sensitivity/difference_check.hpp"
#include "core/sensitivity/run_recording.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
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

/// The step route against the stage route on the examples: within
/// kRouteRelative of the larger plus kRouteAbsolute SI per SI (measured
/// worst: 7.8e-4 on climbing.toml, 8.8e-4 central and 3.7e-3 forward on
/// thesis_final.toml, 1.0e-4 on optimum_0.5g_seed2.toml).
constexpr double kRouteRelative = 5e-3, kRouteAbsolute = 1e-5;
/// With SegmentScheme::kRungeKutta4 on CVODE's irregular steps the absolute
/// part is 5e-5: optimum_0.5g_seed2.toml's end.delta by step.height, -5.0e-4
/// m/m by the stages, was measured at -5.23e-4 (2.3e-5 off) with RK4 and
/// -5.0e-4 with Dormand-Prince on the same interpolant.
constexpr double kRouteAbsoluteRk4 = 5e-5;

SensitivityOptions StepJacobians(bool central) {
  SensitivityOptions o;
  o.route = VariationalRoute::kStepJacobians;
  o.central = central;
  return o;
}

TEST(TrajectorySensitivity, TheStepJacobianRouteGivesTheFreeSlidersClosedFormToo) {
  const Scenario sc = FreeSlider();
  const std::vector<SensitivityParameter> ps = {
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("initial.delta", sc, [](Scenario& s) { return &s.initial.delta_m; }),
  };
  const double k = sc.slider.stiffness_npm, m = sc.slider.mass_kg, d0 = sc.initial.delta_m;
  const double w = std::sqrt(k / m), T = sc.simulation.duration_s;
  const double dd_dw = -d0 * std::sin(w * T) * T;
  for (bool central : {true, false}) {
    const SensitivityResult r = ComputeSensitivities(sc, ps, StepJacobians(central));
    ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
    const OutputSensitivity* delta = Output(r, "end.delta");
    ASSERT_TRUE(delta && delta->known);
    const double tol = central ? 1e-6 : 1e-5;
    EXPECT_NEAR(delta->gradient[0], dd_dw * w / (2 * k), tol * std::abs(dd_dw * w / (2 * k))) << central;
    EXPECT_NEAR(delta->gradient[1], -dd_dw * w / (2 * m), tol * std::abs(dd_dw * w / (2 * m))) << central;
    EXPECT_NEAR(delta->gradient[2], std::cos(w * T), tol) << central;
  }
}

TEST(TrajectorySensitivity, TheStepJacobianRouteMovesARampsKnotWithoutReadingTheOtherPiece) {
  // a(t) rises at 12 m/s^3 to 6 m/s^2 at the knot T = 0.5 s, then at
  // 2.4 m/s^3; the front lifts at the threshold a* on the second ramp:
  // t* = T + (a* - 6) / 2.4 whatever the first ramp, so dt*/dT = 1 and
  // dt*/dA = -(t* - 3) / (A ... ) by the closed form of the second piece
  // through (T, A) and (3, 12): t* = T + (a* - A) (3 - T) / (12 - A).
  // A forward-moved knot lies after the stop's own step point, so there
  // the knot's time is differenced backward.
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.locked = true;
  sc.simulation.duration_s = 2.0;
  sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13;
  const double A = 6.0, T = 0.5;
  const auto profile = [](double t_knot, double a_knot) {
    return AccelerationProfile({{0.0, 0.0}, {t_knot, a_knot}, {3.0, 12.0}});
  };
  sc.profile = profile(T, A);
  const std::vector<SensitivityParameter> ps = {
      {"ramp.level", A, A, [profile, T](Scenario& s, double a) { s.profile = profile(T, a); }},
      {"ramp.time", T, T, [profile, A](Scenario& s, double t) { s.profile = profile(t, A); }},
  };
  const SensitivityResult reference = ComputeSensitivities(sc, ps);
  const OutputSensitivity* lift0 = testing::FirstEvent(reference, "front_liftoff");
  ASSERT_NE(lift0, nullptr);
  const double t = lift0->value;
  ASSERT_GT(t, T + 0.1) << "the lift-off must be on the second ramp";
  const double a_star = A + (t - T) * (12.0 - A) / (3.0 - T);
  // d/dT of T + (a* - A)(3 - T)/(12 - A) = 1 - (a* - A)/(12 - A); d/dA = -(3 - T)/(12 - A) + (a* - A)(3 - T)/(12 - A)^2.
  const double dT = 1.0 - (a_star - A) / (12.0 - A);
  const double dA = -(3.0 - T) / (12.0 - A) + (a_star - A) * (3.0 - T) / ((12.0 - A) * (12.0 - A));
  EXPECT_NEAR(lift0->gradient[0], dA, 1e-6 * std::abs(dA));
  EXPECT_NEAR(lift0->gradient[1], dT, 1e-6 * std::abs(dT));
  for (bool central : {true, false}) {
    const SensitivityResult r = ComputeSensitivities(sc, ps, StepJacobians(central));
    const OutputSensitivity* lift = testing::FirstEvent(r, "front_liftoff");
    ASSERT_NE(lift, nullptr);
    EXPECT_NEAR(lift->gradient[0], dA, 1e-5 * std::abs(dA)) << (central ? "central" : "forward");
    EXPECT_NEAR(lift->gradient[1], dT, 1e-5 * std::abs(dT)) << (central ? "central" : "forward");
  }
}

TEST(TrajectorySensitivity, ForwardStepJacobiansGetTheKnotTimeThatPlainForwardDifferencesGetWrong) {
  // climbing.toml's tip margin by the acceleration's duration (every knot
  // from the first moves with it): docs/sensitivities.md measured -3.33 rad/s
  // central and -5.07 with plain forward differences at every stage, whose
  // moved knot passes a stage. The forward Jacobians take the -h run there.
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.simulation.sample_rate_hz = 0;
  const std::vector<AccelerationProfile::Knot> knots = sc.profile.knots();
  const double t1 = knots[1].time_s;
  const std::vector<SensitivityParameter> ps = {{"accel_time", t1, t1, [knots, t1](Scenario& s, double t) {
                                                   std::vector<AccelerationProfile::Knot> k = knots;
                                                   for (std::size_t i = 1; i < k.size(); ++i) k[i].time_s += t - t1;
                                                   s.profile = AccelerationProfile(k);
                                                 }}};
  const SensitivityResult central = ComputeSensitivities(sc, ps);
  SensitivityOptions plain_forward;
  plain_forward.route = VariationalRoute::kStageDifferences;
  plain_forward.central = false;
  const SensitivityResult plain = ComputeSensitivities(sc, ps, plain_forward);
  const SensitivityResult forward = ComputeSensitivities(sc, ps, StepJacobians(false));
  const double g0 = Output(central, "tip_margin")->gradient[0];
  EXPECT_NEAR(g0, -3.33, 0.01);
  EXPECT_GT(std::abs(Output(plain, "tip_margin")->gradient[0] - g0), 0.1 * std::abs(g0));
  EXPECT_NEAR(Output(forward, "tip_margin")->gradient[0], g0, 1e-3 * std::abs(g0));
}

TEST(TrajectorySensitivity, TheStepJacobianRouteCostsFewerRightHandSidesThanTheStageRoute) {
  // Per step: forward 5 + keys, central 2 (5 + keys), against 6 (1 + 2 keys):
  // of the 8 state columns f reads, x, z and z' take no right-hand side
  // with both wheels on level ground (rhs_structure.hpp), and forward
  // differences take f at a step end from the recording (RecordedNode::step_f,
  // TSIT5's last stage); initial.delta does not enter f (its runs' models
  // are the nominal's and u(t) does not move with it: accel_chain_rule), so
  // the step Jacobians count three keys' columns. By default two fewer
  // state columns (theta and theta' are pinned on level ground and their S
  // rows 0: skip_pinned_columns), central 2 (3 + 3), and forward one key
  // fewer too (the stiffness and the damping share one run:
  // spring_chain_rule), 3 + 2.
  const Scenario sc = FreeSlider();
  const std::vector<SensitivityParameter> ps = {
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; }),
      Key("initial.delta", sc, [](Scenario& s) { return &s.initial.delta_m; }),
  };
  SensitivityOptions stages;
  stages.route = VariationalRoute::kStageDifferences;
  const long n_stages = ComputeSensitivities(sc, ps, stages).rhs_evaluations;
  const long n_central = ComputeSensitivities(sc, ps, StepJacobians(true)).rhs_evaluations;
  const long n_forward = ComputeSensitivities(sc, ps, StepJacobians(false)).rhs_evaluations;
  SensitivityOptions every_column = StepJacobians(false);
  every_column.spring_chain_rule = every_column.skip_pinned_columns = false;
  const long n_forward_all = ComputeSensitivities(sc, ps, every_column).rhs_evaluations;
  const long steps = Simulate(sc).solver.steps;
  EXPECT_NEAR(static_cast<double>(n_stages) / steps, 6.0 * (1 + 2 * 4), 3.0);
  EXPECT_NEAR(static_cast<double>(n_central) / steps, 2.0 * (3 + 3), 1.5);
  EXPECT_NEAR(static_cast<double>(n_forward_all) / steps, 5.0 + 3, 1.0);
  EXPECT_NEAR(static_cast<double>(n_forward) / steps, 3.0 + 2, 1.0);
}

/// The worst difference of every known gradient of `b` from `a`'s, relative
/// to the larger where that is above 1e-3 SI per SI, and the count compared.
std::pair<double, int> WorstRelativeDifference(const SensitivityResult& a, const SensitivityResult& b,
                                               double relative, double absolute, const std::string& what) {
  double worst = 0.0;
  int compared = 0;
  for (const auto& lists : {std::make_pair(&a.margins, &b.margins), std::make_pair(&a.events, &b.events),
                            std::make_pair(&a.end_state, &b.end_state)}) {
    EXPECT_EQ(lists.first->size(), lists.second->size()) << what;
    for (std::size_t i = 0; i < std::min(lists.first->size(), lists.second->size()); ++i) {
      const OutputSensitivity &x = (*lists.first)[i], &y = (*lists.second)[i];
      EXPECT_EQ(x.name, y.name) << what;
      EXPECT_EQ(x.value, y.value) << what << ": " << x.name;
      if (!x.known || !y.known) continue;
      for (std::size_t k = 0; k < x.gradient.size(); ++k) {
        const double g0 = x.gradient[k], g1 = y.gradient[k];
        if (!std::isfinite(g0) || !std::isfinite(g1)) continue;
        ++compared;
        const double scale = std::max(std::abs(g0), std::abs(g1));
        if (scale > 1e-3) worst = std::max(worst, std::abs(g1 - g0) / scale);
        EXPECT_NEAR(g1, g0, relative * scale + absolute) << what << ": " << x.name << " by " << a.keys[k];
      }
    }
  }
  return {worst, compared};
}

TEST(TrajectorySensitivity, OnTheExamplesTheStepJacobianRouteAgreesWithTheStageRoute) {
  // Both on the run's own steps (rtol 1e-8): the stage route differences the
  // right-hand side at every stage, the step route interpolates the
  // Jacobians of the step points (kRouteRelative).
  for (const char* name : {"climbing.toml", "thesis_final.toml", "optimum_0.5g_seed2.toml"}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + std::string(name));
    sc.simulation.sample_rate_hz = 0;
    std::vector<SensitivityParameter> ps = {
        Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
        Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
        Key("slider.rest", sc, [](Scenario& s) { return &s.slider.rest_m; }),
        Key("slider.height", sc, [](Scenario& s) { return &s.slider.height_m; }),
        Key("step.gap", sc, [](Scenario& s) { return &s.step.gap_m; }),
        Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
        Key("profile.start_speed", sc, [](Scenario& s) { return &s.start_speed_mps; }),
        Key("robot.cog_x", sc, [](Scenario& s) { return &s.robot.cog_x_m; }),
    };
    // The first knot's time (a profile knot moves: the backward fallback).
    const std::vector<AccelerationProfile::Knot> knots = sc.profile.knots();
    ps.push_back({"profile.knot1_time", knots[1].time_s, knots[1].time_s, [knots](Scenario& s, double t) {
                    std::vector<AccelerationProfile::Knot> k = knots;
                    k[1].time_s = t;
                    s.profile = AccelerationProfile(k);
                  }});
    SensitivityOptions stages;
    stages.route = VariationalRoute::kStageDifferences;
    const SensitivityResult r0 = ComputeSensitivities(sc, ps, stages);
    for (SegmentScheme scheme : {SegmentScheme::kDormandPrince, SegmentScheme::kRungeKutta4})
      for (bool central : {true, false}) {
        SensitivityOptions o = StepJacobians(central);
        o.segment_scheme = scheme;
        const char* scheme_name = scheme == SegmentScheme::kRungeKutta4 ? "rk4" : "dormand-prince";
        const SensitivityResult r1 = ComputeSensitivities(sc, ps, o);
        EXPECT_EQ(r1.warnings.size(), r0.warnings.size()) << name;
        const auto [worst, compared] = WorstRelativeDifference(
            r0, r1, kRouteRelative, scheme == SegmentScheme::kRungeKutta4 ? kRouteAbsoluteRk4 : kRouteAbsolute,
            std::string(name) + (central ? " central " : " forward ") + scheme_name);
        EXPECT_GT(compared, 100) << name;
        std::printf("%-26s %s %s: %4d gradients, worst relative difference (|g| > 1e-3) %.2g\n", name,
                    central ? "central" : "forward", scheme_name, compared, worst);
      }
  }
}

/// A profile-level key: the first level (its first two knots) of sc's profile.
SensitivityParameter FirstLevel(const Scenario& sc) {
  const std::vector<AccelerationProfile::Knot> knots = sc.profile.knots();
  const double a = knots[0].accel_mps2;
  return {"profile.accel", a, std::abs(a), [knots](Scenario& s, double v) {
            std::vector<AccelerationProfile::Knot> k = knots;
            k[0].accel_mps2 = k[1].accel_mps2 = v;
            s.profile = AccelerationProfile(k);
          }};
}

TEST(TrajectorySensitivity, TheDriveAccelerationsChainRuleColumnIsThePerKeyColumnItReplaces) {
  // accel_chain_rule: a profile level reaches f only through u(t) where the
  // run reads time only through it, so its column of f_p, (f(p + h) - f(p)) / h
  // from the moved run, is f_u du/dp: checked at every recorded step point
  // of climbing.toml in such a mode, and the moved run's f is the nominal's
  // at the moved u bit for bit.
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.simulation.sample_rate_hz = 0;
  const SensitivityParameter key = FirstLevel(sc);
  const double h = 1e-7 * key.scale;
  Scenario moved_sc = sc;
  key.set(moved_sc, key.value + h);
  RigidRun nominal(sc), moved(moved_sc), recorder(sc);
  ASSERT_TRUE(SameConstantsBesidesStep(nominal.model(), moved.model()));
  RunRecording rec;
  RecordRun(recorder, rec);
  int checked = 0, moving = 0, other_modes = 0;
  double worst = 0.0;
  for (const RecordedNode& node : rec.nodes) {
    nominal.RestoreState(node.post);
    moved.RestoreState(node.post);
    if (!nominal.RhsReadsTimeOnlyThroughAccel()) {
      other_modes += static_cast<int>(node.steps.size());
      continue;
    }
    for (std::size_t j = 0; j < node.steps.size(); ++j) {
      const double t = node.steps[j];
      const StateVector& y = node.step_y[j];
      StateVector f0{}, f1{}, f1_at_u{}, fp{}, fm{};
      ASSERT_EQ(nominal.Rhs(t, y.data(), f0.data()), 0);
      ASSERT_EQ(moved.Rhs(t, y.data(), f1.data()), 0);
      ASSERT_EQ(nominal.RhsAtAccel(t, moved.DriveAccelAt(t), y.data(), f1_at_u.data()), 0);
      EXPECT_EQ(f1, f1_at_u) << "t = " << t;
      const double u = nominal.DriveAccelAt(t), du = (moved.DriveAccelAt(t) - u) / h, e = 1e-7 * std::max(1.0, std::abs(u));
      nominal.RhsAtAccel(t, u + e, y.data(), fp.data());
      nominal.RhsAtAccel(t, u - e, y.data(), fm.data());
      double size = 0.0, error = 0.0;
      for (int i = 0; i < kStateSize; ++i) {
        const double per_key = (f1[i] - f0[i]) / h, chained = (fp[i] - fm[i]) / (2 * e) * du;
        size = std::max(size, std::abs(per_key));
        error = std::max(error, std::abs(chained - per_key));
      }
      EXPECT_LE(error, 1e-6 * size + 1e-6) << "t = " << t;
      if (size > 0) worst = std::max(worst, error / size);
      ++checked;
      if (du != 0.0) ++moving;
    }
  }
  std::printf("%d step points (%d where the level moves u, %d in other modes), worst relative %.2g\n", checked,
              moving, other_modes, worst);
  EXPECT_GT(moving, 20);
  EXPECT_GT(checked, moving);  // and points where u does not move with the level (its column is 0)
}

TEST(TrajectorySensitivity, WithTheChainRuleTheStepJacobiansGiveThePerKeyColumnsGradientsForFewerRightHandSides) {
  // The keys of the profile, the start and the step share one column f_u (or
  // none where u does not move); slider.mass keeps its own.
  for (const char* name : {"climbing.toml", "thesis_final.toml", "optimum_0.5g_seed2.toml"}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + std::string(name));
    sc.simulation.sample_rate_hz = 0;
    const std::vector<AccelerationProfile::Knot> knots = sc.profile.knots();
    const std::vector<SensitivityParameter> ps = {
        FirstLevel(sc),
        {"profile.knot1_time", knots[1].time_s, knots[1].time_s,
         [knots](Scenario& s, double t) {
           std::vector<AccelerationProfile::Knot> k = knots;
           k[1].time_s = t;
           s.profile = AccelerationProfile(k);
         }},
        Key("profile.start_speed", sc, [](Scenario& s) { return &s.start_speed_mps; }),
        Key("step.gap", sc, [](Scenario& s) { return &s.step.gap_m; }),
        Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
        Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
    };
    for (bool central : {true, false}) {
      SensitivityOptions per_key = StepJacobians(central), chained = StepJacobians(central);
      per_key.accel_chain_rule = false;
      const SensitivityResult r0 = ComputeSensitivities(sc, ps, per_key);
      const SensitivityResult r1 = ComputeSensitivities(sc, ps, chained);
      const std::string what = std::string(name) + (central ? " central" : " forward");
      EXPECT_EQ(r1.warnings.size(), r0.warnings.size()) << what;
      const auto [worst, compared] = WorstRelativeDifference(r0, r1, 1e-5, 1e-8, what);
      EXPECT_GT(compared, 50) << what;
      EXPECT_LT(r1.rhs_evaluations, r0.rhs_evaluations * 0.8) << what;
      std::printf("%-26s %s: %4d gradients, worst relative difference %.2g, rhs %ld against %ld\n", name,
                  central ? "central" : "forward", compared, worst, r1.rhs_evaluations, r0.rhs_evaluations);
    }
  }
}

TEST(TrajectorySensitivity, TheSlidersStiffnessAndDampingReachTheRightHandSideOnlyThroughTheRailForce) {
  // spring_chain_rule: f reads k and b only in Q = -k delta - b delta' (and
  // b in the damper's power b delta'^2, dissipated), so one key's forward
  // column gives f_Q and the other's column follows: at every recorded step
  // point of five examples' runs (flat ground, a wheel on the step's corner
  // and on its face, the slider at its stops among their phases), the
  // derived column is the per-key one to a forward difference's error.
  int checked = 0, from_spring = 0, from_damper = 0;
  double worst = 0.0;
  for (const char* name : {"climbing.toml", "thesis_final.toml", "thesis_final_reardrive_face_climb.toml",
                           "my_robot.toml", "thesis_final_coasting.toml"}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + std::string(name));
    sc.simulation.sample_rate_hz = 0;
    const double hk = 1e-7 * sc.slider.stiffness_npm, hb = 1e-7 * std::max(sc.slider.damping_nspm, 1.0);
    Scenario k_sc = sc, b_sc = sc;
    k_sc.slider.stiffness_npm += hk;
    b_sc.slider.damping_nspm += hb;
    RigidRun nominal(sc), spring(k_sc), damper(b_sc), recorder(sc);
    const double dk = spring.model().stiffness - nominal.model().stiffness;
    const double db = damper.model().damping - nominal.model().damping;
    RunRecording rec;
    RecordRun(recorder, rec);
    for (const RecordedNode& node : rec.nodes) {
      for (RigidRun* run : {&nominal, &spring, &damper}) run->RestoreState(node.post);
      for (std::size_t j = 0; j < node.steps.size(); ++j) {
        const double t = node.steps[j];
        const StateVector& y = node.step_y[j];
        StateVector f0{}, fk{}, fb{};
        if (nominal.Rhs(t, y.data(), f0.data()) != 0) continue;  // a contact solve that fails: no column either way
        ASSERT_EQ(spring.Rhs(t, y.data(), fk.data()), 0) << name << " t = " << t;
        ASSERT_EQ(damper.Rhs(t, y.data(), fb.data()), 0) << name << " t = " << t;
        const double delta = y[kIdelta], rate = y[kIdeltaDot];
        const bool use_spring = std::abs(dk * delta) >= std::abs(db * rate);
        const double dq = use_spring ? -dk * delta : -db * rate;
        double size = 0.0, error = 0.0;
        for (int i = 0; i < kStateSize; ++i) {
          const double k_col = (fk[i] - f0[i]) / dk, b_col = (fb[i] - f0[i]) / db;
          double df = (use_spring ? fk[i] : fb[i]) - f0[i];
          if (!use_spring && i == kIdissipated) df -= db * rate * rate;
          const double fq = dq == 0.0 ? 0.0 : df / dq;
          const double derived = use_spring ? -rate * fq + (i == kIdissipated ? rate * rate : 0.0) : -delta * fq;
          const double per_key = use_spring ? b_col : k_col;
          size = std::max({size, std::abs(k_col), std::abs(b_col)});
          error = std::max(error, std::abs(derived - per_key));
        }
        EXPECT_LE(error, 1e-5 * size + 1e-7) << name << " t = " << t << (use_spring ? " from k" : " from b");
        if (size > 0) worst = std::max(worst, error / size);
        ++checked;
        ++(use_spring ? from_spring : from_damper);
      }
    }
  }
  std::printf("%d step points (%d from the stiffness run, %d from the damping run), worst relative %.2g\n", checked,
              from_spring, from_damper, worst);
  EXPECT_GT(from_spring, 100);
  EXPECT_GT(from_damper, 100);
}

TEST(TrajectorySensitivity, WithTheRailForcesChainRuleTheForwardStepJacobiansGiveThePerKeyGradientsForFewerRightHandSides) {
  // spring_chain_rule on against off, the bench's fifteen keys but the
  // profile's: the same values, the gradients within a forward difference's
  // noise, one right-hand side fewer per step point.
  for (const char* name : {"climbing.toml", "thesis_final.toml", "optimum_0.5g_seed2.toml"}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + std::string(name));
    sc.simulation.sample_rate_hz = 0;
    const std::vector<SensitivityParameter> ps = {
        Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
        Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
        Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; }),
        Key("slider.height", sc, [](Scenario& s) { return &s.slider.height_m; }),
        Key("robot.cog_x", sc, [](Scenario& s) { return &s.robot.cog_x_m; }),
        Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
    };
    SensitivityOptions per_key = StepJacobians(false), chained = StepJacobians(false);
    per_key.segment_scheme = chained.segment_scheme = SegmentScheme::kRungeKutta4;
    per_key.spring_chain_rule = false;
    const SensitivityResult r0 = ComputeSensitivities(sc, ps, per_key);
    const SensitivityResult r1 = ComputeSensitivities(sc, ps, chained);
    // skip_pinned_columns off: the same gradients but for rounding (the
    // columns left out are exact zeros, the ones taken differ by the contact
    // solves' rounding: PerturbedSolveScope); more right-hand sides where a
    // segment pins the pitch or the slider.
    SensitivityOptions every_column = chained;
    every_column.skip_pinned_columns = false;
    const SensitivityResult r2 = ComputeSensitivities(sc, ps, every_column);
    const auto [pinned_worst, pinned_compared] = WorstRelativeDifference(r2, r1, 1e-6, 1e-8, name);
    EXPECT_GT(pinned_compared, 50) << name;
    EXPECT_LE(r1.rhs_evaluations, r2.rhs_evaluations) << name;
    std::printf("%-26s pinned columns skipped: rhs %ld against %ld, worst difference %.2g\n", name,
                r1.rhs_evaluations, r2.rhs_evaluations, pinned_worst);
    EXPECT_EQ(r1.warnings.size(), r0.warnings.size()) << name;
    const auto [worst, compared] = WorstRelativeDifference(r0, r1, 1e-5, 1e-8, name);
    EXPECT_GT(compared, 50) << name;
    EXPECT_LT(r1.rhs_evaluations, r0.rhs_evaluations) << name;
    std::printf("%-26s %4d gradients, worst relative difference %.2g, rhs %ld against %ld\n", name, compared, worst,
                r1.rhs_evaluations, r0.rhs_evaluations);
  }
}

TEST(TrajectorySensitivity, TheRightHandSideNeverReadsTheEnergyComponentsTheStepJacobiansLeaveOut) {
  // kStepJacobians differences f by y[0..7] only: at every recorded step
  // point of two examples' runs, in every mode they pass through, moving the
  // drive work and the dissipated energy changes no bit of f.
  for (const char* name : {"climbing.toml", "thesis_final.toml"}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + std::string(name));
    sc.simulation.sample_rate_hz = 0;
    RigidRun run(sc);
    RunRecording rec;
    RecordRun(run, rec);
    int points = 0;
    for (const RecordedNode& n : rec.nodes)
      for (std::size_t j = 0; j < n.steps.size(); ++j) {
        run.RestoreState(n.post);
        const StateVector& y = n.step_y[j];
        StateVector f{}, g{};
        StateVector moved = y;
        moved[8] += 123.0, moved[9] -= 45.0;
        ASSERT_EQ(run.Rhs(n.steps[j], y.data(), f.data()), 0);
        ASSERT_EQ(run.Rhs(n.steps[j], moved.data(), g.data()), 0);
        EXPECT_EQ(f, g) << name << " at t = " << n.steps[j];
        ++points;
      }
    EXPECT_GT(points, 100) << name;
  }
}

TEST(TrajectorySensitivity, BadRouteOptionsAreRefusedNamingTheField) {
  const Scenario sc = FreeSlider();
  SensitivityOptions o;
  o.interpolation_points = 1;
  try {
    ComputeSensitivities(sc, {}, o);
    FAIL() << "interpolation_points = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("interpolation_points must be in [2, 8]"), std::string::npos) << e.what();
  }
  o = {};
  o.state_relative_step = 0.0;
  EXPECT_THROW(ComputeSensitivities(sc, {}, o), std::invalid_argument);
}

TEST(TrajectorySensitivity, TheCornerLandingOptionsAreRefusedNamingTheField) {
  // Their resets are not differentiated: no gradient rather than a wrong one.
  Scenario sc = FreeSlider();
  sc.simulation.corner_restitution = 0.2;
  try {
    ComputeSensitivities(sc, {});
    FAIL() << "corner_restitution = 0.2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.corner_restitution must be 0"), std::string::npos) << e.what();
  }
  sc = FreeSlider();
  sc.simulation.corner_landing_drive = CornerLandingDrive::kHeld;
  try {
    ComputeSensitivities(sc, {});
    FAIL() << "corner_landing_drive = held accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.corner_landing_drive must be \"free\""), std::string::npos)
        << e.what();
  }
  sc = FreeSlider();
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  try {
    ComputeSensitivities(sc, {});
    FAIL() << "corner_landing = compliant accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.corner_landing must be \"impact\""), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(ComputeSensitivities(FreeSlider(), {}));
}

TEST(TrajectorySensitivity, TheThesisModelIsRefused) {
  Scenario sc = FreeSlider();
  sc.simulation.model = ModelFamily::kThesis;
  EXPECT_THROW(ComputeSensitivities(sc, {}), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
