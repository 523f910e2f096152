// One NLopt call (optimize/nlopt_call.cpp) on the analytic problems: native
// constraints and the penalty objective reach the optimum, the evaluation
// limit holds, a failed evaluation gets the call's value, and a bad algorithm
// name or a throwing problem becomes a result code, not an exception.
#include "optimize/nlopt_call.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

using testing::ConstrainedQuadratic;
using testing::HalfFailingQuadratic;
using testing::QuietOptions;

struct CallRun {
  NloptCallResult result;
  PointPtr best;
  int used = 0;
};

CallRun RunOn(const Problem& problem, const NloptCall& call, int limit = 400, std::vector<double> x0 = {-0.5, -0.5}) {
  const Options o = QuietOptions();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = limit;
  CallRun r;
  r.result = RunNlopt(ev, ctx, call, x0);
  r.best = ctx.best;
  r.used = ctx.used;
  return r;
}

TEST(NloptCall, CobylaWithNativeConstraintsReachesTheOptimum) {
  NloptCall call;
  call.algorithm = "LN_COBYLA";
  call.xtol_rel = 1e-6;
  const CallRun r = RunOn(ConstrainedQuadratic(), call);
  EXPECT_EQ(r.result.code, nlopt::XTOL_REACHED) << NloptResultName(r.result.code);
  ASSERT_TRUE(r.best);
  EXPECT_TRUE(r.best->feasible);
  EXPECT_NEAR(r.best->x[0], 0.5, 1e-3);
  EXPECT_NEAR(r.best->x[1], 1.5, 1e-3);
}

TEST(NloptCall, BobyqaWithThePenaltyObjectiveReachesTheOptimum) {
  NloptCall call;
  call.algorithm = "LN_BOBYQA";
  call.penalty = true;
  call.initial_step_share = 0.02;
  call.xtol_rel = 1e-8;
  const CallRun r = RunOn(ConstrainedQuadratic(), call);
  // The penalty optimum lies just outside the constraint; the best point by
  // the evaluator's merit is the best feasible one NLopt visited on the way.
  ASSERT_TRUE(r.best);
  EXPECT_TRUE(r.best->feasible);
  EXPECT_LT(r.best->evaluation.objective, 1.0) << "from 8.5 at the start, 0.5 at the optimum";
}

TEST(NloptCall, TheEvaluationLimitHolds) {
  NloptCall call;
  call.algorithm = "LN_COBYLA";
  const CallRun r = RunOn(ConstrainedQuadratic(), call, 7);
  EXPECT_LE(r.used, 7);
  EXPECT_EQ(r.result.code, nlopt::MAXEVAL_REACHED) << NloptResultName(r.result.code);
}

TEST(NloptCall, FailedEvaluationsAreAvoidedWithAFixedOrARelativeValue) {
  for (bool fixed : {true, false}) {
    NloptCall call;
    call.algorithm = "LN_COBYLA";
    call.xtol_rel = 1e-6;
    if (fixed) call.failed_value = 1e30;
    const CallRun r = RunOn(HalfFailingQuadratic(), call, 400, {0.9, 0.0});
    ASSERT_TRUE(r.best) << fixed;
    EXPECT_TRUE(r.best->ok);
    EXPECT_NEAR(r.best->x[0], 0.5, 0.01) << (fixed ? "fixed" : "relative");
    EXPECT_NEAR(r.best->x[1], 1.5, 0.01) << (fixed ? "fixed" : "relative");
  }
}

TEST(NloptCall, AnUnknownAlgorithmIsInvalidArgs) {
  NloptCall call;
  call.algorithm = "LN_NO_SUCH";
  const CallRun r = RunOn(ConstrainedQuadratic(), call);
  EXPECT_EQ(r.result.code, nlopt::INVALID_ARGS);
  EXPECT_NE(r.result.setup_error.find("LN_NO_SUCH"), std::string::npos) << r.result.setup_error;
  EXPECT_EQ(r.used, 0);
}

/// A problem whose evaluation throws (a broken contract): the evaluator turns
/// it into a failed point, so NLopt sees a bad value, never the exception.
class ThrowingProblem : public ConstrainedQuadratic {
 public:
  Evaluation Evaluate(const std::vector<double>&) const override { throw std::runtime_error("boom"); }
};

TEST(NloptCall, AThrowingProblemEndsAsAResultCode) {
  NloptCall call;
  call.algorithm = "LN_COBYLA";
  CallRun r;
  EXPECT_NO_THROW(r = RunOn(ThrowingProblem(), call, 20));
  ASSERT_TRUE(r.best);
  EXPECT_FALSE(r.best->ok);
  EXPECT_NE(r.best->evaluation.message.find("boom"), std::string::npos);
}

TEST(NloptCall, ResultNamesAreNloptsOwn) {
  EXPECT_STREQ(NloptResultName(nlopt::XTOL_REACHED), "XTOL_REACHED");
  EXPECT_STREQ(NloptResultName(12345), "unknown result");
}

}  // namespace
}  // namespace stepsynth::optimize
