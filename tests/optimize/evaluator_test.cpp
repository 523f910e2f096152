// The evaluator: merit ordering, cache, per-start budget, history.
#include <gtest/gtest.h>

#include "optimize/evaluator.hpp"
#include "optimize/finite_difference.hpp"
#include "optimize/thread_pool.hpp"
#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

using testing::ConstrainedQuadratic;
using testing::QuietOptions;

Point MakePoint(bool ok, double f, double violation, std::vector<double> x = {0.0}) {
  Point p;
  p.ok = ok;
  p.feasible = ok && violation == 0.0;
  p.violation = violation;
  p.evaluation.objective = f;
  p.x = std::move(x);
  return p;
}

TEST(Merit, FeasibleBeatsInfeasibleAndInfeasibleGoesByViolation) {
  const Point feasible_bad = MakePoint(true, 100.0, 0.0);
  const Point feasible_good = MakePoint(true, 1.0, 0.0);
  const Point slightly_infeasible = MakePoint(true, -50.0, 0.1);
  const Point very_infeasible = MakePoint(true, -100.0, 5.0);
  const Point failed = MakePoint(false, -1e9, 0.0);
  EXPECT_TRUE(Better(feasible_good, feasible_bad));
  EXPECT_TRUE(Better(feasible_bad, slightly_infeasible));
  EXPECT_TRUE(Better(slightly_infeasible, very_infeasible));
  EXPECT_TRUE(Better(very_infeasible, failed));
  EXPECT_FALSE(Better(failed, very_infeasible));
}

TEST(Merit, TiesGoToTheSmallerXSoTheOrderOfEvaluationDoesNotMatter) {
  const Point a = MakePoint(true, 1.0, 0.0, {0.0, 1.0});
  const Point b = MakePoint(true, 1.0, 0.0, {1.0, 0.0});
  EXPECT_TRUE(Better(a, b));
  EXPECT_FALSE(Better(b, a));
  EXPECT_FALSE(Better(a, a));
}

TEST(Evaluator, CachesPointsAndCountsEachStartsBudget) {
  ConstrainedQuadratic p;
  const Options o = QuietOptions();
  Evaluator ev(p, o, nullptr);
  StartContext a, b;
  a.limit = 2;
  b.limit = 10;
  EXPECT_TRUE(ev.Evaluate({0.0, 0.0}, a));
  EXPECT_TRUE(ev.Evaluate({0.0, 0.0}, a));  // the same point is free
  EXPECT_EQ(a.used, 1);
  EXPECT_TRUE(ev.Evaluate({0.0, 0.0}, b));  // another start: counted, not simulated
  EXPECT_EQ(b.used, 1);
  EXPECT_EQ(p.calls.load(), 1);
  EXPECT_TRUE(ev.Evaluate({1.0, 0.0}, a));
  EXPECT_FALSE(ev.Evaluate({2.0, 0.0}, a));  // over a's budget
  EXPECT_EQ(a.stop, StopReason::kMaxEvaluations);
  EXPECT_EQ(ev.evaluations(), 2);
  EXPECT_EQ(ev.history().size(), 2u);
  EXPECT_EQ(ev.history()[0].evaluation, 1);
}

TEST(Evaluator, ClampsIntoTheBoundsAndTracksTheBest) {
  ConstrainedQuadratic p;
  const Options o = QuietOptions();
  Evaluator ev(p, o, nullptr);
  StartContext ctx;
  ctx.limit = 10;
  PointPtr q = ev.Evaluate({10.0, -10.0}, ctx);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->x, (std::vector<double>{3.0, -1.0}));
  ev.Evaluate({0.5, 1.5}, ctx);
  ev.Evaluate({2.0, 2.0}, ctx);  // infeasible, objective 1
  ASSERT_TRUE(ev.best());
  EXPECT_EQ(ev.best()->x, (std::vector<double>{0.5, 1.5}));
  EXPECT_EQ(ctx.best, ev.best());
}

TEST(Evaluator, WrongConstraintCountIsAFailedPoint) {
  class WrongCount : public ConstrainedQuadratic {
    Evaluation Evaluate(const std::vector<double>&) const override { return Evaluation{1.0, {}, true, ""}; }
  } p;
  const Options o = QuietOptions();
  Evaluator ev(p, o, nullptr);
  StartContext ctx;
  ctx.limit = 1;
  PointPtr q = ev.Evaluate({0.0, 0.0}, ctx);
  ASSERT_TRUE(q);
  EXPECT_FALSE(q->ok);
  EXPECT_NE(q->evaluation.message.find("constraint values"), std::string::npos);
}

TEST(FiniteDifferences, MatchTheAnalyticGradientInScaledVariables) {
  ConstrainedQuadratic p;  // scale = 4 for both variables
  Options o = QuietOptions();
  o.fd_relative_step = 1e-6;
  ThreadPool pool(1);
  Evaluator ev(p, o, &pool);
  StartContext ctx;
  ctx.limit = 100;
  const double u[2] = {0.1, 0.2};  // x = (0.4, 0.8)
  const Derivatives d = FiniteDifferences(ev, ctx, u, [](const Point& q) { return q.evaluation.objective; });
  ASSERT_TRUE(d.ok);
  EXPECT_NEAR(d.grad[0], 2 * (0.4 - 1.0) * 4.0, 1e-6);
  EXPECT_NEAR(d.grad[1], 2 * (0.8 - 2.0) * 4.0, 1e-6);
  EXPECT_NEAR(d.jac[0], -4.0, 1e-6);
  EXPECT_NEAR(d.jac[1], -4.0, 1e-6);
  EXPECT_EQ(ctx.used, 5);  // center and two points per variable
}

TEST(FiniteDifferences, OneSidedAtABound) {
  ConstrainedQuadratic p;
  Options o = QuietOptions();
  Evaluator ev(p, o, nullptr);
  StartContext ctx;
  ctx.limit = 100;
  const double u[2] = {0.75, 0.0};  // x at its upper bound 3
  const Derivatives d = FiniteDifferences(ev, ctx, u, [](const Point& q) { return q.evaluation.objective; });
  ASSERT_TRUE(d.ok);
  EXPECT_NEAR(d.grad[0], 2 * (3.0 - 1.0) * 4.0, 1e-4);
  for (const auto& h : ev.history()) EXPECT_LE(h.evaluation, 4);
}

TEST(ThreadPool, RunsEveryIndexOnceAndRethrows) {
  ThreadPool pool(2);
  std::vector<std::atomic<int>> hits(100);
  pool.ParallelFor(100, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_THROW(pool.ParallelFor(10, [](int i) { if (i == 3) throw std::runtime_error("x"); }),
               std::runtime_error);
  // Nested use from inside a task cannot deadlock: the caller takes part.
  std::atomic<int> inner{0};
  pool.ParallelFor(4, [&](int) { pool.ParallelFor(4, [&](int) { inner.fetch_add(1); }); });
  EXPECT_EQ(inner.load(), 16);
}

}  // namespace
}  // namespace stepsynth::optimize
