// The climb's exact gradients as the gradient polish sees them
// (problems/design_gradients.hpp): on a climbing design they match central
// differences of whole search runs that keep the event sequence; a design
// that does not climb has none; the KKT check of a design reads them.
#include "problems/design_gradients.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth::problems {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples";

/// `file`'s design with slider height, mass and rest free within +-10 % of their values.
ClimbProblem ProblemAround(const Scenario& sc) {
  auto around = [](const char* key, double v) { return DesignParameter{key, 0.9 * v, 1.1 * v, v}; };
  DesignSpace space(sc,
                    {around("slider.height", sc.slider.height_m), around("slider.mass", sc.slider.mass_kg),
                     around("slider.rest", sc.slider.rest_m)},
                    RailRule{});
  return ClimbProblem(std::move(space), Objective::kSliderHeight, Requirements{});
}

TEST(DesignGradients, OnAClimbTheyMatchCentralDifferencesOfWholeRuns) {
  const ClimbProblem problem = ProblemAround(LoadScenarioToml(kExamples / "optimum_0.5g_seed2.toml"));
  const std::vector<double> x = problem.space().InitialPoint();
  const DesignGradients g = ComputeDesignGradients(problem, x);
  ASSERT_TRUE(g.ok) << g.why;
  ASSERT_TRUE(g.run.Climbed());
  EXPECT_FALSE(g.sequence.empty());
  // The objective is the slider height, the first variable.
  EXPECT_NEAR(g.objective[0], 1.0, 1e-6);
  EXPECT_NEAR(g.objective[1], 0.0, 1e-9);
  const std::vector<std::string> names = problem.ConstraintNames();
  int compared = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double h = 1e-5 * std::abs(x[j]);
    std::vector<double> a = x, b = x;
    a[j] += h;
    b[j] -= h;
    const Result ra = Simulate(problem.SearchScenario(a)), rb = Simulate(problem.SearchScenario(b));
    if (EventSequence(ra) != g.sequence || EventSequence(rb) != g.sequence) continue;  // never differenced across a change
    const optimize::Evaluation ea = problem.Assess(a, ra), eb = problem.Assess(b, rb);
    for (std::size_t i = 1; i < names.size(); ++i) {
      if (!g.known[i] || !(std::abs(g.evaluation.constraints[i]) < 5.0)) continue;
      const double difference = (ea.constraints[i] - eb.constraints[i]) / (2 * h);
      EXPECT_NEAR(g.constraints[i][j], difference, 2e-3 * std::abs(difference) + 1e-2)
          << names[i] << " by " << problem.Variables()[j].name;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3);
}

TEST(DesignGradients, ARunThatDoesNotClimbHasNone) {
  const ClimbProblem problem = ProblemAround(LoadScenarioToml(kExamples / "thesis_prelim.toml"));
  const DesignGradients g = ComputeDesignGradients(problem, problem.space().InitialPoint());
  EXPECT_FALSE(g.ok);
  EXPECT_NE(g.why.find("does not climb"), std::string::npos) << g.why;
}

TEST(DesignGradients, TheOracleAddsTheObjectiveBoundOfALaterRound) {
  const ClimbProblem problem = ProblemAround(LoadScenarioToml(kExamples / "optimum_0.5g_seed2.toml"));
  std::vector<std::string> names = problem.ConstraintNames();
  names.push_back("objective_bound");
  const double bound = 0.2;
  const optimize::GradientOracle oracle = MakeGradientOracle(problem, names, bound);
  const optimize::PointGradients g = oracle(problem.space().InitialPoint(), optimize::Point{});
  ASSERT_TRUE(g.ok) << g.why;
  ASSERT_EQ(g.constraints.size(), names.size());
  // (bound - f) / (0.1 |bound|): d/d(slider.height) = -1 / 0.02.
  EXPECT_NEAR(g.constraints.back()[0], -1.0 / (0.1 * bound), 1e-4);
}

TEST(DesignGradients, TheKktCheckOfARobustAnswerSaysWhatItDoesNotCheck) {
  const ClimbProblem problem = ProblemAround(LoadScenarioToml(kExamples / "optimum_0.5g_seed2.toml"));
  const optimize::KktCheck k = CheckDesignOptimality(problem, problem.space().InitialPoint(), 0.95);
  EXPECT_FALSE(k.local_optimum);
  EXPECT_NE(k.Verdict().find("P(climbed) >= 0.95 has no gradient"), std::string::npos) << k.Verdict();
}

}  // namespace
}  // namespace stepsynth::problems
