// The replay grid (SensitivityOptions::replay_rtol): the sensitivities
// integrated over a looser run's accepted steps against those integrated over
// the exact run's own, and the fallback to the exact run's steps when the
// looser run has another event sequence.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "tests/core/sensitivity/sensitivity_check.hpp"

namespace stepsynth {
namespace {
using testing::Key;

std::vector<SensitivityParameter> SomeKeys(const Scenario& sc) {
  return {
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; }),
      Key("slider.rest", sc, [](Scenario& s) { return &s.slider.rest_m; }),
      Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
      Key("profile.start_speed", sc, [](Scenario& s) { return &s.start_speed_mps; }),
      Key("robot.mass", sc, [](Scenario& s) { return &s.robot.mass_kg; }),
      Key("robot.cog_x", sc, [](Scenario& s) { return &s.robot.cog_x_m; }),
  };
}

Scenario Example(const std::string& name) {
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/" + name);
  sc.simulation.sample_rate_hz = 0;
  return sc;
}

/// Every output's gradient on a grid at rtol 1e-6 against the exact grid's
/// (the examples at rtol 1e-8), both with the default differences: within
/// kRelative of the larger plus kAbsolute SI per SI (measured: worst 1.7e-4
/// relative on these three; docs/sensitivities.md measures the grid's error
/// against differences of whole runs).
constexpr double kGridRtol = 1e-6, kRelative = 1e-3, kAbsolute = 1e-5;

TEST(ReplayGrid, TheLooseGridsGradientsAgreeWithTheExactRunsOwnSteps) {
  for (const char* name : {"climbing.toml", "robust_optimum_0.5g.toml", "optimum_0.5g_seed2.toml"}) {
    const Scenario sc = Example(name);
    const std::vector<SensitivityParameter> ps = SomeKeys(sc);
    SensitivityOptions exact;
    exact.replay_rtol = 0.0;
    const SensitivityResult r0 = ComputeSensitivities(sc, ps, exact);
    SensitivityOptions loose;
    loose.replay_rtol = kGridRtol;
    const SensitivityResult r1 = ComputeSensitivities(sc, ps, loose);
    EXPECT_EQ(r0.replay_rtol, sc.simulation.rtol) << name;
    ASSERT_EQ(r1.replay_rtol, kGridRtol) << name << ": fell back";
    EXPECT_GT(r1.grid_rhs_evaluations, 0) << name;
    EXPECT_LT(r1.rhs_evaluations, r0.rhs_evaluations / 2) << name;
    int compared = 0;
    double worst = 0.0;
    for (const auto& lists : {std::make_pair(&r0.margins, &r1.margins), std::make_pair(&r0.events, &r1.events),
                              std::make_pair(&r0.end_state, &r1.end_state)}) {
      ASSERT_EQ(lists.first->size(), lists.second->size()) << name;
      for (std::size_t i = 0; i < lists.first->size(); ++i) {
        const OutputSensitivity& a = (*lists.first)[i];
        const OutputSensitivity& b = (*lists.second)[i];
        ASSERT_EQ(a.name, b.name);
        // The values are the exact run's whichever grid carried the sensitivities.
        EXPECT_EQ(a.value, b.value) << name << ": " << a.name;
        EXPECT_EQ(a.known, b.known) << name << ": " << a.name << ": " << a.note << " / " << b.note;
        if (!a.known || !b.known) continue;
        for (std::size_t k = 0; k < ps.size(); ++k) {
          const double g0 = a.gradient[k], g1 = b.gradient[k];
          if (!std::isfinite(g0) || !std::isfinite(g1)) {
            EXPECT_EQ(std::isfinite(g0), std::isfinite(g1)) << name << ": " << a.name << " by " << ps[k].key;
            continue;
          }
          ++compared;
          const double scale = std::max(std::abs(g0), std::abs(g1));
          if (scale > 1e-3) worst = std::max(worst, std::abs(g1 - g0) / scale);
          EXPECT_NEAR(g1, g0, kRelative * scale + kAbsolute) << name << ": " << a.name << " by " << ps[k].key;
        }
      }
    }
    EXPECT_GT(compared, 50) << name;
    std::printf("%-26s %4d gradients, worst relative difference (|g| > 1e-3) %.2g\n", name, compared, worst);
  }
}

TEST(ReplayGrid, ALooseRunWithAnotherEventSequenceFallsBackToTheExactRunsStepsWithAWarning) {
  // climbing.toml with steps up to 1 s: at rtol 1e-2 the loose run logs 13
  // events against the exact run's 14 (at the default max_step of 0.05 s even
  // rtol 0.3 keeps the sequence).
  Scenario sc = Example("climbing.toml");
  sc.simulation.max_step_s = 1.0;
  const std::vector<SensitivityParameter> ps = SomeKeys(sc);
  SensitivityOptions loose, exact;
  loose.replay_rtol = 1e-2;
  exact.replay_rtol = 0.0;
  const SensitivityResult r = ComputeSensitivities(sc, ps, loose);
  const SensitivityResult r0 = ComputeSensitivities(sc, ps, exact);
  EXPECT_EQ(r.replay_rtol, sc.simulation.rtol);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("another event sequence") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(r.warnings.size(), r0.warnings.size() + 1);
  // The fallback is the exact grid's replay, to the bit.
  ASSERT_EQ(r.margins.size(), r0.margins.size());
  for (std::size_t i = 0; i < r.margins.size(); ++i)
    for (std::size_t k = 0; k < ps.size(); ++k)
      if (std::isfinite(r0.margins[i].gradient[k])) EXPECT_EQ(r.margins[i].gradient[k], r0.margins[i].gradient[k]);
}

}  // namespace
}  // namespace stepsynth
