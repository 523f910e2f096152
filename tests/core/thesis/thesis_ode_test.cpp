// The thesis model's guard table (core/thesis/thesis_ode.hpp): complete,
// named, ordered, and a guard is the inactive constant where its mode
// condition fails.
#include "core/thesis/thesis_ode.hpp"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::thesis {
namespace {

TEST(ThesisGuards, EveryGuardHasANameAValueADirectionAndWhereItApplies) {
  std::set<std::string> names;
  std::set<int> priorities;
  int with_reset = 0;
  for (int i = 0; i < kGuards; ++i) {
    const GuardSpec& g = ThesisGuardTable()[i];
    EXPECT_EQ(g.id, i) << "the table is indexed by G";
    ASSERT_NE(g.name, nullptr) << i;
    EXPECT_TRUE(names.insert(g.name).second) << "duplicate name " << g.name;
    EXPECT_TRUE(priorities.insert(g.priority).second) << "duplicate priority " << g.name;
    EXPECT_NE(g.direction, GuardDirection::kNone) << g.name;
    EXPECT_NE(g.applies, nullptr) << g.name;
    EXPECT_NE(g.value, nullptr) << g.name;
    with_reset += g.reset != nullptr;
  }
  EXPECT_EQ(with_reset, 5) << "sign (two guards), contact, clamp, ground";
}

// Guards gives each guard's value where it applies and 1.0 elsewhere, in
// both phases, with compliant and rigid tyres, with and without the step.
TEST(ThesisGuards, AGuardIsOneWhereItsModeConditionFails) {
  for (bool compliance : {true, false}) {
    for (bool step : {true, false}) {
      Scenario s = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/thesis_final.toml");
      s.simulation.model = ModelFamily::kThesis;
      s.thesis.tire_compliance = compliance;
      s.thesis.step_geometry = step;
      const Params p = Params::From(s);
      const ThesisOde ode(s, p);
      for (bool pop_up : {false, true}) {
        Mode m;
        m.pop_up = pop_up, m.pop_theta = 0.2, m.contact = true;
        std::vector<double> y(kN, 0.01);
        y[kX] = 0.5, y[kTheta] = 0.1;
        std::vector<double> g(kGuards, 0.0);
        ode.Guards(m, 0.1, y.data(), g.data());
        int applied = 0;
        for (const GuardSpec& spec : ThesisGuardTable()) {
          if ((ode.*spec.applies)(m)) {
            ++applied;
            EXPECT_EQ(g[spec.id], (ode.*spec.value)(m, 0.1, y.data())) << spec.name;
          } else {
            EXPECT_EQ(g[spec.id], 1.0) << spec.name;
          }
        }
        EXPECT_GE(applied, 6);
      }
    }
  }
}

}  // namespace
}  // namespace stepsynth::thesis
