// Phase 3 of the synthesis (problems/synthesis_phases.hpp): with
// solver.polish = "gradient" the polish runs on the given gradients; when it
// cannot proceed from a start (no gradients there, or none for the problem)
// it falls back to COBYLA, and the trace says so; "ipopt" and "mma" run the
// same polish with Ipopt and LD_MMA, and the solvers' own end statuses reach
// the answer's message; "cobyla" runs COBYLA alone.
#include "problems/synthesis_phases.hpp"

#include <cmath>
#include <optional>
#include <utility>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth::problems::synthesis_phases {
namespace {

/// min (x-1)^2 + (y-2)^2  s.t.  x + y <= 2: optimum (0.5, 1.5).
class Quadratic : public optimize::Problem {
 public:
  std::vector<optimize::Variable> Variables() const override {
    return {{"x", "m", -1.0, 3.0, -0.5, 0.0}, {"y", "m", -1.0, 3.0, -0.5, 0.0}};
  }
  std::vector<std::string> ConstraintNames() const override { return {"sum_limit"}; }
  optimize::Evaluation Evaluate(const std::vector<double>& x) const override {
    optimize::Evaluation e;
    e.objective = std::pow(x[0] - 1.0, 2) + std::pow(x[1] - 2.0, 2);
    e.constraints = {2.0 - x[0] - x[1]};
    return e;
  }
};

optimize::PointGradients Exact(const std::vector<double>& x, const optimize::Point&) {
  optimize::PointGradients g;
  g.ok = true;
  g.objective = {2 * (x[0] - 1.0), 2 * (x[1] - 2.0)};
  g.constraints = {{-1.0, -1.0}};
  g.known = {true};
  g.sequence = "one mode";
  return g;
}

struct PolishFixture : ::testing::Test {
  Quadratic problem;
  optimize::Options options = [] {
    optimize::Options o;
    o.progress = false;
    o.max_evaluations = 4000;
    return o;
  }();
  SynthesisOptions tuning = [] {
    SynthesisOptions t;
    t.polish_starts = 1;
    return t;
  }();
  SynthesisTrace trace;

  std::vector<PointPtr> PolishFrom(synthesis_phases::Run& run, std::vector<double> x) {
    optimize::StartContext ctx;
    ctx.limit = 10;
    return PolishPhase(run, {run.ev.Evaluate(x, ctx)}, 2000);
  }
};

TEST_F(PolishFixture, TheGradientPolishRunsOnTheGivenGradients) {
  optimize::Evaluator ev(problem, options, nullptr);
  synthesis_phases::Run run{ev, options, tuning, trace};
  run.gradients = Exact;
  const std::vector<PointPtr> out = PolishFrom(run, {-0.5, -0.5});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0]->x[0], 0.5, 1e-5);
  EXPECT_EQ(trace.gradient_polishes, 1);
  EXPECT_EQ(trace.polish_fallbacks, 0);
  EXPECT_NE(trace.phases.find("LD_SLSQP on exact gradients: converged"), std::string::npos) << trace.phases;
  EXPECT_NE(trace.phases.find("local optimum (KKT residual"), std::string::npos) << trace.phases;
}

TEST_F(PolishFixture, IpoptAndMmaRunTheSamePolishWithTheirOwnSolver) {
  for (const auto& [method, name] : {std::pair{PolishMethod::kIpopt, "ipopt"}, std::pair{PolishMethod::kMma, "LD_MMA"}}) {
    SynthesisTrace t;
    SynthesisOptions tuned = tuning;
    tuned.polish = method;
    tuned.gradient_polish.max_subproblems = 40;
    optimize::Evaluator ev(problem, options, nullptr);
    synthesis_phases::Run run{ev, options, tuned, t};
    run.gradients = Exact;
    const std::vector<PointPtr> out = PolishFrom(run, {-0.5, -0.5});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0]->x[0], 0.5, 1e-5) << t.phases;
    EXPECT_EQ(t.gradient_polishes, 1);
    EXPECT_EQ(t.polish_fallbacks, 0);
    EXPECT_NE(t.phases.find(std::string(name) + " on exact gradients: converged"), std::string::npos) << t.phases;
    ASSERT_EQ(t.polish_ends.size(), 1u);
    EXPECT_NE(t.phases.find("last " + t.polish_ends[0]), std::string::npos) << t.phases;
    EXPECT_EQ(PolishEnds(t), "; the gradient polishes' solvers ended: " + t.polish_ends[0]);
  }
}

TEST(PolishEnds, CountsEachSolverStatusInOrderOfFirstAppearance) {
  SynthesisTrace t;
  EXPECT_EQ(PolishEnds(t), "");
  t.polish_ends = {"Solve_Succeeded", "User_Requested_Stop", "Solve_Succeeded"};
  EXPECT_EQ(PolishEnds(t), "; the gradient polishes' solvers ended: Solve_Succeeded x 2, User_Requested_Stop");
}

TEST(PolishMethodNames, EveryNameReadsBackAndEveryGradientMethodHasItsAlgorithm) {
  for (const char* name : EnumNames(PolishMethod{})) {
    const std::optional<PolishMethod> m = PolishMethodNamed(name);
    ASSERT_TRUE(m) << name;
    EXPECT_STREQ(ToString(*m), name);
  }
  EXPECT_FALSE(PolishMethodNamed("slsqp"));
  EXPECT_STREQ(GradientAlgorithm(PolishMethod::kGradient), "LD_SLSQP");
  EXPECT_STREQ(GradientAlgorithm(PolishMethod::kIpopt), "ipopt");
  EXPECT_STREQ(GradientAlgorithm(PolishMethod::kMma), "LD_MMA");
  EXPECT_EQ(GradientAlgorithm(PolishMethod::kCobyla), nullptr);
  EXPECT_EQ(PolishMethodChoices(), "\"gradient\", \"ipopt\", \"mma\" or \"cobyla\"");
}

TEST_F(PolishFixture, NoGradientsAtTheStartFallBackToCobylaAndSaySo) {
  optimize::Evaluator ev(problem, options, nullptr);
  synthesis_phases::Run run{ev, options, tuning, trace};
  run.gradients = [](const std::vector<double>&, const optimize::Point&) {
    optimize::PointGradients g;
    g.why = "the run does not climb (front_blocked): its progress has no gradient";
    return g;
  };
  const std::vector<PointPtr> out = PolishFrom(run, {-0.5, -0.5});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0]->x[0], 0.5, 1e-2);  // COBYLA gets there too, less precisely
  EXPECT_EQ(trace.gradient_polishes, 1);
  EXPECT_EQ(trace.polish_fallbacks, 1);
  EXPECT_NE(trace.phases.find("gradient polish cannot proceed (no gradients at the start: the run does not climb"),
            std::string::npos) << trace.phases;
  EXPECT_NE(trace.phases.find("fell back to LN_COBYLA: LN_COBYLA:"), std::string::npos) << trace.phases;
}

TEST_F(PolishFixture, AProblemWithoutGradientsFallsBackWithItsReason) {
  optimize::Evaluator ev(problem, options, nullptr);
  synthesis_phases::Run run{ev, options, tuning, trace};
  run.no_gradients_reason = "solver.landing: no gradient";
  PolishFrom(run, {-0.5, -0.5});
  EXPECT_EQ(trace.polish_fallbacks, 1);
  EXPECT_NE(trace.phases.find("gradient polish cannot proceed (solver.landing: no gradient), fell back to LN_COBYLA"),
            std::string::npos) << trace.phases;
}

TEST_F(PolishFixture, CobylaAloneWhenAsked) {
  tuning.polish = PolishMethod::kCobyla;
  optimize::Evaluator ev(problem, options, nullptr);
  synthesis_phases::Run run{ev, options, tuning, trace};
  run.gradients = Exact;
  PolishFrom(run, {-0.5, -0.5});
  EXPECT_EQ(trace.gradient_polishes, 0);
  EXPECT_EQ(trace.polish_fallbacks, 0);
  EXPECT_EQ(trace.phases.find("gradient"), std::string::npos) << trace.phases;
}

}  // namespace
}  // namespace stepsynth::problems::synthesis_phases
