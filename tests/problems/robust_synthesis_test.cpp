// The robust synthesis (problems/robust_synthesis.hpp): robust by default,
// the robust optimum of a problem whose answer is known in closed form,
// reproducible with any number of threads, verified on draws the search never
// saw, bounded by time, and stoppable with the best design so far.
#include "problems/robust_synthesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "optimize/solver.hpp"
#include "problems/problem_spec.hpp"
#include "problems/questions.hpp"
#include "problems/robust_requirement.hpp"
#include "robust/statistics.hpp"

namespace stepsynth::problems {
namespace {

namespace fs = std::filesystem;

fs::path WriteProblem(const std::string& name, const std::string& body) {
  // One directory per process: two builds running the suite at once must not share it.
  const fs::path dir = fs::temp_directory_path() / ("stepsynth_robust_synthesis_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << "base = \"" << STEPSYNTH_SOURCE_DIR << "/examples/climbing.toml\"\n" << body;
  return p;
}

// The climbing example with only its slider height free, on [0.23, 0.30] m:
// there it climbs for heights in one window [h_lo, h_hi] (about 0.238 to
// 0.26 m). The one uncertain input is the slider's mounting height itself,
// uniform +/- 5 mm: a design h climbs in the samples u with h + u >= h_lo, so
// with P = 0.9 the robust optimum is h_lo - 5 mm + 2 x 5 mm x 0.9 = h_lo + 4 mm,
// where the nominal one is h_lo.
constexpr double kHalfWidth = 0.005;
const std::string kRobustHeight = R"(
[requirements]
climb_margin = 0
success_probability = 0.9
robust_front_clearance = "-1 m"
robust_samples = 64
verification_samples = 400
[variables]
"slider.height" = [0.23, 0.30, 0.25]
[uncertainty]
"slider.height" = { uniform = ["-5 mm", "5 mm"] }
[solver]
max_evaluations = 600
max_time = 600
seed = 3
confirm_with_mujoco = false
)";

ProblemSpec RobustHeightSpec(int threads) {
  ProblemSpec spec = LoadProblemToml(WriteProblem("height.toml", kRobustHeight), Question::kShortestSlider);
  spec.solver.threads = threads;
  spec.solver.progress = false;
  spec.robust.search_margin = 0.0;  // the closed form below is for P itself
  return spec;
}

/// The lowest climbing height of the window, by bisection on the search's own scenario.
double LowerClimbingEdge(const ProblemSpec& spec) {
  ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  problem.SetSearchIntegrator(spec.search_integrator);
  problem.SetSearchRailFriction(spec.search_rail_friction);
  problem.SetSearchTolerance(spec.search_rtol);
  auto climbs = [&](double h) { return Simulate(problem.SearchScenario({h})).Climbed(); };
  double lo = 0.23, hi = 0.25;
  EXPECT_FALSE(climbs(lo));
  EXPECT_TRUE(climbs(hi));
  while (hi - lo > 1e-6) ((climbs(0.5 * (lo + hi))) ? hi : lo) = 0.5 * (lo + hi);
  return hi;
}

TEST(RobustSynthesis, IsTheDefaultAnswerOfAProblemThatSaysNothing) {
  const ProblemSpec spec = LoadProblemToml(WriteProblem("plain.toml", "[variables]\n\"slider.height\" = [0.23, 0.30]\n"),
                                           Question::kShortestSlider);
  EXPECT_TRUE(spec.robust.enabled());
  EXPECT_DOUBLE_EQ(spec.robust.success_probability, 0.95);
  EXPECT_FALSE(spec.robust.uncertainty_from_file) << "the default scatter of docs/robustness.md";
  EXPECT_EQ(spec.robust.verification_samples, 2000);
  EXPECT_EQ(spec.robust.engine_samples, 200);
  // Bounded by the wall clock, not by a hidden evaluation count.
  EXPECT_DOUBLE_EQ(spec.solver.max_time_s, 300.0);
  EXPECT_GE(spec.solver.max_evaluations, 100000000);
}

TEST(RobustSynthesis, ProbabilityZeroAsksForTheNominalDesignWithTheNominalBudget) {
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("nominal.toml", "[requirements]\nsuccess_probability = 0\n[variables]\n\"slider.height\" = [0.23, 0.30]\n"),
      Question::kShortestSlider);
  EXPECT_FALSE(spec.robust.enabled());
  EXPECT_DOUBLE_EQ(spec.solver.max_time_s, 120.0);
  EXPECT_GE(spec.solver.max_evaluations, 100000000);
}

TEST(RobustSynthesis, FindsTheClosedFormRobustOptimumOfOneUncertainHeight) {
  const ProblemSpec spec = RobustHeightSpec(2);
  const double h_lo = LowerClimbingEdge(spec);
  ASSERT_GT(h_lo, 0.232);
  // On the search's own samples the optimum is exact: at least ceil(0.9 n) of
  // the n draws u must reach h + u >= h_lo, so h* = h_lo - u_(k) with u_(k)
  // the (n - ceil(0.9 n) + 1)-th smallest draw.
  const auto set = MakeSearchSamples(spec.robust, spec.Space());
  ASSERT_EQ(set->space().parameters().size(), 1u);
  std::vector<double> u;  // the draws are offsets: u itself
  for (long i = 0; i < set->size(); ++i) u.push_back(set->draws(i)[0]);
  std::sort(u.begin(), u.end());
  const long n = set->size();
  const long required = static_cast<long>(std::ceil(0.9 * static_cast<double>(n) - 1e-9));
  const double on_the_samples = h_lo - u[static_cast<std::size_t>(n - required)];
  const double closed_form = h_lo - kHalfWidth + 2 * kHalfWidth * 0.9;  // h_lo + 4 mm
  EXPECT_NEAR(on_the_samples, closed_form, 1.5e-3) << "the search set is a fair sample of the scatter";

  const RobustSynthesisResult r = RobustSynthesise(spec, {});
  ASSERT_FALSE(r.summary.x.empty()) << r.summary.message;
  ASSERT_TRUE(r.summary.feasible) << r.summary.message << "\n" << r.trace.phases;
  // The search converges on its samples' optimum ...
  ASSERT_EQ(r.search_best.size(), 1u);
  EXPECT_NEAR(r.search_best[0], on_the_samples, 2e-4) << "h_lo " << h_lo << "\n" << r.trace.phases;
  // ... and the answer is the lowest candidate that keeps P on fresh draws:
  // the closed form, within what 400 fresh samples can tell apart (a
  // candidate below it is refused, as stage 4 is there to do).
  ASSERT_TRUE(r.check.passed) << r.check.why << "\n" << r.trace.phases;
  const double h = r.summary.x[0];
  EXPECT_NEAR(h, closed_form, 1.5e-3) << "h_lo " << h_lo << "\n" << r.trace.phases;
  EXPECT_GT(h, h_lo + 2e-3) << "a nominal answer would sit at the window's edge";
  ASSERT_TRUE(r.check.rigid.has_value());
  EXPECT_GE(r.check.rigid->probability, 0.9);
  const double p_expected = std::clamp((h + kHalfWidth - h_lo) / (2 * kHalfWidth), 0.0, 1.0);
  EXPECT_NEAR(r.check.rigid->probability, p_expected, 0.05);
}

TEST(RobustSynthesis, GivesTheSameAnswerWithOneAndTwoThreads) {
  ProblemSpec one = RobustHeightSpec(1), two = RobustHeightSpec(2);
  one.solver.max_evaluations = two.solver.max_evaluations = 300;
  const RobustSynthesisResult a = RobustSynthesise(one, {});
  const RobustSynthesisResult b = RobustSynthesise(two, {});
  ASSERT_EQ(a.summary.x.size(), 1u);
  ASSERT_EQ(b.summary.x.size(), 1u);
  EXPECT_EQ(a.summary.x[0], b.summary.x[0]);
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
  ASSERT_TRUE(a.check.rigid && b.check.rigid);
  EXPECT_EQ(a.check.rigid->climbed, b.check.rigid->climbed);
}

TEST(RobustSynthesis, VerifiesOnDrawsTheSearchNeverSaw) {
  const ProblemSpec spec = RobustHeightSpec(1);
  const auto search = MakeSearchSamples(spec.robust, spec.Space());
  const robust::RobustSampleSet fresh(robust::SampleSpace(spec.base, spec.robust.uncertainty),
                                      spec.robust.verification_samples, spec.robust.seed + 1);
  std::set<std::vector<double>> seen;
  for (long i = 0; i < search->size(); ++i) seen.insert(search->draws(i));
  for (long i = 0; i < fresh.size(); ++i) EXPECT_EQ(seen.count(fresh.draws(i)), 0u) << "fresh sample " << i;
}

TEST(RobustSynthesis, AStopRequestReturnsTheBestDesignSoFar) {
  ProblemSpec spec = RobustHeightSpec(2);
  optimize::ResetStop();
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    optimize::RequestStop();  // what SIGINT and SIGTERM do
  });
  const RobustSynthesisResult r = RobustSynthesise(spec, {});
  stopper.join();
  optimize::ResetStop();
  EXPECT_EQ(r.summary.status, optimize::Status::kInterrupted) << r.summary.message;
  EXPECT_EQ(r.summary.stopped_by, "interrupt");
  ASSERT_EQ(r.summary.x.size(), 1u) << "the best design so far, not nothing";
  EXPECT_FALSE(r.check.passed) << "an interrupted search is never verified";
}

TEST(RobustSynthesis, AMuJoCoFailureAllowanceIsAWilsonBoundOnTheEngineSamples) {
  RobustRequirement req;
  req.success_probability = 0.95;
  req.engine_allowance = 0.05;
  const long f = MaxEngineFailures(req, 200);
  EXPECT_GE(robust::WilsonInterval(200 - f, 200).first, 0.90);
  EXPECT_LT(robust::WilsonInterval(200 - f - 1, 200).first, 0.90);
}

}  // namespace
}  // namespace stepsynth::problems
