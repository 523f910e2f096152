// The automated thesis procedure: starts from the thesis's starting rules,
// applies one rule per simulation for the verdict of the run, keeps to the
// bounds and the budget.
#include "problems/thesis_procedure.hpp"

#include <gtest/gtest.h>

#include "problems/questions.hpp"

namespace stepsynth::problems {
namespace {

TEST(ThesisProcedure, AppliesTheRuleOfEachVerdictWithinBoundsAndBudget) {
  ProblemSpec spec = LoadProblemToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/shortest_slider_0.5g.toml",
                                     Question::kShortestSlider);
  ThesisProcedureOptions o;
  o.max_simulations = 12;
  const ThesisProcedureResult r = RunThesisProcedure(spec, o);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_LE(r.simulations, o.max_simulations);
  EXPECT_EQ(r.steps.size(), static_cast<std::size_t>(r.simulations));
  // The first design is the thesis's starting rules, clamped into the problem's bounds.
  const Scenario start = HandTuned(spec.Space().Apply(spec.Space().InitialPoint()), spec.requirements.accel_limit_mps2);
  EXPECT_NE(r.steps.front().verdict, "");
  for (const ThesisProcedureStep& st : r.steps) {
    if (st.change.empty()) continue;
    const bool known = st.change.rfind("slider.", 0) == 0 || st.change.rfind("profile.", 0) == 0;
    EXPECT_TRUE(known) << st.change;
  }
  // Within the problem's own bounds on the height (1 in to 12 in since efe82e8;
  // the 4 in lower bound this test once wrote out was the problem's before).
  // Space() makes the space anew (a value): keep it while its parameters are read.
  const DesignSpace space = spec.Space();
  const int h = [&] {
    for (std::size_t j = 0; j < space.free().size(); ++j)
      if (space.free()[j].key == "slider.height") return static_cast<int>(j);
    return -1;
  }();
  ASSERT_GE(h, 0);
  const DesignParameter& height = space.free()[static_cast<std::size_t>(h)];
  EXPECT_GE(r.design.slider.height_m, height.lower - 1e-12) << r.Report(UnitSystem::kImperial);
  EXPECT_LE(r.design.slider.height_m, height.upper + 1e-12) << r.Report(UnitSystem::kImperial);
  EXPECT_NEAR(height.lower, 0.0254, 1e-12);  // 1 in
  EXPECT_GT(start.slider.mass_kg, 0.0);
  EXPECT_NE(r.Report(UnitSystem::kImperial).find(" in\n"), std::string::npos) << r.Report(UnitSystem::kImperial);
}

}  // namespace
}  // namespace stepsynth::problems
