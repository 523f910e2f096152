// Specification of the exact Coulomb rail friction (simulation.rail_friction_model
// = "coulomb", core/sim/rigid_rail_resets.cpp): against the closed form of a
// Coulomb oscillator, against the smoothed friction it is the limit of, and
// with the energy balance that the dissipation integral must keep.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

constexpr double kG = 9.80665;

/// The robot rolling at constant speed on level ground (no step) with only
/// the slider moving: released at rest from `delta0`, no damper, rail mu.
Scenario Oscillator(double delta0, double mu, IntegratorKind integrator) {
  Scenario sc = testing::LevelCruise(0.3);
  sc.slider.rail_friction = mu;
  sc.initial.delta_m = delta0;
  sc.simulation.rail_friction_model = RailFriction::kCoulomb;
  sc.simulation.integrator = integrator;
  sc.simulation.sample_rate_hz = 1000.0;
  sc.simulation.duration_s = 2.0;
  return sc;
}

/// The Coulomb oscillator m delta'' = -k delta - mu m g sign(delta') from rest
/// at delta0: each half swing is a cosine about +-d, d = mu m g / k, and ends
/// at rest 2 d closer to 0; it stops for good at the first rest with
/// |delta| <= d. The rail's normal force is m g: the body neither pitches nor
/// accelerates, and the slider's speed is along the rail.
double ExactDelta(const Scenario& sc, double t) {
  const double m = sc.slider.mass_kg, k = sc.slider.stiffness_npm;
  const double w = std::sqrt(k / m), half = M_PI / w;
  const double d = sc.slider.rail_friction * m * kG / k;
  double start = sc.initial.delta_m, t0 = 0.0;
  while (std::abs(start) > d) {
    const double centre = start > 0.0 ? d : -d;
    if (t < t0 + half) return centre + (start - centre) * std::cos(w * (t - t0));
    start = 2.0 * centre - start;
    t0 += half;
  }
  return start;
}

class CoulombOscillator : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(CoulombOscillator, LosesTwoFrictionOffsetsPerHalfSwingAndSticksWhereTheSpringCannotPullIt) {
  // d = 0.05 * 0.767 kg * g / 25 N/m = 15.0 mm: from 70 mm the swings end at
  // -39.9 mm and +9.8 mm, inside d, where it sticks after 1.1 s.
  const Scenario sc = Oscillator(0.07, 0.05, GetParam());
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  const double d = sc.slider.rail_friction * sc.slider.mass_kg * kG / sc.slider.stiffness_npm;
  const double stuck_at = ExactDelta(sc, 10.0);
  ASSERT_LT(std::abs(stuck_at), d);
  ASSERT_GT(std::abs(stuck_at), 0.5 * d);
  const double w = std::sqrt(sc.slider.stiffness_npm / sc.slider.mass_kg);
  const double stick_time = 2.0 * M_PI / w;
  double worst = 0.0;
  int stuck_samples = 0;
  for (const Sample& s : r.trajectory) {
    worst = std::max(worst, std::abs(s.delta_m - ExactDelta(sc, s.t_s)));
    if (s.t_s > stick_time + 1e-3) {
      // Stuck: exactly still, not creeping as the smoothed friction does.
      EXPECT_EQ(s.delta_dot_mps, 0.0) << "t = " << s.t_s;
      EXPECT_EQ(s.delta_m, r.trajectory.back().delta_m) << "t = " << s.t_s;
      EXPECT_NE(s.phase.Name().find("SLIDER_STUCK"), std::string::npos) << s.phase.Name();
      ++stuck_samples;
    }
  }
  EXPECT_LT(worst, 1e-6) << "largest deviation from the closed form, m";
  EXPECT_GT(stuck_samples, 800);
  EXPECT_NEAR(r.trajectory.back().delta_m, stuck_at, 1e-6);
}

TEST_P(CoulombOscillator, ASpringWithinTheFrictionNeverMovesTheSlider) {
  const Scenario sc = Oscillator(0.01, 0.05, GetParam());  // k 10 mm = 0.25 N < mu m g = 0.38 N
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  for (const Sample& s : r.trajectory) {
    EXPECT_EQ(s.delta_m, 0.01) << "t = " << s.t_s;
    EXPECT_EQ(s.delta_dot_mps, 0.0) << "t = " << s.t_s;
  }
}

TEST_P(CoulombOscillator, KeepsTheEnergyBalanceThroughEverySlideAndStick) {
  const Scenario sc = Oscillator(0.07, 0.05, GetParam());
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.trajectory.empty());
  const double e0 = r.trajectory.front().energy_j - r.trajectory.front().drive_work_j + r.trajectory.front().dissipated_j;
  double worst = 0.0;
  for (const Sample& s : r.trajectory) worst = std::max(worst, std::abs(s.energy_j - s.drive_work_j + s.dissipated_j - e0));
  // The friction took 0.05 * 0.767 * g * (path 70 + 2 * 39.9 + 9.8 mm) = 60 mJ.
  EXPECT_NEAR(r.trajectory.back().dissipated_j, 0.05 * sc.slider.mass_kg * kG * (0.07 + 2 * 0.03992 + 0.00984), 1e-4);
  EXPECT_LT(worst, 1e-7) << "J";
}

INSTANTIATE_TEST_SUITE_P(Integrators, CoulombOscillator,
                         ::testing::Values(IntegratorKind::kCvode, IntegratorKind::kDopri5, IntegratorKind::kTsit5),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(CoulombRail, TheSmoothedFrictionApproachesItAsItsSmoothingShrinks) {
  // The smoothed law is a regularisation of the exact one: on the oscillator
  // its deviation from the closed form falls with the smoothing speed.
  std::vector<double> deviation;
  for (double smoothing : {1e-3, 1e-4}) {
    Scenario sc = Oscillator(0.07, 0.05, IntegratorKind::kCvode);
    sc.simulation.rail_friction_model = RailFriction::kSmooth;
    sc.simulation.friction_smoothing_mps = smoothing;
    sc.simulation.duration_s = 1.0;  // the two swings, before the smoothed law's creep while "stuck"
    const Result r = Simulate(sc);
    double worst = 0.0;
    for (const Sample& s : r.trajectory) worst = std::max(worst, std::abs(s.delta_m - ExactDelta(sc, s.t_s)));
    deviation.push_back(worst);
  }
  EXPECT_LT(deviation[1], 0.3 * deviation[0]) << deviation[0] << " m, then " << deviation[1] << " m";
  EXPECT_LT(deviation[1], 1e-4);
}

TEST(CoulombRail, TheExamplesKeepTheirOutcomesEventsAndMarginsWithTheExactLaw) {
  // The triggered examples switch a drive level on at once: a stuck slider
  // must break away at that restart (its breakaway guard sees no crossing).
  for (const char* name : {"thesis_final", "thesis_prelim", "climbing", "climbing_triggered", "optimum_0.5g_clock",
                           "optimum_0.5g_seed1", "optimum_0.5g_seed2", "optimum_0.5g_triggered",
                           "robust_candidate_0.5g", "robust_optimum_0.5g"}) {
    Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name + ".toml");
    sc.simulation.sample_rate_hz = 0.0;
    const Result smooth = Simulate(sc);
    sc.simulation.rail_friction_model = RailFriction::kCoulomb;
    const Result exact = Simulate(sc);
    SCOPED_TRACE(name);
    EXPECT_EQ(exact.outcome, smooth.outcome);
    ASSERT_EQ(exact.events.size(), smooth.events.size());
    for (std::size_t i = 0; i < exact.events.size(); ++i) {
      EXPECT_EQ(exact.events[i].kind, smooth.events[i].kind) << i;
      EXPECT_NEAR(exact.events[i].t_s, smooth.events[i].t_s, 1e-4) << i;
    }
    EXPECT_NEAR(exact.margins.climb_margin_m, smooth.margins.climb_margin_m, 1e-5);
  }
}

}  // namespace
}  // namespace stepsynth
