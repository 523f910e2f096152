// The robust synthesis (problems/robust_synthesis.hpp): robust by default,
// the robust optimum of a problem whose answer is known in closed form,
// reproducible with any number of threads, verified on draws the search never
// saw, bounded by counts whatever the machine's load, capped by time (and
// then saying so), and stoppable with the best design so far.
#include "problems/robust_synthesis.hpp"

#include <algorithm>
#include <atomic>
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
  // Bounded by counts, stage by stage (no cap in all), with the wall clock a
  // safety cap far above what the counts take (about 450 s on 2 idle cores).
  EXPECT_GE(spec.solver.max_evaluations, kUnboundedEvaluations);
  EXPECT_EQ(spec.robust_synthesis.nominal_evaluations, 100000);
  EXPECT_EQ(spec.robust_synthesis.robust_evaluations, 12000);
  EXPECT_EQ(spec.robust_synthesis.verify_candidates, 4);
  EXPECT_DOUBLE_EQ(spec.solver.max_time_s, 7200.0);
}

TEST(RobustSynthesis, ProbabilityZeroAsksForTheNominalDesignWithTheNominalBudget) {
  const ProblemSpec spec = LoadProblemToml(
      WriteProblem("nominal.toml", "[requirements]\nsuccess_probability = 0\n[variables]\n\"slider.height\" = [0.23, 0.30]\n"),
      Question::kShortestSlider);
  EXPECT_FALSE(spec.robust.enabled());
  // The nominal synthesis's count (about 120 s on 2 idle cores) under the same cap.
  EXPECT_EQ(spec.solver.max_evaluations, 250000);
  EXPECT_DOUBLE_EQ(spec.solver.max_time_s, 7200.0);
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

/// The robust height problem with the default, counted budget (no explicit
/// max_evaluations), its counts scaled down to a test's size.
ProblemSpec CountedSpec(int threads) {
  ProblemSpec spec = RobustHeightSpec(threads);
  spec.solver.max_evaluations = kUnboundedEvaluations;
  spec.robust_synthesis.nominal_evaluations = 200;
  spec.robust_synthesis.nominal_evaluations_without_climbers = 400;
  spec.robust_synthesis.nominal_round_evaluations = 100;
  spec.robust_synthesis.robust_evaluations = 120;
  return spec;
}

/// Two threads that keep both cores busy while alive: the machine's load.
class Load {
 public:
  Load() {
    for (auto& t : burners_)
      t = std::thread([this] {
        volatile double x = 1.0;
        while (!stop_.load()) x = x * 1.0000001 + 1e-9;
      });
  }
  ~Load() {
    stop_ = true;
    for (auto& t : burners_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread burners_[2];
};

TEST(RobustSynthesis, TheCountsNotTheClockEndEveryStage) {
  const ProblemSpec spec = CountedSpec(2);
  const RobustSynthesisResult r = RobustSynthesise(spec, {});
  ASSERT_EQ(r.summary.x.size(), 1u) << r.summary.message;
  EXPECT_TRUE(r.time_capped.empty()) << r.time_capped;
  EXPECT_NE(r.summary.stopped_by, "time") << r.summary.message;
  EXPECT_EQ(r.summary.message.find("wall-clock cap"), std::string::npos) << r.summary.message;
  EXPECT_LE(r.stage_evaluations[0], spec.robust_synthesis.nominal_evaluations_without_climbers) << r.trace.phases;
  EXPECT_LE(r.stage_evaluations[1] + r.stage_evaluations[2], spec.robust_synthesis.robust_evaluations) << r.trace.phases;
}

TEST(RobustSynthesis, GivesTheSameAnswerOnAnIdleAndOnALoadedMachine) {
  // The same seed and counts: one thread on an idle machine, then two threads
  // while two more keep both cores busy (each evaluation takes longer, the
  // order of completion changes); the answer must not move.
  const RobustSynthesisResult idle = RobustSynthesise(CountedSpec(1), {});
  RobustSynthesisResult loaded;
  {
    const Load load;
    loaded = RobustSynthesise(CountedSpec(2), {});
  }
  ASSERT_EQ(idle.summary.x.size(), 1u) << idle.summary.message;
  ASSERT_EQ(loaded.summary.x.size(), 1u) << loaded.summary.message;
  EXPECT_EQ(idle.summary.x[0], loaded.summary.x[0]);
  EXPECT_EQ(idle.summary.evaluations, loaded.summary.evaluations);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(idle.stage_evaluations[k], loaded.stage_evaluations[k]) << "stage " << k + 1;
    EXPECT_EQ(idle.stage_samples[k], loaded.stage_samples[k]) << "stage " << k + 1;
  }
  EXPECT_EQ(idle.check.passed, loaded.check.passed);
  ASSERT_TRUE(idle.check.rigid && loaded.check.rigid);
  EXPECT_EQ(idle.check.rigid->climbed, loaded.check.rigid->climbed);
}

TEST(RobustSynthesis, AnAnswerTheWallClockCapEndedSaysItIsNotReproducible) {
  ProblemSpec spec = CountedSpec(1);
  spec.robust_synthesis.nominal_evaluations = spec.robust_synthesis.nominal_evaluations_without_climbers = 10000000;
  spec.robust_synthesis.nominal_round_evaluations = 10000000;
  spec.robust_synthesis.robust_evaluations = 10000000;
  spec.solver.max_time_s = 0.5;  // far below what these counts take
  const RobustSynthesisResult r = RobustSynthesise(spec, {});
  ASSERT_EQ(r.summary.x.size(), 1u) << r.summary.message;
  EXPECT_FALSE(r.time_capped.empty());
  EXPECT_EQ(r.summary.stopped_by, "time");
  EXPECT_NE(r.summary.message.find("ended by the wall-clock cap (solver.max_time = 0.5 s, in stage "), std::string::npos)
      << r.summary.message;
  EXPECT_NE(r.summary.message.find("not reproducible"), std::string::npos) << r.summary.message;
  // The sentence a user reads says it too.
  const Answer a = SolveProblem(spec);
  EXPECT_NE(a.verdict.find("ended by the wall-clock cap (solver.max_time = 0.5 s), not by its evaluation counts: not "
                           "reproducible"),
            std::string::npos)
      << a.verdict;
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
