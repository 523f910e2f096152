// Ipopt (L-BFGS, finite-difference gradients) on the analytic problems.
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

Options IpoptOptions() {
  Options o = QuietOptions();
  o.backend = Backend::kIpopt;
  return o;
}

class IpoptBackend : public ::testing::Test {
 protected:
  void SetUp() override { ResetStop(); }
};

TEST_F(IpoptBackend, FindsTheConstrainedOptimum) {
  ConstrainedQuadratic p;
  const Summary s = Solve(IpoptOptions(), p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  EXPECT_TRUE(s.feasible);
  ASSERT_EQ(s.x.size(), 2u);
  EXPECT_NEAR(s.x[0], 0.5, 0.005);
  EXPECT_NEAR(s.x[1], 1.5, 0.015);
  EXPECT_NEAR(s.objective, 0.5, 0.005);
  EXPECT_NE(s.backend.find("ipopt 3.11"), std::string::npos) << s.backend;
  EXPECT_NE(s.message.find("Solve_Succeeded"), std::string::npos) << s.message;
}

TEST_F(IpoptBackend, BoundedRosenbrockStopsAtTheBound) {
  BoundedRosenbrock p;
  const Summary s = Solve(IpoptOptions(), p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  ASSERT_EQ(s.x.size(), 2u);
  EXPECT_NEAR(s.x[0], 0.8, 0.008);
  EXPECT_NEAR(s.x[1], 0.64, 0.0064);
  EXPECT_NEAR(s.objective, 0.04, 0.0004);
}

TEST_F(IpoptBackend, ForwardDifferencesAlsoConverge) {
  Options o = IpoptOptions();
  o.fd_central = false;
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  EXPECT_NEAR(s.objective, 0.5, 0.005);
}

TEST_F(IpoptBackend, ParallelFiniteDifferencesGiveTheSameIterates) {
  ConstrainedQuadratic p;
  Options o = IpoptOptions();
  const Summary serial = Solve(o, p);
  o.threads = 2;
  const Summary parallel = Solve(o, p);
  EXPECT_EQ(serial.x, parallel.x);
  EXPECT_EQ(serial.evaluations, parallel.evaluations);
}

TEST_F(IpoptBackend, FailedEvaluationsMakeTheLineSearchBackOff) {
  HalfFailingQuadratic p;
  Options o = IpoptOptions();
  const Summary s = Solve(o, p);
  EXPECT_TRUE(s.feasible) << s.FullReport();
  EXPECT_NEAR(s.objective, 0.5, 0.005) << s.FullReport();
}

TEST_F(IpoptBackend, MultiStartRunsTheStartsOneAfterAnother) {
  ConstrainedQuadratic p;
  Options o = IpoptOptions();
  o.starts = 3;
  o.threads = 2;  // finite differences in parallel, solves never
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.starts_completed, 3);
  EXPECT_NEAR(s.objective, 0.5, 0.005) << s.FullReport();
}

TEST_F(IpoptBackend, InfeasibleProblemReportsTheViolatedConstraint) {
  InfeasibleProblem p;
  const Summary s = Solve(IpoptOptions(), p);
  EXPECT_EQ(s.status, Status::kInfeasible) << s.FullReport();
  EXPECT_EQ(s.worst_constraint_name, "reach");
  EXPECT_NE(s.message.find("'reach'"), std::string::npos) << s.message;
}

TEST_F(IpoptBackend, TheIntermediateCallbackEnforcesTheWallTimeBudget) {
  SlowQuadratic p(std::chrono::milliseconds(10));
  Options o = IpoptOptions();
  o.max_time_s = 0.1;  // Ipopt 3.11 has no wall-time option; the callback checks it
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kMaxTime) << s.FullReport();
  EXPECT_LT(s.wall_time_s, 0.5);
  EXPECT_GT(s.evaluations, 0);
}

TEST_F(IpoptBackend, RequestStopInterruptsWithTheBestPointSoFar) {
  SlowQuadratic p(std::chrono::milliseconds(10));
  Options o = IpoptOptions();
  auto run = std::async(std::launch::async, [&] { return Solve(o, p); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  RequestStop();
  const Summary s = run.get();
  ResetStop();
  EXPECT_EQ(s.status, Status::kInterrupted) << s.FullReport();
  EXPECT_GT(s.evaluations, 0);
  EXPECT_LT(s.evaluations, 30) << "Ipopt needs about 30 evaluations to converge here";
  EXPECT_EQ(s.x.size(), 2u);
}

TEST_F(IpoptBackend, AnEvaluationBudgetStopsIpopt) {
  ConstrainedQuadratic p;
  Options o = IpoptOptions();
  o.max_evaluations = 10;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kMaxEvaluations) << s.FullReport();
  EXPECT_LE(s.evaluations, 10);
  EXPECT_NE(s.message.find("User_Requested_Stop"), std::string::npos) << s.message;
}

}  // namespace
}  // namespace stepsynth::optimize
