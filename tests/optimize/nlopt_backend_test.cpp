// Each NLopt algorithm on the analytic problems of test_problems.hpp, to 1%.
#include <gtest/gtest.h>

#include "optimize/solver.hpp"
#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

using testing::BoundedRosenbrock;
using testing::ConstrainedQuadratic;
using testing::QuietOptions;

void ExpectNear1Percent(const Summary& s, double x, double y, double f) {
  ASSERT_EQ(s.x.size(), 2u) << s.FullReport();
  EXPECT_NEAR(s.x[0], x, 0.01 * std::max(1.0, std::abs(x))) << s.FullReport();
  EXPECT_NEAR(s.x[1], y, 0.01 * std::max(1.0, std::abs(y))) << s.FullReport();
  EXPECT_NEAR(s.objective, f, 0.01 * std::max(1.0, std::abs(f))) << s.FullReport();
}

class NloptBackend : public ::testing::Test {
 protected:
  void SetUp() override { ResetStop(); }
};

TEST_F(NloptBackend, IsresWithPolishFindsTheConstrainedOptimum) {
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.local_algorithm = "LN_COBYLA";
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  EXPECT_TRUE(s.feasible);
  ExpectNear1Percent(s, 0.5, 1.5, 0.5);
  EXPECT_LE(s.evaluations, o.max_evaluations);
  EXPECT_NE(s.backend.find("GN_ISRES"), std::string::npos);
  EXPECT_NE(s.backend.find("LN_COBYLA polish"), std::string::npos);
  EXPECT_NE(s.message.find("polish LN_COBYLA"), std::string::npos) << s.message;
}

TEST_F(NloptBackend, CobylaFromTheInitialPointHandlesTheConstraintNatively) {
  Options o = QuietOptions();
  o.algorithm = "LN_COBYLA";
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  EXPECT_TRUE(s.feasible);
  ExpectNear1Percent(s, 0.5, 1.5, 0.5);
  EXPECT_NE(s.backend.find("native constraints"), std::string::npos) << s.backend;
}

TEST_F(NloptBackend, SlsqpWithFiniteDifferenceGradients) {
  Options o = QuietOptions();
  o.algorithm = "LD_SLSQP";
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  EXPECT_TRUE(s.feasible);
  ExpectNear1Percent(s, 0.5, 1.5, 0.5);
  EXPECT_LT(s.evaluations, 200) << "a gradient method needs few evaluations here";
  EXPECT_NE(s.backend.find("central finite differences"), std::string::npos) << s.backend;
}

TEST_F(NloptBackend, SlsqpOnTheBoundedRosenbrockStopsAtTheBound) {
  Options o = QuietOptions();
  o.algorithm = "LD_SLSQP";
  BoundedRosenbrock p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  ExpectNear1Percent(s, 0.8, 0.64, 0.04);
  EXPECT_NE(s.FullReport().find("at upper bound"), std::string::npos) << s.FullReport();
}

TEST_F(NloptBackend, BobyqaOnTheBoundedRosenbrock) {
  Options o = QuietOptions();
  o.algorithm = "LN_BOBYQA";
  BoundedRosenbrock p;
  const Summary s = Solve(o, p);
  EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
  ExpectNear1Percent(s, 0.8, 0.64, 0.04);
}

TEST_F(NloptBackend, BobyqaPutsConstraintsIntoAPenaltyAndSaysSo) {
  Options o = QuietOptions();
  o.algorithm = "LN_BOBYQA";
  ConstrainedQuadratic p;
  const Summary s = Solve(o, p);
  EXPECT_NE(s.backend.find("penalty"), std::string::npos) << s.backend;
  // The quadratic penalty's minimiser violates the constraint by about
  // 1/(2 penalty); the best point reported is the best feasible one seen.
  EXPECT_NEAR(s.objective, 0.5, 0.01) << s.FullReport();
}

TEST_F(NloptBackend, BoundOnlyGlobalMethodsWithCobylaPolish) {
  for (const char* algorithm : {"GN_CRS2_LM", "GN_DIRECT_L", "G_MLSL_LDS"}) {
    SCOPED_TRACE(algorithm);
    Options o = QuietOptions();
    o.algorithm = algorithm;
    o.local_algorithm = "LN_COBYLA";
    ConstrainedQuadratic p;
    const Summary s = Solve(o, p);
    EXPECT_EQ(s.status, Status::kConverged) << s.FullReport();
    EXPECT_TRUE(s.feasible);
    ExpectNear1Percent(s, 0.5, 1.5, 0.5);
    EXPECT_NE(s.backend.find("penalty"), std::string::npos) << s.backend;
  }
}

TEST_F(NloptBackend, StochasticMethodsAreReproducibleWithASeed) {
  Options o = QuietOptions();
  o.algorithm = "GN_ISRES";
  o.polish = false;
  o.max_evaluations = 500;
  o.seed = 7;
  ConstrainedQuadratic p;
  const Summary a = Solve(o, p);
  const Summary b = Solve(o, p);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.evaluations, b.evaluations);
  o.seed = 8;
  const Summary c = Solve(o, p);
  EXPECT_NE(a.x, c.x);
}

}  // namespace
}  // namespace stepsynth::optimize
