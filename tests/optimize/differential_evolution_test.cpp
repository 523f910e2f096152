// Differential evolution over the Evaluator: Deb's rules reach the
// constrained optimum, the answer does not depend on the thread count, and
// the budget is respected.
#include "optimize/differential_evolution.hpp"

#include <random>

#include <gtest/gtest.h>

#include "optimize/thread_pool.hpp"
#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

std::vector<PointPtr> RandomPopulation(Evaluator& ev, StartContext& ctx, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<double>> xs;
  for (int i = 0; i < count; ++i) {
    std::vector<double> x;
    for (const auto& v : ev.variables()) x.push_back(std::uniform_real_distribution<double>(v.lower, v.upper)(rng));
    xs.push_back(x);
  }
  return ev.EvaluateMany(xs, ctx);
}

DeResult Evolve(const Problem& p, int threads, int budget, unsigned seed) {
  Options o = testing::QuietOptions();
  ThreadPool pool(threads - 1);
  Evaluator ev(p, o, &pool);
  StartContext ctx;
  ctx.limit = budget;
  DeOptions de;
  de.seed = seed;
  DeResult r = RunDifferentialEvolution(ev, ctx, RandomPopulation(ev, ctx, 20, seed), de);
  EXPECT_LE(ev.evaluations(), budget);
  return r;
}

TEST(DifferentialEvolution, ReachesTheConstrainedOptimum) {
  const testing::ConstrainedQuadratic p;
  const DeResult r = Evolve(p, 1, 3000, 5);
  const PointPtr best = r.population.front();
  ASSERT_TRUE(best->feasible);
  EXPECT_NEAR(best->evaluation.objective, 0.5, 1e-3);
  EXPECT_NEAR(best->x[0], 0.5, 0.03);
}

TEST(DifferentialEvolution, SameSeedSameAnswerWithOneAndTwoThreads) {
  const testing::ConstrainedQuadratic p;
  const DeResult one = Evolve(p, 1, 600, 9), two = Evolve(p, 2, 600, 9);
  EXPECT_EQ(one.population.front()->x, two.population.front()->x);
  EXPECT_EQ(one.generations, two.generations);
}

TEST(DifferentialEvolution, AnInfeasibleProblemEndsAtTheLeastViolation) {
  const testing::InfeasibleProblem p;
  const DeResult r = Evolve(p, 1, 1000, 2);
  EXPECT_FALSE(r.population.front()->feasible);
  EXPECT_NEAR(r.population.front()->violation, 6.0, 0.05);
}

}  // namespace
}  // namespace stepsynth::optimize
