// requirements.success_probability: the problem file's robust requirement,
// its surrogate constraint and its verification on fresh samples.
#include "problems/robust_requirement.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "problems/climb_problem.hpp"
#include "problems/problem_spec.hpp"
#include "problems/questions.hpp"

namespace stepsynth::problems {
namespace {

namespace fs = std::filesystem;

fs::path WriteProblem(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "stepsynth_robust_requirement_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << "base = \"" << STEPSYNTH_SOURCE_DIR << "/examples/climbing.toml\"\n" << body;
  return p;
}

const std::string kVariables = R"(
[variables]
"slider.height" = ["8 in", "12 in"]
)";

TEST(RobustRequirement, IsOnByDefaultAndProbabilityZeroTurnsItOff) {
  const ProblemSpec on = LoadProblemToml(WriteProblem("default.toml", kVariables), Question::kShortestSlider);
  EXPECT_TRUE(on.robust.enabled());
  EXPECT_DOUBLE_EQ(on.robust.success_probability, 0.95);
  EXPECT_NE(MakeSearchSamples(on.robust, on.Space()), nullptr);
  const ProblemSpec off =
      LoadProblemToml(WriteProblem("off.toml", "[requirements]\nsuccess_probability = 0\n" + kVariables), Question::kShortestSlider);
  EXPECT_FALSE(off.robust.enabled());
  EXPECT_EQ(MakeSearchSamples(off.robust, off.Space()), nullptr);
}

TEST(RobustRequirement, ProbabilityOutsideTheHalfOpenUnitIntervalIsAnError) {
  for (const char* p : {"1", "1.5", "-0.1", "nan"}) {
    const fs::path file = WriteProblem("bad.toml", std::string("[requirements]\nsuccess_probability = ") + p + "\n" + kVariables);
    try {
      LoadProblemToml(file, Question::kShortestSlider);
      ADD_FAILURE() << "accepted success_probability = " << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("requirements.success_probability"), std::string::npos) << e.what();
    }
  }
}

TEST(RobustRequirement, SampledClimbsCountByTheFrontWheelsClearanceUnlessTheProblemSaysOtherwise) {
  const ProblemSpec by_default = LoadProblemToml(WriteProblem("count.toml", kVariables), Question::kShortestSlider);
  EXPECT_DOUBLE_EQ(by_default.robust.counting.min_front_clearance_m, -0.002);
  EXPECT_FALSE(std::isfinite(by_default.robust.counting.min_climb_margin_m));
  const ProblemSpec both = LoadProblemToml(
      WriteProblem("count2.toml", "[requirements]\nrobust_front_clearance = \"-5 mm\"\nrobust_climb_margin = \"1 mm\"\n" + kVariables),
      Question::kShortestSlider);
  EXPECT_DOUBLE_EQ(both.robust.counting.min_front_clearance_m, -0.005);
  EXPECT_DOUBLE_EQ(both.robust.counting.min_climb_margin_m, 0.001);
  EXPECT_EQ(both.robust.counting.Describe(), "climb margin >= +1.00 mm and front clearance >= -5.00 mm");
  try {
    LoadProblemToml(WriteProblem("count3.toml", "[requirements]\nrobust_front_clearance = \"2 m\"\n" + kVariables),
                    Question::kShortestSlider);
    ADD_FAILURE() << "accepted robust_front_clearance = 2 m";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("requirements.robust_front_clearance"), std::string::npos) << e.what();
  }
}

TEST(RobustRequirement, AProblemsUncertaintyTableReplacesTheDefaultSet) {
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("own.toml", "[uncertainty]\n\"step.gap\" = { uniform = [\"-5 mm\", \"5 mm\"] }\n" + kVariables),
      Question::kShortestSlider);
  EXPECT_TRUE(spec.robust.uncertainty_from_file);
  const robust::SampleSpace space(spec.base, spec.robust.uncertainty);
  ASSERT_EQ(space.parameters().size(), 1u);
  EXPECT_EQ(space.parameters()[0].name, "step.gap");
}

TEST(RobustRequirement, AnUncertaintyTableOfANominalProblemIsAnError) {
  const fs::path file = WriteProblem("orphan.toml", "[requirements]\nsuccess_probability = 0\n"
                                                    "[uncertainty]\n\"step.gap\" = { uniform = [\"-5 mm\", \"5 mm\"] }\n" +
                                                        kVariables);
  EXPECT_THROW(LoadProblemToml(file, Question::kShortestSlider), std::invalid_argument);
}

TEST(RobustRequirement, ASuccessProbabilityConstraintIsAddedFromTheQuantileOverTheSearchSamples) {
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("on.toml", "[requirements]\nsuccess_probability = 0.9\nrobust_samples = 16\n" + kVariables),
      Question::kShortestSlider);
  ASSERT_TRUE(spec.robust.enabled());
  ClimbProblem nominal(spec.Space(), spec.objective, spec.requirements);
  ClimbProblem robust(spec.Space(), spec.objective, spec.requirements);
  const auto samples = MakeSearchSamples(spec.robust, spec.Space());
  ASSERT_NE(samples, nullptr);
  EXPECT_EQ(samples->size(), 16);
  robust.SetRobustSamples(samples, 0.9);
  const std::vector<double> x{spec.base.slider.height_m};
  const Scenario design = robust.space().Apply(x);
  ASSERT_TRUE(Simulate(design).Climbed()) << "the example must climb nominally for this test";
  const optimize::Evaluation e_nominal = nominal.Evaluate(x);
  const optimize::Evaluation e_robust = robust.Evaluate(x);
  ASSERT_TRUE(e_robust.ok) << e_robust.message;
  robust::RobustMarginOptions options;
  options.success_probability = 0.9;
  const robust::RobustMargin m = robust::RobustClimbMargin(design, *samples, options);
  // One more constraint, last, named success_probability; the others are the nominal run's.
  ASSERT_EQ(e_robust.constraints.size(), e_nominal.constraints.size() + 1);
  EXPECT_EQ(robust.ConstraintNames().back(), "success_probability");
  EXPECT_NEAR(e_robust.constraints.back(), RobustProbabilityConstraint(m, 0.9), 1e-12);
  for (std::size_t i = 0; i < e_nominal.constraints.size(); ++i)
    EXPECT_EQ(e_robust.constraints[i], e_nominal.constraints[i]) << i;
  // The example is fragile: under this scatter it climbs in far fewer than 90 %
  // of the samples, so the requirement is violated.
  EXPECT_LT(m.probability, 0.9);
  EXPECT_LT(e_robust.constraints.back(), 0.0);
}

TEST(RobustRequirement, TheConstraintIsFeasibleExactlyWhenEnoughSamplesClimb) {
  // 100 samples at P = 0.95: 95 climbing samples are enough whatever the
  // quantile says (deep corner climbs score just above 0, a failure's weight
  // in the smoothed quantile is never 0), 94 are not however good the rest.
  robust::RobustMargin at, below;
  at.samples = below.samples = 100;
  at.climbed = 95;
  at.quantile_score_m = -1e-9;
  below.climbed = 94;
  below.quantile_score_m = 0.05;
  EXPECT_GE(RobustProbabilityConstraint(at, 0.95), 0.0);
  EXPECT_LT(RobustProbabilityConstraint(below, 0.95), 0.0);
}

TEST(RobustRequirement, TheConstraintRisesWithEveryClimbingSampleAndWithTheQuantileBetween) {
  robust::RobustMargin few, more;
  few.samples = more.samples = 64;
  few.quantile_score_m = more.quantile_score_m = -0.001;
  few.climbed = 20;
  more.climbed = 21;
  EXPECT_NEAR(RobustProbabilityConstraint(more, 0.95) - RobustProbabilityConstraint(few, 0.95), 1.0 / 64, 1e-12);
  robust::RobustMargin deeper = few;
  deeper.quantile_score_m = -0.0005;  // same count, its quantile sample fails less deeply
  EXPECT_GT(RobustProbabilityConstraint(deeper, 0.95), RobustProbabilityConstraint(few, 0.95));
  EXPECT_LT(RobustProbabilityConstraint(deeper, 0.95), RobustProbabilityConstraint(more, 0.95));
}

TEST(RobustRequirement, ADesignThatFailsNominallyCountsAsClimbingInNoSample) {
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("fail.toml", "[requirements]\nsuccess_probability = 0.9\nrobust_samples = 8\n"
                                "[variables]\n\"slider.height\" = [\"1 in\", \"12 in\"]\n"),
      Question::kShortestSlider);
  ClimbProblem robust(spec.Space(), spec.objective, spec.requirements);
  robust.SetRobustSamples(MakeSearchSamples(spec.robust, spec.Space()), 0.9);
  const std::vector<double> x{0.0254};  // 1 in: too low a slider for the example to climb (4 in climbs since issue 26)
  ASSERT_FALSE(Simulate(robust.space().Apply(x)).Climbed()) << "this test needs a design that fails nominally";
  const optimize::Evaluation e = robust.Evaluate(x);
  ASSERT_TRUE(e.ok) << e.message;
  robust::RobustMargin none;
  none.quantile_score_m = -0.001;
  none.samples = 8;
  EXPECT_NEAR(e.constraints.back(), RobustProbabilityConstraint(none, 0.9), 1e-12);
}

TEST(RobustRequirement, AnInfeasibleAnswerIsNeverVerifiedAndSaysItsFreshSampleProbability) {
  // The climbing example climbs nominally (its re-simulation passes) but in
  // about a fifth of the samples: P >= 0.99 cannot be met by its height alone.
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("unmet.toml", "[requirements]\nclimb_margin = \"0 mm\"\naccel_limit = \"0.7 g\"\nbrake_limit = \"0.7 g\"\n"
                                 "traction = false\nsuccess_probability = 0.99\nrobust_samples = 8\n"
                                 "verification_samples = 100\n"
                                 "[variables]\n\"slider.height\" = [\"9.7 in\", \"9.8 in\", \"9.743 in\"]\n"
                                 "[solver]\nstrategy = \"backend\"\nalgorithm = \"LN_COBYLA\"\nmax_evaluations = 3\n"
                                 "confirm_with_mujoco = false\n"),
      Question::kShortestSlider);
  const Answer a = SolveProblem(spec);
  ASSERT_FALSE(a.summary.feasible) << a.summary.FullReport();
  EXPECT_EQ(a.summary.worst_constraint_name, "success_probability");
  ASSERT_TRUE(a.result.Climbed()) << "this test needs an answer that climbs nominally";
  EXPECT_FALSE(a.verified);
  EXPECT_EQ(a.unverified, Unverified::kInfeasible);
  ASSERT_TRUE(a.robust.has_value());
  EXPECT_EQ(a.robust->samples, 100);
  EXPECT_LT(a.robust->probability, 0.99);
  EXPECT_NE(a.verdict.find("fresh samples"), std::string::npos) << a.verdict;
  EXPECT_EQ(AnswerToJson(a).at("verified"), false);
}

TEST(RobustRequirement, AShortfallJustBelowTheRequirementDoesNotReadAsMeetingIt) {
  // 1899 of 2000 is 0.9495: one decimal would print "95.0 %, below the
  // required 95.0 %"; the count and two decimals say how far short it is.
  RobustRequirement req;
  req.success_probability = 0.95;
  robust::RobustMargin m;
  m.samples = 2000, m.climbed = 1899, m.probability = 0.9495, m.wilson95 = {0.939, 0.958};
  const std::string s = RigidShortfall(req, m);
  EXPECT_NE(s.find("1899 of 2000 fresh samples (94.95 %"), std::string::npos) << s;
  EXPECT_NE(s.find("below the required 95.0 %"), std::string::npos) << s;
  m.climbed = 1900, m.probability = 0.95;
  EXPECT_EQ(RigidShortfall(req, m), "");
}

TEST(RobustRequirement, TheSecondEngineRunsTheFirstFreshSamplesBesideTheRigidModel) {
  ProblemSpec spec = LoadProblemToml(
      WriteProblem("engine.toml", "[requirements]\nclimb_margin = \"0 mm\"\naccel_limit = \"0.7 g\"\nbrake_limit = \"0.7 g\"\n"
                                  "traction = false\nsuccess_probability = 0.99\nrobust_samples = 8\n"
                                  "verification_samples = 100\nmujoco_samples = 5\n"
                                  "[variables]\n\"slider.height\" = [\"9.7 in\", \"9.8 in\", \"9.743 in\"]\n"
                                  "[solver]\nstrategy = \"backend\"\nalgorithm = \"LN_COBYLA\"\nmax_evaluations = 3\n"),
      Question::kShortestSlider);
  EXPECT_EQ(spec.robust.engine_samples, 5);
  int runs = 0;
  spec.confirm.engine = [&runs](const Scenario&) {
    ++runs;
    SecondOpinion o;
    o.engine = "fake engine";
    o.outcome = Outcome::kClimbed;
    return o;
  };
  const Answer a = SolveProblem(spec);
  ASSERT_TRUE(a.result.Climbed());
  ASSERT_TRUE(a.robust_engine.has_value());
  EXPECT_EQ(a.robust_engine->engine, "fake engine");
  EXPECT_EQ(a.robust_engine->samples, 5);
  EXPECT_EQ(a.robust_engine->both_climbed + a.robust_engine->engine_only, 5);  // the fake always climbs
  EXPECT_EQ(runs, 1 + 5);  // the nominal answer, then the five samples
  EXPECT_NE(a.verdict.find("fake engine climbs in 5 of the first 5"), std::string::npos) << a.verdict;
  EXPECT_EQ(AnswerToJson(a).at("robust").at("mujoco_check").at("samples"), 5);
}

TEST(RobustRequirement, VerificationUsesAFreshLargerSampleSet) {
  RobustRequirement req;
  req.success_probability = 0.95;
  req.verification_samples = 200;
  req.seed = 7;
  const Scenario design = LoadScenarioToml(fs::path(STEPSYNTH_SOURCE_DIR) / "examples/climbing.toml");
  const robust::RobustMargin m = VerifyRobust(req, design);
  EXPECT_EQ(m.samples, 200);
  EXPECT_GE(m.probability, m.wilson95.first);
  EXPECT_LE(m.probability, m.wilson95.second);
  EXPECT_EQ(m.climbed, static_cast<long>(m.probability * 200 + 0.5));
}

}  // namespace
}  // namespace stepsynth::problems
