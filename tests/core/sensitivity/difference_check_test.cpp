// Every example scenario's sensitivities against central differences of
// whole runs (core/sensitivity/difference_check.hpp), and the guard and reset
// types those runs cross: each is differentiated through on some example.
#include "core/sensitivity/difference_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sensitivity/run_recording.hpp"
#include "tests/core/sensitivity/sensitivity_check.hpp"

namespace stepsynth {
namespace {
using testing::Key;

/// Every stable comparison agrees to 2e-3 relative plus 1e-4 SI per SI
/// (DifferenceCheck::Agrees). The absolute part is for derivatives that are 0
/// by a symmetry and come out as a cancellation: with a range trigger, moving
/// the step shifts the whole climb in time, so a margin's derivative is
/// S + rate * dt/dp of two terms of some 10 to 50 SI, which cancel to about
/// 1e-6 of their size (measured on optimum_0.5g_triggered: 5e-5 rad/m).
constexpr double kTolerance = 2e-3, kAbsolute = 1e-4;

std::vector<SensitivityParameter> CoreKeys(const Scenario& sc) {
  return {
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; }),
      Key("slider.rest", sc, [](Scenario& s) { return &s.slider.rest_m; }),
      Key("slider.height", sc, [](Scenario& s) { return &s.slider.height_m; }),
      Key("step.gap", sc, [](Scenario& s) { return &s.step.gap_m; }),
      Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
      Key("profile.start_speed", sc, [](Scenario& s) { return &s.start_speed_mps; }),
      Key("robot.mass", sc, [](Scenario& s) { return &s.robot.mass_kg; }),
      Key("robot.cog_x", sc, [](Scenario& s) { return &s.robot.cog_x_m; }),
  };
}

TEST(DifferenceCheck, EveryExamplesGradientsMatchCentralDifferencesOfWholeRuns) {
  std::set<std::string> crossed;  // guard names whose roots the checked runs differentiate through
  long checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(STEPSYNTH_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    Scenario sc = LoadScenarioToml(entry.path());
    if (sc.simulation.model != ModelFamily::kRigid) continue;
    // Tight tolerances, so the differences of whole runs are precise enough to judge by.
    sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13, sc.simulation.sample_rate_hz = 0;
    const std::vector<SensitivityParameter> ps = CoreKeys(sc);
    const SensitivityResult r = ComputeSensitivities(sc, ps);
    const std::vector<DifferenceCheck> checks = CheckAgainstDifferences(sc, ps, r, 1e-5);
    std::vector<double> errors;
    for (const DifferenceCheck& c : checks) {
      if (!c.stable) continue;
      if (std::isfinite(c.RelativeError())) errors.push_back(c.RelativeError());
      ++checked;
      EXPECT_TRUE(c.Agrees(kTolerance, kAbsolute)) << entry.path().filename() << ": " << c.output << " by " << c.key
                                               << ": gradient " << c.gradient << ", difference " << *c.difference
                                               << " (+- " << c.spread << ")";
    }
    ASSERT_FALSE(errors.empty()) << entry.path().filename();
    std::sort(errors.begin(), errors.end());
    std::printf("%-32s %3zu stable comparisons, relative error median %.2g, worst %.2g\n",
                entry.path().filename().c_str(), errors.size(), errors[errors.size() / 2], errors.back());
    RigidRun run(sc);
    RunRecording rec;
    RecordRun(run, rec);
    for (const RecordedNode& n : rec.nodes)
      for (int i = 0; i < static_cast<int>(n.fired.size()); ++i)
        if (n.fired[i] != 0) crossed.insert(RigidGuardTable()[i].name);
  }
  EXPECT_GT(checked, 500);
  std::string names;
  for (const std::string& n : crossed) names += n + " ";
  std::printf("guards crossed: %s\n", names.c_str());
  // The guard/reset types the examples cross (each a reset the replay
  // differentiates through): impacts on the ground, the top, the corner and
  // the face, lift-offs, stop impacts, the Coulomb rail, the riser line, the
  // extrema and clearance minima, the brake hold, the trigger.
  for (const char* g : {"front_load", "rear_load", "front_step", "rear_step", "front_ground", "rear_ground",
                        "front_cross", "rear_cross", "rear_clearance_min", "front_clearance_min", "theta_extremum", "delta_extremum", "rail_reversal",
                        "drive_trigger", "front_stop_hit", "stall", "nose", "step_roll_over", "foot_ground_lift", "foot_face_release"})
    EXPECT_TRUE(crossed.count(g)) << g;
}

// The drive's speed servo (drivetrain.servo_time_constant, docs/model.md
// section 10): its torque reads time through the reference speed, so the
// sensitivities difference the moved runs' right-hand sides (no chain rule
// through u(t)); the gradients still match whole runs.
TEST(DifferenceCheck, WithTheSpeedServoTheGradientsMatchCentralDifferencesToo) {
  long checked = 0;
  for (const char* name : {"climbing.toml", "thesis_final.toml"}) {
    Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR "/examples/") + name);
    sc.drivetrain.servo_time_constant_s = 0.005;
    sc.simulation.rtol = 1e-11, sc.simulation.atol = 1e-13, sc.simulation.sample_rate_hz = 0;
    const std::vector<SensitivityParameter> ps = CoreKeys(sc);
    const SensitivityResult r = ComputeSensitivities(sc, ps);
    int stable = 0;
    for (const DifferenceCheck& c : CheckAgainstDifferences(sc, ps, r, 1e-5)) {
      if (!c.stable) continue;
      ++stable, ++checked;
      EXPECT_TRUE(c.Agrees(kTolerance, kAbsolute)) << name << ": " << c.output << " by " << c.key << ": gradient "
                                               << c.gradient << ", difference " << *c.difference << " (+- "
                                               << c.spread << ")";
    }
    std::printf("%-20s with a 5 ms servo: %d stable comparisons\n", name, stable);
  }
  EXPECT_GT(checked, 100);
}

TEST(DifferenceCheck, AKeyWhoseStepChangesTheEventSequenceIsReportedNotDifferenced) {
  // climbing.toml's rocking landings on the top: 1e-4 of the slider's mass
  // takes one landing away on one side (the Zeno rule ends the rocking sooner).
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.simulation.rtol = 1e-10, sc.simulation.atol = 1e-12, sc.simulation.sample_rate_hz = 0;
  const std::vector<SensitivityParameter> ps = {Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; })};
  const SensitivityResult r = ComputeSensitivities(sc, ps);
  const std::vector<DifferenceCheck> checks = CheckAgainstDifferences(sc, ps, r, 1e-4);
  ASSERT_FALSE(checks.empty());
  for (const DifferenceCheck& c : checks) {
    EXPECT_FALSE(c.difference.has_value()) << c.output;
    EXPECT_FALSE(c.stable) << c.output;
    EXPECT_TRUE(std::isfinite(c.gradient)) << c.output;  // the derivative of the nominal sequence stays
  }
}

}  // namespace
}  // namespace stepsynth
