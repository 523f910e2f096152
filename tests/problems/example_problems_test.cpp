// The example problem files start where their comments say: the local
// refinement of examples/problems/shortest_slider.toml starts from the
// climbing design of examples/climbing.toml, so its start point climbs; the
// rear-drive problems of issue 25 start from the thesis's coasting experiment.
// A robust problem's search samples (built from its base scenario) fit the
// designs its variables make.
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "problems/robust_requirement.hpp"

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "problems/problem_spec.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::problems {
namespace {

/// The question a problem file's name asks (shortest_slider*, min_accel*,
/// tallest_step*); none for the designs files (compare*, ...).
std::optional<Question> QuestionOfProblemFile(const std::string& name) {
  if (name.starts_with("shortest_slider") || name.starts_with("robust_shortest_slider")) return Question::kShortestSlider;
  if (name.starts_with("min_accel")) return Question::kMinAccel;
  if (name.starts_with("tallest_step")) return Question::kTallestStep;
  return std::nullopt;
}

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

TEST(ExampleProblems, TheRearDriveProblemsStartFromTheThesisCoastingExperiment) {
  const std::string examples = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/";
  for (const char* name : {"shortest_slider_thesis_final.toml", "shortest_slider_thesis_final_triggered.toml"}) {
    const ProblemSpec spec = LoadProblemToml(examples + "problems/" + name, Question::kShortestSlider);
    EXPECT_EQ(spec.base.robot.drive, DriveLayout::kRear) << name;
    const DesignSpace space = spec.Space();
    Scenario start = space.Apply(space.InitialPoint());
    start.simulation.sample_rate_hz = 0.0;
    const Result r = Simulate(start);
    // docs/model.md, section 9: at the thesis's gap the coasting robot tips backward.
    EXPECT_EQ(r.outcome, Outcome::kFlippedBackward) << name << ": " << r.message;
    // The thesis's 3.65 m/s^2 and nothing stronger: the brake and the third level are 0.
    if (start.drive_phases.empty()) {
      ASSERT_EQ(start.profile.knots().size(), spec.base.profile.knots().size()) << name;
      for (const auto& k : start.profile.knots()) EXPECT_LE(std::abs(k.accel_mps2), 3.65 + 1e-9) << name;
    } else {
      ASSERT_EQ(start.drive_phases.size(), spec.base.drive_phases.size()) << name;
      for (const DrivePhase& ph : start.drive_phases)
        for (const auto& k : ph.level.knots()) EXPECT_LE(std::abs(k.accel_mps2), 3.65 + 1e-9) << name << " " << ph.name;
    }
  }
}

TEST(ExampleProblems, EveryRobustProblemsSearchSamplesFitTheDesignsItsVariablesMake) {
  // The robust search's samples carry one switch time and level per knot of
  // the profile they are drawn from (problems/robust_requirement.cpp); they
  // are drawn about a design the problem's variables make, so a base whose
  // profile has other knots (min_accel_thesis_final's five against the
  // template's seven: before, every sampled run threw and the search ran on
  // no samples) is no exception.
  const std::filesystem::path dir = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / "problems";
  int checked = 0;
  bool saw_other_knots = false;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::optional<Question> q = QuestionOfProblemFile(name);
    if (!q) continue;
    const ProblemSpec spec = LoadProblemToml(entry.path(), *q);
    if (!spec.robust.enabled()) continue;
    const DesignSpace space = spec.Space();
    const Scenario design = space.Apply(space.InitialPoint());
    saw_other_knots = saw_other_knots || design.profile.knots().size() != spec.base.profile.knots().size();
    const auto set = MakeSearchSamples(spec.robust, space);
    ASSERT_NE(set, nullptr) << name;
    std::vector<double> applied;
    set->space().AppliedValues(design, set->draws(0), applied);
    Scenario out;
    EXPECT_NO_THROW(set->space().Apply(design, applied, out)) << name;
    ++checked;
  }
  EXPECT_GE(checked, 5);
  EXPECT_TRUE(saw_other_knots) << "no problem whose base has other knots than its designs: the case is not covered";
}

TEST(ExampleProblems, EveryProblemFileLoadsWithTheQuestionItsNameAsks) {
  const std::filesystem::path dir = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / "problems";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::optional<Question> q = QuestionOfProblemFile(name);
    if (!q) continue;  // designs files (compare*, ...) are read by `compare`
    EXPECT_NO_THROW(LoadProblemToml(entry.path(), *q)) << name;
    ++loaded;
  }
  EXPECT_GE(loaded, 10);
}

}  // namespace
}  // namespace stepsynth::problems

namespace stepsynth::problems {
namespace {

/// The events of a run but its drive-phase switches.
std::vector<Event> ContactEvents(const Result& r) {
  std::vector<Event> out;
  for (const Event& e : r.events)
    if (e.kind != EventKind::kTrigger) out.push_back(e);
  return out;
}

// tallest_step_0.5g_five_phases.toml (issue 25, "more phases") holds the
// three-level template's designs at a second brake of 0: its initial point
// and tallest_step_0.5g.toml's are the same drive (the same levels, switched
// at the same instants), so the two runs have the same contact events.
TEST(ExampleProblems, TheFivePhaseTallestStepStartsFromTheTemplatesDesign) {
  const std::string problems = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/";
  const ProblemSpec five = LoadProblemToml(problems + "tallest_step_0.5g_five_phases.toml", Question::kTallestStep);
  const ProblemSpec three = LoadProblemToml(problems + "tallest_step_0.5g.toml", Question::kTallestStep);
  ASSERT_EQ(five.Space().free().size(), three.Space().free().size() + 2) << "a level and a duration more";
  Scenario a = five.Space().Apply(five.Space().InitialPoint());
  Scenario b = three.Space().Apply(three.Space().InitialPoint());
  a.simulation.sample_rate_hz = b.simulation.sample_rate_hz = 0.0;
  ASSERT_EQ(a.drive_phases.size(), 5u);
  const Result ra = Simulate(a), rb = Simulate(b);
  EXPECT_EQ(ra.outcome, rb.outcome) << ra.message << " / " << rb.message;
  const std::vector<Event> ea = ContactEvents(ra), eb = ContactEvents(rb);
  EXPECT_GE(ea.size(), 2u) << "a run with contact events to compare";
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ToString(ea[i]), ToString(eb[i])) << i;
    EXPECT_NEAR(ea[i].t_s, eb[i].t_s, 1e-6) << ToString(ea[i]);
  }
}

}  // namespace
}  // namespace stepsynth::problems
