// Specification of the design questions: the problem over simulations, its
// files, verification, infeasibility reporting, and both back-ends against a
// dense grid search on a two-variable slice of the real problem.
#include "problems/questions.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include <algorithm>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "tests/core/test_scenarios.hpp"
#include "io/units.hpp"

namespace stepsynth::problems {
namespace {


Requirements ClimberLimits() {
  Requirements req;
  req.climb_margin_m = 0.002;
  req.accel_limit_mps2 = req.brake_limit_mps2 = 0.7 * kStandardGravity;
  return req;
}

/// Slider height and start gap free, everything else the climbing design.
ProblemSpec HeightGapSlice() {
  ProblemSpec spec;
  spec.name = "height/gap slice";
  spec.base = testing::Climber();
  spec.parameters = {{"slider.height", 0.20, 0.28, 0.2475}, {"step.gap", 0.33, 0.45, 0.3825}};
  spec.requirements = ClimberLimits();
  spec.objective = Objective::kSliderHeight;
  spec.solver.progress = false;
  spec.strategy = Strategy::kBackend;  // these tests are of the back-ends; tests/problems/synthesis_test.cpp of the default
  spec.confirm.required = false;  // the rigid search; MuJoCo's confirmation is tested with fake engines below
  spec.robust.success_probability = 0.0;  // the nominal question
  return spec;
}

bool Feasible(const optimize::Evaluation& e) {
  if (!e.ok) return false;
  for (double c : e.constraints)
    if (c < 0) return false;
  return true;
}

TEST(DesignSpace, AppliesFreeAndFixedParametersAndTheFourLevelProfile) {
  std::vector<DesignParameter> ps = {{"slider.height", 0.1, 0.3, 0.2},   {"slider.mass", 1.0, 1.0, 1.0},
                                     {"profile.accel", 0, 5, 4},         {"profile.accel_time", 0.1, 0.5, 0.3},
                                     {"profile.brake", 3, 3, 3},         {"profile.brake_time", 0.2, 0.2, 0.2},
                                     {"profile.after", -1, 1, 0.5},    {"profile.after_time", 0.4, 0.4, 0.4}};
  const DesignSpace space(testing::ThesisFinal(), ps, RailRule{0.4});
  ASSERT_EQ(space.free().size(), 4u);
  const Scenario sc = space.Apply({0.25, 4.5, 0.3, 0.5});
  EXPECT_DOUBLE_EQ(sc.slider.height_m, 0.25);
  EXPECT_DOUBLE_EQ(sc.slider.mass_kg, 1.0);
  EXPECT_DOUBLE_EQ(sc.profile.Acceleration(0.1), 4.5);
  EXPECT_DOUBLE_EQ(sc.profile.Acceleration(0.4), -3.0);
  EXPECT_DOUBLE_EQ(sc.profile.Acceleration(0.7), 0.5);
  EXPECT_DOUBLE_EQ(sc.profile.Acceleration(2.0), 0.0);
  EXPECT_DOUBLE_EQ(sc.slider.rail_max_m - sc.slider.rail_min_m, 0.4);
  EXPECT_NEAR(space.ProfileAt({0.25, 4.5, 0.3, 0.5}).PeakAbs(), 4.5, 1e-12);
}

// One list of profile keys: a problem file's four-level profile is the
// scenario template with after_time, key for key, knot for knot.
TEST(DesignSpace, TheFourLevelProfileIsTheScenarioTemplateWithTheSameKeys) {
  ASSERT_EQ(ProfileParameterKeys().size(), 6u);
  for (const std::string& key : ProfileParameterKeys()) {
    const ParameterInfo* info = FindParameter(key);
    ASSERT_NE(info, nullptr) << key;
    EXPECT_NE(info->level, nullptr) << key;
  }
  const FourLevelProfile four{3.0, 0.3, 4.0, 0.2, 1.5, 0.25};
  const std::string path = ::testing::TempDir() + "/four_level_template.toml";
  std::string text;
  {
    std::ifstream in(STEPSYNTH_SOURCE_DIR "/examples/thesis_final.toml");
    for (std::string line; std::getline(in, line);) text += line + "\n";
  }
  const std::size_t at = text.find("[profile]");
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = text.find("\n[", at + 1);
  text.replace(at, end == std::string::npos ? std::string::npos : end - at,
               "[profile]\naccel = 3.0\naccel_time = 0.3\nbrake = 4.0\nbrake_time = 0.2\nafter = 1.5\n"
               "after_time = 0.25\n");
  std::ofstream(path) << text;
  const AccelerationProfile from_scenario = LoadScenarioToml(path).profile;
  const AccelerationProfile from_problem = four.ToProfile();
  ASSERT_EQ(from_scenario.knots().size(), from_problem.knots().size());
  for (std::size_t i = 0; i < from_problem.knots().size(); ++i) {
    EXPECT_EQ(from_scenario.knots()[i].time_s, from_problem.knots()[i].time_s) << i;
    EXPECT_EQ(from_scenario.knots()[i].accel_mps2, from_problem.knots()[i].accel_mps2) << i;
  }
  EXPECT_EQ(from_problem.knots().back().accel_mps2, 0.0) << "then coast";
}

TEST(ClimbProblem, TheClimbingDesignIsFeasibleAndTheThesisDesignIsNot) {
  const ProblemSpec spec = HeightGapSlice();
  const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  EXPECT_TRUE(Feasible(problem.Evaluate({0.2475, 0.3825})));
  EXPECT_EQ(problem.ConstraintNames().front(), "climbed");
  const optimize::Evaluation low = problem.Evaluate({0.20, 0.3825});
  EXPECT_FALSE(Feasible(low));
  EXPECT_DOUBLE_EQ(problem.Evaluate({0.21, 0.4}).objective, 0.21);
}

TEST(Verify, ReSimulatesAtTighterTolerances) {
  Result verification;
  std::string why;
  EXPECT_TRUE(Verify(testing::Climber(), ClimberLimits(), &verification, &why)) << why;
  EXPECT_EQ(verification.outcome, Outcome::kClimbed);
  EXPECT_FALSE(Verify(testing::ThesisFinal(), ClimberLimits(), &verification, &why));
  EXPECT_NE(why.find("outcome"), std::string::npos);
}

TEST(Verify, UsesCvodeWhateverIntegratorTheSearchUsed) {
  Scenario dopri = testing::Climber();
  dopri.simulation.integrator = IntegratorKind::kDopri5;
  Result verification;
  std::string why;
  ASSERT_TRUE(Verify(dopri, ClimberLimits(), &verification, &why)) << why;
  Result reference;
  ASSERT_TRUE(Verify(testing::Climber(), ClimberLimits(), &reference, &why)) << why;
  EXPECT_EQ(verification.solver.rhs_evals, reference.solver.rhs_evals);  // the same CVODE run
  EXPECT_EQ(verification.end_time_s, reference.end_time_s);
}

TEST(ClimbProblem, SearchRunsUseTheSearchIntegrator) {
  const ProblemSpec spec = HeightGapSlice();
  ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  const std::vector<double> x = {0.2475, 0.3825};
  EXPECT_EQ(problem.SearchScenario(x).simulation.integrator, spec.base.simulation.integrator);
  problem.SetSearchIntegrator(IntegratorKind::kDopri5);
  EXPECT_EQ(problem.SearchScenario(x).simulation.integrator, IntegratorKind::kDopri5);
  // DOPRI5 gives CVODE's verdict on the climbing design, so the search sees it feasible.
  EXPECT_TRUE(Feasible(problem.Evaluate(x)));
}

class BackendsOnASliceOfTheRealProblem : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Dense grid: the lowest feasible slider height over the slice.
    const ProblemSpec spec = HeightGapSlice();
    const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
    grid_best_ = INFINITY;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 30; ++j) {
        const std::vector<double> x = {0.20 + 0.08 * i / 40, 0.33 + 0.12 * j / 30};
        if (!Feasible(problem.Evaluate(x))) continue;
        if (x[0] < grid_best_) grid_best_ = x[0];
        if (!(x[0] <= grid_worst_[0])) grid_worst_ = x;
      }
  }
  static double grid_best_;
  static std::vector<double> grid_worst_;  ///< the feasible grid point with the tallest slider
};
double BackendsOnASliceOfTheRealProblem::grid_best_ = INFINITY;
std::vector<double> BackendsOnASliceOfTheRealProblem::grid_worst_ = {-INFINITY, 0.0};

TEST_F(BackendsOnASliceOfTheRealProblem, NloptGlobalSearchFindsTheGridOptimumWithinOnePercent) {
  ASSERT_TRUE(std::isfinite(grid_best_));
  ProblemSpec spec = HeightGapSlice();
  spec.solver.backend = optimize::Backend::kNlopt;
  spec.solver.algorithm = "GN_ISRES";
  spec.solver.max_evaluations = 800;
  spec.solver.seed = 3;
  const Answer a = SolveProblem(spec);
  ASSERT_TRUE(a.summary.feasible) << a.summary.FullReport();
  EXPECT_TRUE(a.verified) << a.verdict;
  EXPECT_LT(a.summary.objective, grid_best_ * 1.01) << a.Report();
  EXPECT_GT(a.summary.objective, grid_best_ * 0.97) << "below the grid's optimum by more than its spacing";
  // The answer says what the motors must do in the verified run (docs/model.md section 10).
  const double torque = std::max(a.verification.peaks.rear_torque_max_nm, a.verification.peaks.front_torque_max_nm);
  EXPECT_GT(torque, 0.0);
  EXPECT_NE(a.Report().find(fmt::format("motor requirement (verification, per driven axle at the wheels): peak {:.2f} N m, ",
                                        torque)),
            std::string::npos)
      << a.Report();
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_DOUBLE_EQ(j.at("motor_requirement").at("torque").get<double>(), torque);
  EXPECT_GT(j["motor_requirement"]["wheel_speed_rpm"].get<double>(), 0.0);
  EXPECT_TRUE(j["motor_requirement"]["torque_margin"].is_null());  // no drivetrain limit
}

TEST_F(BackendsOnASliceOfTheRealProblem, IpoptFromAFeasibleStartStaysFeasibleAndDoesNotGetWorse) {
  // Ipopt needs smooth constraints; the climb indicator is not. From the
  // feasible climbing design it must return a feasible point no higher than
  // the start (the difference to the grid optimum is reported, not hidden).
  ProblemSpec spec = HeightGapSlice();
  spec.solver.backend = optimize::Backend::kIpopt;
  spec.solver.max_evaluations = 400;
  const Answer a = SolveProblem(spec);
  ASSERT_FALSE(a.summary.x.empty()) << a.summary.FullReport();
  EXPECT_TRUE(a.summary.feasible) << a.summary.FullReport();
  EXPECT_LE(a.summary.objective, 0.2475 + 1e-9);
  RecordProperty("ipopt_objective", std::to_string(a.summary.objective));
  RecordProperty("grid_optimum", std::to_string(grid_best_));
}

TEST_F(BackendsOnASliceOfTheRealProblem, IpoptFromATallerFeasibleSliderGetsCloseToTheGridOptimum) {
  // The start above is within one grid step (2 mm) of the grid optimum, so an
  // Ipopt that did nothing would pass it. From the feasible grid point with
  // the tallest slider, Ipopt must get within 10 mm (5 grid steps) of it.
  ASSERT_TRUE(std::isfinite(grid_best_));
  ProblemSpec spec = HeightGapSlice();
  spec.parameters[0].initial = grid_worst_[0];
  spec.parameters[1].initial = grid_worst_[1];
  RecordProperty("ipopt_start", std::to_string(grid_worst_[0]));
  spec.solver.backend = optimize::Backend::kIpopt;
  spec.solver.max_evaluations = 400;
  const Answer a = SolveProblem(spec);
  ASSERT_FALSE(a.summary.x.empty()) << a.summary.FullReport();
  EXPECT_TRUE(a.summary.feasible) << a.summary.FullReport();
  RecordProperty("ipopt_objective_from_taller", std::to_string(a.summary.objective));
  // Measured: from 0.280 m to 0.2516 m against the grid's 0.246 m (5.6 mm,
  // under three grid steps, above it; Ipopt's finite differences of the
  // non-smooth climb indicator stop it there). An Ipopt that did nothing
  // would stay 34 mm away.
  EXPECT_LT(a.summary.objective, grid_best_ + 0.010) << a.summary.FullReport();
}

TEST(SolveProblem, AnImpossibleProblemIsReportedInfeasibleWithTheViolatedConstraint) {
  ProblemSpec spec = HeightGapSlice();
  spec.parameters = {{"slider.height", 0.03, 0.06, 0.05}};  // a 1-2 in slider cannot climb
  spec.solver.algorithm = "LN_COBYLA";
  spec.solver.max_evaluations = 40;
  const Answer a = SolveProblem(spec);
  EXPECT_FALSE(a.summary.feasible);
  EXPECT_EQ(a.summary.status, optimize::Status::kInfeasible) << a.summary.FullReport();
  EXPECT_FALSE(a.verified);
  EXPECT_NE(a.verdict.find("no design within the bounds"), std::string::npos) << a.verdict;
  EXPECT_NE(a.verdict.find(a.summary.worst_constraint_name), std::string::npos);
  EXPECT_FALSE(a.summary.worst_constraint_name.empty());
}

TEST(SolveProblem, TheAnswerIsAScenarioThatSimulatesToTheSameOutcome) {
  ProblemSpec spec = HeightGapSlice();
  spec.solver.algorithm = "LN_COBYLA";
  spec.solver.max_evaluations = 60;
  const Answer a = SolveProblem(spec);
  const nlohmann::json j = AnswerToJson(a);
  for (const char* key : {"question", "status", "feasible", "verified", "verdict", "variables", "constraints",
                          "history", "scenario", "scenario_toml", "result", "verification", "problem"})
    EXPECT_TRUE(j.contains(key)) << key;
  const std::string toml = j["scenario_toml"].get<std::string>();
  const Scenario back = ParseScenarioToml(toml, "answer");
  EXPECT_EQ(Simulate(back).outcome, a.result.outcome);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ProblemFiles, BadContentNamesTheKey) {
  const std::string dir = ::testing::TempDir();
  const std::string base = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  auto expect_error = [&](const std::string& body, const std::string& key) {
    const std::string path = dir + "/problem.toml";
    WriteText(path, "base = \"" + base + "\"\n" + body);
    try {
      LoadProblemToml(path, Question::kShortestSlider);
      ADD_FAILURE() << "no error for " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("[variables]\n\"slider.colour\" = [1, 2]\n", "variables.slider.colour");
  expect_error("[variables]\n\"slider.height\" = [\"9 in\", \"5 in\"]\n", "variables.slider.height");
  expect_error("[variables]\n\"slider.height\" = [\"5 in\", \"9 in\", \"12 in\"]\n", "variables.slider.height");
  expect_error("[requirements]\naccel_limit = \"0.5 g\"\n[variables]\n\"profile.accel\" = [0, \"0.7 g\", 1]\n", "variables.profile.accel");
  expect_error("[requirements]\nclimb_margin = \"-1 mm\"\n[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n", "requirements.climb_margin");
  expect_error("[solver]\nmax_evaluations = -5\n[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n", "max_evaluations");
  expect_error("[varaibles]\n", "varaibles");
  expect_error("[solver]\nsearch_integrator = \"rk4\"\n[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n",
               "solver.search_integrator");
}

TEST(ProblemFiles, TheSearchIntegratorIsTsit5UnlessTheFileSaysOtherwise) {
  const std::string dir = ::testing::TempDir();
  const std::string base = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  auto load = [&](const std::string& solver) {
    const std::string path = dir + "/search_integrator.toml";
    WriteText(path, "base = \"" + base + "\"\n[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n" + solver);
    return LoadProblemToml(path, Question::kShortestSlider).search_integrator;
  };
  EXPECT_EQ(load(""), std::optional(IntegratorKind::kTsit5));
  EXPECT_EQ(load("[solver]\nsearch_integrator = \"dopri5\"\n"), std::optional(IntegratorKind::kDopri5));
  EXPECT_EQ(load("[solver]\nsearch_integrator = \"cvode\"\n"), std::optional(IntegratorKind::kCvode));
  EXPECT_EQ(load("[solver]\nsearch_integrator = \"tsit5\"\n"), std::optional(IntegratorKind::kTsit5));
  EXPECT_EQ(load("[solver]\nsearch_integrator = \"scenario\"\n"), std::nullopt);
}

TEST(ProblemFiles, EveryBundledProblemLoads) {
  for (const char* name : {"shortest_slider.toml", "shortest_slider_0.5g.toml", "shortest_slider_tall_step.toml"})
    EXPECT_NO_THROW(LoadProblemToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/" + name, Question::kShortestSlider)) << name;
  for (const char* name : {"min_accel.toml", "min_accel_thesis_final.toml", "min_accel_from_scratch.toml"})
    EXPECT_NO_THROW(LoadProblemToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/" + name, Question::kMinAccel)) << name;
}

TEST(HandTuned, FollowsTheThesisRules) {
  const Scenario base = testing::ThesisFinal();
  const double a = 0.5 * kStandardGravity;
  const Scenario h = HandTuned(base, a);
  EXPECT_DOUBLE_EQ(h.slider.rest_m, base.robot.wheelbase_m);
  EXPECT_DOUBLE_EQ(h.slider.mass_kg, 0.25 * base.robot.mass_kg);
  EXPECT_NEAR(2.0 * h.slider.mass_kg * a / h.slider.stiffness_npm, base.robot.wheelbase_m, 1e-12);
  EXPECT_DOUBLE_EQ(h.slider.height_m, base.robot.cog_x_m);
  EXPECT_NO_THROW(Validate(h));
}

TEST(Compare, TheBundledComparisonSetsTheDesignsSideBySide) {
  const auto designs = LoadAndCompare(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/compare.toml");
  ASSERT_EQ(designs.size(), 3u);
  EXPECT_FALSE(designs[0].result.Climbed());  // the thesis's design, as built
  EXPECT_TRUE(designs[2].result.Climbed());   // the searched design
  const std::string table = CompareTable(designs, UnitSystem::kSi);
  EXPECT_NE(table.find("thesis final"), std::string::npos);
  EXPECT_EQ(CompareToJson(designs)["designs"].size(), 3u);
}

TEST(Sweep, ParsesUnitsAndRejectsBadRanges) {
  const SweepSpec s = ParseSweep("step.height=1.5in:3.5in:0.25in");
  EXPECT_NEAR(s.from, 1.5 * kInch, 1e-12);
  EXPECT_NEAR(s.to, 3.5 * kInch, 1e-12);
  EXPECT_NEAR(s.step, 0.25 * kInch, 1e-12);
  EXPECT_THROW(ParseSweep("slider.mass=1:2:0.1"), std::invalid_argument);
  EXPECT_THROW(ParseSweep("step.height=2in:1in:0.1in"), std::invalid_argument);
  EXPECT_THROW(ParseSweep("step.height=1in:2in:0in"), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::problems

namespace stepsynth::problems {
namespace {

// Issue 14: a designs file gets the scenario reader's standard.
std::string DesignsErrorOf(const std::string& body) {
  const std::string path = ::testing::TempDir() + "/hostile_designs.toml";
  std::ofstream(path) << body;
  try {
    LoadAndCompare(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Compare, DesignsFilesWithWrongTypesNameTheFileLineAndKey) {
  const std::string scenario = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  const std::string design = "[[design]]\nscenario = \"" + scenario + "\"\n";
  const std::string a = DesignsErrorOf("[common]\nstep_height = true\n" + design);
  EXPECT_NE(a.find("hostile_designs.toml:2:15: common.step_height: expected a length"), std::string::npos) << a;
  const std::string b = DesignsErrorOf(design + "name = 5\n");
  EXPECT_NE(b.find("hostile_designs.toml:3:8: design[1].name: expected a string"), std::string::npos) << b;
  const std::string c = DesignsErrorOf(design + "colour = 5\n");
  EXPECT_NE(c.find("design[1].colour: unknown key"), std::string::npos) << c;
  const std::string d = DesignsErrorOf("[[design]]\nhand_tuned = \"" + scenario + "\"\naccel_limit = \"1e9 g\"\n");
  EXPECT_NE(d.find("design[1].accel_limit"), std::string::npos) << d;
}

}  // namespace
}  // namespace stepsynth::problems

// MuJoCo's confirmation of the answers (problems/confirmation.hpp), with fake engines.
namespace stepsynth::problems {
namespace {

/// A stand-in for MuJoCo that answers `outcome` and counts its calls.
ConfirmPolicy FakeEngine(Outcome outcome, int* calls) {
  return {.required = true, .engine = [outcome, calls](const Scenario&) {
            ++*calls;
            SecondOpinion o;
            o.engine = "fake";
            o.outcome = outcome;
            o.margins.climb_margin_m = 0.001;
            return o;
          }};
}

TEST(SolveProblem, AnAnswerTheEngineDoesNotConfirmIsNotVerifiedAndSaysWhyEverywhere) {
  ProblemSpec spec = HeightGapSlice();
  spec.solver.algorithm = "LN_COBYLA";
  spec.solver.max_evaluations = 30;
  spec.parameters = {{"slider.height", 0.24, 0.26, 0.2475}, {"step.gap", 0.38, 0.39, 0.3825}};  // starts at the climber
  int calls = 0;
  spec.confirm = FakeEngine(Outcome::kFlippedForward, &calls);
  const Answer a = SolveProblem(spec);
  ASSERT_TRUE(a.summary.feasible) << a.Report();
  EXPECT_TRUE(a.rigid_verified) << a.Report();
  EXPECT_FALSE(a.verified);
  EXPECT_EQ(a.unverified, Unverified::kNotConfirmed);
  EXPECT_EQ(calls, 1);
  EXPECT_NE(a.verdict.find("NOT confirmed by MuJoCo (not_confirmed_by_mujoco)"), std::string::npos) << a.verdict;
  EXPECT_NE(a.Report().find("NOT verified (not_confirmed_by_mujoco)"), std::string::npos) << a.Report();
  EXPECT_NE(a.summary.BriefReport().find("NOT confirmed"), std::string::npos) << a.summary.BriefReport();
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_EQ(j["verified"], false);
  EXPECT_EQ(j["unverified_reason"], "not_confirmed_by_mujoco");
  EXPECT_EQ(j["mujoco_check"]["outcome"], "flipped_forward");
  EXPECT_EQ(j["mujoco_check"]["confirmed"], false);
  EXPECT_EQ(j["problem"]["solver"]["confirm_with_mujoco"], true);

  spec.confirm = FakeEngine(Outcome::kClimbed, &calls);
  const Answer b = SolveProblem(spec);
  EXPECT_TRUE(b.verified) << b.verdict;
  EXPECT_NE(b.verdict.find("confirmed by MuJoCo"), std::string::npos) << b.verdict;
  const nlohmann::json k = AnswerToJson(b);
  EXPECT_TRUE(k["unverified_reason"].is_null());
  EXPECT_EQ(k["mujoco_check"]["confirmed"], true);
  EXPECT_DOUBLE_EQ(k["mujoco_check"]["margins"]["climb_margin"].get<double>(), 0.001);

  spec.confirm.required = false;
  const Answer c = SolveProblem(spec);
  EXPECT_TRUE(c.verified) << c.verdict;
  EXPECT_TRUE(AnswerToJson(c)["mujoco_check"].is_null());
  EXPECT_NE(c.verdict.find("not run in MuJoCo"), std::string::npos) << c.verdict;
}

TEST(Sweep, EachPointIsConfirmedAndTheTableAndJsonSaySo) {
  ProblemSpec spec = HeightGapSlice();
  spec.solver.algorithm = "LN_COBYLA";
  spec.solver.max_evaluations = 20;
  spec.parameters = {{"slider.height", 0.24, 0.26, 0.2475}, {"step.gap", 0.38, 0.39, 0.3825}};
  int calls = 0;
  spec.confirm = FakeEngine(Outcome::kFlippedForward, &calls);
  const SweepSpec sweep{.key = "step.height", .from = 1.625 * kInch, .to = 1.625 * kInch, .step = 0.1 * kInch};
  const std::vector<Answer> answers = Sweep(spec, sweep);
  ASSERT_EQ(answers.size(), 1u);
  ASSERT_TRUE(answers[0].mujoco.has_value()) << answers[0].verdict;
  EXPECT_FALSE(answers[0].verified);
  EXPECT_EQ(calls, 1);
  EXPECT_NE(SweepTable(answers).find("flipped_forward"), std::string::npos) << SweepTable(answers);
  EXPECT_EQ(SweepToJson(answers, sweep)["frontier"][0]["mujoco_confirmed"], false);
}

TEST(Compare, EveryRigidClimbIsSentToTheEngineAndItsOpinionIsInTheTableAndJson) {
  int calls = 0;
  const auto designs = LoadAndCompare(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/compare.toml",
                                      FakeEngine(Outcome::kFlippedBackward, &calls).engine);
  ASSERT_EQ(designs.size(), 3u);
  EXPECT_FALSE(designs[0].mujoco.has_value());  // no rigid climb: not asked
  ASSERT_TRUE(designs[2].mujoco.has_value());
  EXPECT_EQ(calls, 1);
  EXPECT_NE(CompareTable(designs, UnitSystem::kSi).find("flipped_backward"), std::string::npos) << CompareTable(designs, UnitSystem::kSi);
  const nlohmann::json j = CompareToJson(designs);
  EXPECT_TRUE(j["designs"][0]["mujoco_check"].is_null());
  EXPECT_EQ(j["designs"][2]["mujoco_check"]["confirmed"], false);
}

TEST(ProblemFiles, ConfirmWithMujocoDefaultsToTrueAndIsReadAsABoolean) {
  const std::string dir = ::testing::TempDir();
  const std::string base = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  const std::string path = dir + "/confirm.toml";
  const std::string vars = "[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n";
  WriteText(path, "base = \"" + base + "\"\n" + vars);
  EXPECT_TRUE(LoadProblemToml(path, Question::kShortestSlider).confirm.required);
  WriteText(path, "base = \"" + base + "\"\n" + vars + "[solver]\nconfirm_with_mujoco = false\n");
  EXPECT_FALSE(LoadProblemToml(path, Question::kShortestSlider).confirm.required);
  WriteText(path, "base = \"" + base + "\"\n" + vars + "[solver]\nconfirm_with_mujoco = \"yes\"\n");
  try {
    LoadProblemToml(path, Question::kShortestSlider);
    ADD_FAILURE() << "a string was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("confirm_with_mujoco"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::problems
