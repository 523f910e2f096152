// Solve(): option checking, statuses and reports, stopping, multi-start and
// robustness, independent of the back-end where possible.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "optimize/solver.hpp"
#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

using testing::BoundedRosenbrock;
using testing::ConstrainedQuadratic;
using testing::HalfFailingQuadratic;
using testing::InfeasibleProblem;
using testing::QuietOptions;
using testing::SlowQuadratic;

class SolverTest : public ::testing::Test {
 protected:
  void SetUp() override { ResetStop(); }
  void TearDown() override { ResetStop(); }
};

TEST_F(SolverTest, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(Options{}.IsValid(&error)) << error;
  Options ipopt;
  ipopt.backend = Backend::kIpopt;
  EXPECT_TRUE(ipopt.IsValid(&error)) << error;
}

struct InvalidCase {
  const char* option;
  void (*spoil)(Options&);
};

TEST_F(SolverTest, InvalidOptionsAreReportedByName) {
  const InvalidCase cases[] = {
      {"max_evaluations", [](Options& o) { o.max_evaluations = -5; }},
      {"algorithm", [](Options& o) { o.algorithm = "GN_NO_SUCH_THING"; }},
      {"local_algorithm", [](Options& o) { o.local_algorithm = "GN_ISRES"; }},
      {"threads", [](Options& o) { o.threads = -1; }},
      {"threads", [](Options& o) { o.threads = 100000; }},
      {"starts", [](Options& o) { o.starts = 0; }},
      {"max_time_s", [](Options& o) { o.max_time_s = 0.0; }},
      {"xtol_rel", [](Options& o) { o.xtol_rel = -1.0; }},
      {"ftol_rel", [](Options& o) { o.ftol_rel = NAN; }},
      {"constraint_tolerance", [](Options& o) { o.constraint_tolerance = -1e-3; }},
      {"fd_relative_step", [](Options& o) { o.fd_relative_step = 0.0; }},
      {"penalty", [](Options& o) { o.penalty = -1.0; }},
      {"global_fraction", [](Options& o) { o.global_fraction = 1.5; }},
      {"ipopt_max_iterations", [](Options& o) { o.ipopt_max_iterations = 0; }},
      {"ipopt_tol", [](Options& o) { o.ipopt_tol = 0.0; }},
  };
  ConstrainedQuadratic p;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.option);
    Options o = QuietOptions();
    c.spoil(o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_EQ(error.rfind(c.option, 0), 0u) << error;
    const Summary s = Solve(o, p);
    EXPECT_EQ(s.status, Status::kInvalidOptions);
    EXPECT_EQ(s.message, error);
    EXPECT_EQ(p.calls.load(), 0) << "nothing is evaluated with invalid options";
  }
}

TEST_F(SolverTest, TheAlgorithmNameIsIgnoredByIpopt) {
  Options o;
  o.backend = Backend::kIpopt;
  o.algorithm = "whatever";
  EXPECT_TRUE(o.IsValid(nullptr));
}

TEST_F(SolverTest, StatusNames) {
  EXPECT_STREQ(ToString(Status::kConverged), "CONVERGED");
  EXPECT_STREQ(ToString(Status::kInfeasible), "INFEASIBLE");
  EXPECT_STREQ(ToString(Status::kInvalidOptions), "INVALID_OPTIONS");
}

TEST_F(SolverTest, AProblemWithBadBoundsFailsWithAMessage) {
  class BadBounds : public ConstrainedQuadratic {
    std::vector<Variable> Variables() const override { return {{"x", "m", 1.0, 0.0, 0.5, 0.0}}; }
  } p;
  const Summary s = Solve(QuietOptions(), p);
  EXPECT_EQ(s.status, Status::kFailed);
  EXPECT_NE(s.message.find("'x'"), std::string::npos) << s.message;
}

TEST_F(SolverTest, InfeasibleProblemNamesTheViolatedConstraintAndReturnsTheLeastViolation) {
  for (const char* algorithm : {"GN_ISRES", "LN_COBYLA"}) {
    SCOPED_TRACE(algorithm);
    Options o = QuietOptions();
    o.algorithm = algorithm;
    o.max_evaluations = 1000;
    InfeasibleProblem p;
    const Summary s = Solve(o, p);
    EXPECT_EQ(s.status, Status::kInfeasible) << s.FullReport();
    EXPECT_FALSE(s.feasible);
    EXPECT_EQ(s.worst_constraint_name, "reach");
    EXPECT_NE(s.message.find("'reach'"), std::string::npos) << s.message;
    ASSERT_EQ(s.x.size(), 2u);
    EXPECT_NEAR(s.x[0], 2.0, 1e-3);
    EXPECT_NEAR(s.x[1], 2.0, 1e-3);
    ASSERT_EQ(s.constraints.size(), 2u);
    EXPECT_NEAR(s.constraints[1], -6.0, 2e-3);
    EXPECT_NE(s.FullReport().find("VIOLATED"), std::string::npos);
  }
}

TEST_F(SolverTest, RequestStopFromAnotherThreadInterruptsWithTheBestPointSoFar) {
  SlowQuadratic p(std::chrono::microseconds(2000));
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.max_evaluations = 1000000;
  o.max_time_s = 60.0;
  const auto t0 = std::chrono::steady_clock::now();
  auto run = std::async(std::launch::async, [&] { return Solve(o, p); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  RequestStop();
  const Summary s = run.get();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.status, Status::kInterrupted) << s.FullReport();
  EXPECT_LT(seconds, 5.0);
  EXPECT_GT(s.evaluations, 0);
  ASSERT_EQ(s.x.size(), 2u);
  EXPECT_TRUE(s.feasible) << "ISRES finds feasible points within 200 ms";
  // The best point so far is the best of the history.
  double best = HUGE_VAL;
  for (const auto& h : s.history)
    if (h.ok && h.worst_constraint >= -o.constraint_tolerance) best = std::min(best, h.objective);
  EXPECT_EQ(s.objective, best);
}

TEST_F(SolverTest, AStopRequestedBeforeSolveReturnsAtOnce) {
  RequestStop();
  ConstrainedQuadratic p;
  const Summary s = Solve(QuietOptions(), p);
  EXPECT_EQ(s.status, Status::kInterrupted);
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_EQ(s.x, (std::vector<double>{-0.5, -0.5}));
}

TEST_F(SolverTest, TheWallTimeBudgetStopsARun) {
  SlowQuadratic p(std::chrono::microseconds(2000));
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.max_evaluations = 1000000;
  o.max_time_s = 0.2;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kMaxTime) << s.FullReport();
  EXPECT_LT(s.wall_time_s, 1.0);
  EXPECT_TRUE(s.feasible);
}

TEST_F(SolverTest, TheEvaluationBudgetIsRespected) {
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.polish = false;
  o.max_evaluations = 100;
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kMaxEvaluations) << s.FullReport();
  EXPECT_LE(s.evaluations, 100);
  EXPECT_EQ(s.history.size(), static_cast<std::size_t>(s.evaluations));
  EXPECT_EQ(p.calls.load(), s.evaluations) << "the cache avoids re-evaluating a point";
}

TEST_F(SolverTest, MultiStartWithAFixedSeedIsReproducible) {
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.max_evaluations = 400;
  o.starts = 4;
  o.seed = 42;
  o.threads = 2;
  ConstrainedQuadratic p;
  const Summary a = Solve(o, p);
  const Summary b = Solve(o, p);
  EXPECT_EQ(a.starts_completed, 4);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_NEAR(a.objective, 0.5, 0.005) << a.FullReport();
  o.threads = 1;
  const Summary c = Solve(o, p);
  EXPECT_EQ(a.x, c.x) << "parallel starts find what sequential ones find";
}

TEST_F(SolverTest, ParallelEvaluationMatchesOneThreadForCobyla) {
  Options o = QuietOptions();
  o.algorithm = "LN_COBYLA";
  o.starts = 3;
  o.seed = 3;
  ConstrainedQuadratic p;
  o.threads = 1;
  const Summary serial = Solve(o, p);
  o.threads = 3;
  const Summary parallel = Solve(o, p);
  EXPECT_EQ(serial.x, parallel.x);
  EXPECT_EQ(serial.objective, parallel.objective);
  EXPECT_EQ(serial.evaluations, parallel.evaluations);
  EXPECT_EQ(serial.status, parallel.status);
}

TEST_F(SolverTest, ParallelFiniteDifferencesMatchOneThreadForSlsqp) {
  Options o = QuietOptions();
  o.algorithm = "LD_SLSQP";
  BoundedRosenbrock p;
  o.threads = 1;
  const Summary serial = Solve(o, p);
  o.threads = 2;
  const Summary parallel = Solve(o, p);
  EXPECT_EQ(serial.x, parallel.x);
  EXPECT_EQ(serial.evaluations, parallel.evaluations);
}

TEST_F(SolverTest, FailedEvaluationsOnHalfTheDomainDoNotStopASolve) {
  for (const char* algorithm : {"GN_ISRES", "LN_COBYLA", "LD_SLSQP", "LN_BOBYQA", "GN_DIRECT_L"}) {
    SCOPED_TRACE(algorithm);
    Options o = QuietOptions();
    o.algorithm = algorithm;
    HalfFailingQuadratic p;
    const Summary s = Solve(o, p);
    EXPECT_TRUE(s.feasible) << s.FullReport();
    EXPECT_NEAR(s.objective, 0.5, 0.01) << s.FullReport();
    bool some_failed = false;
    for (const auto& h : s.history) some_failed = some_failed || !h.ok;
    if (std::string(algorithm) == "GN_ISRES") {
      EXPECT_TRUE(some_failed);
    }
  }
}

TEST_F(SolverTest, AllEvaluationsFailingIsAFailureNotACrash) {
  class AlwaysFails : public ConstrainedQuadratic {
    Evaluation Evaluate(const std::vector<double>&) const override {
      Evaluation e;
      e.ok = false;
      e.message = "CVODE gave up";
      return e;
    }
  } p;
  Options o = QuietOptions();
  o.max_evaluations = 50;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kFailed);
  EXPECT_NE(s.message.find("CVODE gave up"), std::string::npos) << s.message;
  EXPECT_FALSE(s.feasible);
}

TEST_F(SolverTest, AnEvaluateThatThrowsIsAFailedPoint) {
  class Throws : public ConstrainedQuadratic {
    Evaluation Evaluate(const std::vector<double>& x) const override {
      if (x[0] > 1.0) throw std::runtime_error("boom");
      return ConstrainedQuadratic::Evaluate(x);
    }
  } p;
  Options o = QuietOptions();
  o.algorithm = "LN_COBYLA";
  const Summary s = Solve(o, p);
  EXPECT_TRUE(s.feasible) << s.FullReport();
  EXPECT_NEAR(s.objective, 0.5, 0.01);
}

TEST_F(SolverTest, ReportsNameEverything) {
  Options o = QuietOptions();
  o.algorithm = "LN_COBYLA";
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  const std::string brief = s.BriefReport();
  EXPECT_NE(brief.find("CONVERGED"), std::string::npos) << brief;
  EXPECT_NE(brief.find("feasible"), std::string::npos) << brief;
  EXPECT_NE(brief.find("sum_limit"), std::string::npos) << brief;
  EXPECT_NE(brief.find("evaluations"), std::string::npos) << brief;
  EXPECT_EQ(brief.find('\n'), std::string::npos) << "one paragraph";
  const std::string full = s.FullReport();
  for (const char* word : {"x", "y", "[-1, 3]", "m ", "sum_limit", "LN_COBYLA", "history of"})
    EXPECT_NE(full.find(word), std::string::npos) << word << "\n" << full;
}

}  // namespace
}  // namespace stepsynth::optimize
