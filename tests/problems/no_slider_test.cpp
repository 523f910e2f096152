// `--no-slider` (problems/no_slider.hpp): the robot without its slider, for
// the slider's worth: the scenario's slider locked with a negligible mass, no
// slider variable in the design space, and the questions that need a slider
// rejected with an error that says why.
#include "problems/no_slider.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth::problems {
namespace {

ProblemSpec Example(const std::string& name, Question q) {
  return LoadProblemToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/" + name, q);
}

std::string LockError(ProblemSpec spec) {
  try {
    LockSlider(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NoSlider, TheDesignSpaceLosesTheSlidersVariablesAndKeepsTheRest) {
  ProblemSpec spec = Example("tallest_step_0.5g.toml", Question::kTallestStep);
  std::vector<std::string> kept;
  const DesignSpace with_slider = spec.Space();
  for (const DesignParameter& p : with_slider.free())
    if (!IsSliderParameter(p.key)) kept.push_back(p.key);
  ASSERT_LT(kept.size(), with_slider.free().size()) << "the example has no free slider variable to remove";
  LockSlider(spec);
  std::vector<std::string> free;
  const DesignSpace without = spec.Space();
  for (const DesignParameter& p : without.free()) free.push_back(p.key);
  EXPECT_EQ(free, kept);
  for (const DesignParameter& p : spec.parameters) EXPECT_FALSE(IsSliderParameter(p.key)) << p.key;
  EXPECT_NE(spec.name.find("[no slider]"), std::string::npos) << spec.name;
}

TEST(NoSlider, TheScenarioLocksTheSliderAtRestWithANegligibleMass) {
  ProblemSpec spec = Example("tallest_step_0.5g.toml", Question::kTallestStep);
  spec.base.initial.delta_m = 0.01;  // a slider displaced on its rail is put back at rest
  LockSlider(spec);
  const Scenario design = spec.Space().Apply(spec.Space().InitialPoint());
  EXPECT_TRUE(design.slider.locked);
  EXPECT_EQ(design.slider.mass_kg, kLockedSliderMassShare * design.robot.mass_kg);
  EXPECT_EQ(design.initial.delta_m, 0.0);
  EXPECT_NO_THROW(Validate(design));
  // Welded: the slider never moves on its rail, whatever the run does.
  const Result r = Simulate(design);
  ASSERT_FALSE(r.trajectory.empty());
  for (const Sample& s : r.trajectory) ASSERT_EQ(s.delta_m, 0.0) << "at t = " << s.t_s;
}

TEST(NoSlider, ShortestSliderAndAProblemOfSliderVariablesAloneAreRejected) {
  const std::string shortest = LockError(Example("shortest_slider_0.5g.toml", Question::kShortestSlider));
  EXPECT_NE(shortest.find("--no-slider: shortest-slider minimises slider.height"), std::string::npos) << shortest;
  ProblemSpec only_slider = Example("tallest_step_0.5g.toml", Question::kMinAccel);
  std::erase_if(only_slider.parameters, [](const DesignParameter& p) { return !IsSliderParameter(p.key); });
  const std::string none_left = LockError(only_slider);
  EXPECT_NE(none_left.find("has no free variable but the slider's"), std::string::npos) << none_left;
  EXPECT_EQ(LockError(Example("min_accel.toml", Question::kMinAccel)), "");
}

}  // namespace
}  // namespace stepsynth::problems
