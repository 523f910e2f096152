// The example problem files start where their comments say: the local
// refinement of examples/problems/shortest_slider.toml starts from the
// climbing design of examples/climbing.toml, so its start point climbs.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "problems/problem_spec.hpp"

namespace stepsynth::problems {
namespace {

TEST(ExampleProblems, ShortestSliderStartsFromTheClimbingDesign) {
  const std::string examples = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/";
  const ProblemSpec spec = LoadProblemToml(examples + "problems/shortest_slider.toml", Question::kShortestSlider);
  const DesignSpace space = spec.Space();
  Scenario start = space.Apply(space.InitialPoint());
  start.simulation.sample_rate_hz = 0.0;
  const Result r = Simulate(start);
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.message;
  // The same drive as the climbing example, knot for knot.
  const Scenario climbing = LoadScenarioToml(examples + "climbing.toml");
  ASSERT_EQ(start.profile.knots().size(), climbing.profile.knots().size());
  for (std::size_t i = 0; i < climbing.profile.knots().size(); ++i) {
    EXPECT_NEAR(start.profile.knots()[i].time_s, climbing.profile.knots()[i].time_s, 1e-12) << i;
    EXPECT_NEAR(start.profile.knots()[i].accel_mps2, climbing.profile.knots()[i].accel_mps2, 1e-6) << i;
  }
}

TEST(ExampleProblems, EveryProblemFileLoadsWithTheQuestionItsNameAsks) {
  const std::filesystem::path dir = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / "problems";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    Question q;
    if (name.starts_with("shortest_slider") || name.starts_with("robust_shortest_slider")) q = Question::kShortestSlider;
    else if (name.starts_with("min_accel")) q = Question::kMinAccel;
    else if (name.starts_with("tallest_step")) q = Question::kTallestStep;
    else continue;  // designs files (compare*, ...) are read by `compare`
    EXPECT_NO_THROW(LoadProblemToml(entry.path(), q)) << name;
    ++loaded;
  }
  EXPECT_GE(loaded, 10);
}

}  // namespace
}  // namespace stepsynth::problems
