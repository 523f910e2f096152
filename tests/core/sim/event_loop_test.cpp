// The run budgets of the event loop (issue 14): every integrator stops at its
// step budget or wall-clock budget with a message naming it, and a failed run
// reports its margins as unknown.
#include "core/sim/event_loop.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

using testing::ThesisFinal;

double Seconds(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void ExpectBudgetFailure(const Scenario& sc, const std::string& budget) {
  const auto start = std::chrono::steady_clock::now();
  const Result r = Simulate(sc);
  EXPECT_LT(Seconds(start), 10.0) << "a budget must end the run quickly";
  EXPECT_EQ(r.outcome, Outcome::kSolverFailure);
  EXPECT_NE(r.message.find(budget), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("try"), std::string::npos) << "the message says what to try: " << r.message;
  EXPECT_FALSE(r.margins_known);
  EXPECT_EQ(r.WarningCount(WarningKind::kBudgetExhausted), 1);
}

TEST(EventLoopBudget, TinyMaxStepEndsAtTheStepBudget) {
  Scenario sc = ThesisFinal();
  sc.simulation.max_step_s = 1e-9;  // the least the schema allows: 3e9 steps for the run
  sc.simulation.max_steps = 2000;
  ExpectBudgetFailure(sc, "simulation.max_steps");
}

TEST(EventLoopBudget, TinyEulerStepEndsAtTheStepBudget) {
  Scenario sc = ThesisFinal();
  sc.simulation.integrator = IntegratorKind::kEuler;
  sc.simulation.dt_s = 1e-9;  // the least the schema allows
  sc.simulation.max_steps = 2000;
  ExpectBudgetFailure(sc, "simulation.max_steps");
  sc.simulation.model = ModelFamily::kThesis;  // the program replay has the same budget
  ExpectBudgetFailure(sc, "simulation.max_steps");
}

TEST(EventLoopBudget, TinyAtolEndsAtTheStepBudget) {
  Scenario sc = ThesisFinal();
  sc.simulation.atol = 1e-14;  // the least the schema allows
  sc.simulation.rtol = 1e-14;
  sc.simulation.max_steps = 400;  // the default tolerances need 301 steps
  ExpectBudgetFailure(sc, "simulation.max_steps");
}

TEST(EventLoopBudget, WallClockBudget) {
  Scenario sc = ThesisFinal();
  sc.simulation.max_step_s = 1e-9;  // the least the schema allows: 3e9 steps for the run  // would run for ever
  sc.simulation.max_steps = 1000000000000L;  // the most the schema allows
  sc.simulation.max_wall_time_s = 0.2;
  ExpectBudgetFailure(sc, "simulation.max_wall_time = 0.2 s");
  sc.simulation.model = ModelFamily::kThesis;
  ExpectBudgetFailure(sc, "simulation.max_wall_time = 0.2 s");
}

// The wall-clock budget names the key of the scenario file and advises
// raising it: wall time says nothing of stiffness (no "bdf" advice).
TEST(EventLoopBudget, TheWallClockMessageNamesTheFileKeyAndPointsAtTheBudget) {
  Scenario sc = ThesisFinal();
  sc.simulation.max_step_s = 1e-9;
  sc.simulation.max_steps = 1000000000000L;
  sc.simulation.max_wall_time_s = 1e-9;
  const Result r = Simulate(sc);
  ASSERT_EQ(r.outcome, Outcome::kSolverFailure);
  EXPECT_EQ(r.message.find("max_wall_time_s"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("bdf"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("try a larger simulation.max_wall_time"), std::string::npos) << r.message;
}

// A profile of many knots makes many roots of the measuring guards (peaks of
// theta and delta) and few events: the Zeno guard counts events only.
TEST(EventLoopBudget, ManyKnotsWithFewEventsAreNotZeno) {
  Scenario sc = ThesisFinal();
  sc.step.height_m = 0.0;  // flat ground: no contact events from the step
  std::vector<AccelerationProfile::Knot> knots;
  for (int i = 0; i < 4000; ++i) knots.push_back({i * 5e-4, (i / 2) % 2 == 0 ? 0.3 : -0.3});
  sc.profile = AccelerationProfile(knots);
  sc.simulation.duration_s = 2.0;
  sc.simulation.sample_rate_hz = 0.0;
  const Result r = Simulate(sc);
  EXPECT_EQ(r.message.find("Zeno"), std::string::npos) << r.message << " (" << r.events.size() << " events)";
  EXPECT_LT(r.events.size(), 1000u);
}

TEST(EventLoopBudget, TooManySamplesAreRefusedBeforeTheRun) {
  Scenario sc = ThesisFinal();
  sc.simulation.sample_rate_hz = 1e9;
  try {
    Simulate(sc);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("simulation.sample_rate"), std::string::npos) << m;
    EXPECT_NE(m.find("simulation.duration"), std::string::npos) << m;
    EXPECT_NE(m.find("simulation.max_samples"), std::string::npos) << m;
  }
}

TEST(EventLoopBudget, AFailedRunReportsItsMarginsAsUnknown) {
  Scenario sc = ThesisFinal();
  sc.simulation.max_step_s = 1e-9;  // the least the schema allows: 3e9 steps for the run
  sc.simulation.max_steps = 100;
  const Result r = Simulate(sc);
  ASSERT_FALSE(r.margins_known);
  const std::string brief = r.BriefReport();
  EXPECT_EQ(brief.find(" OK"), std::string::npos) << brief;
  EXPECT_NE(brief.find("unknown"), std::string::npos) << brief;
  const nlohmann::json j = ResultToJson(r, sc);
  EXPECT_TRUE(j["margins"]["climb_margin"].is_null());
  EXPECT_TRUE(j["margins"]["tip_margin"].is_null());
  ASSERT_TRUE(j["warnings"].is_array());
  EXPECT_EQ(j["warnings"][0]["kind"], "budget_exhausted");
}

TEST(EventLoopBudget, ANormalRunStaysWithinTheDefaults) {
  const Result r = Simulate(ThesisFinal());
  EXPECT_TRUE(r.margins_known);
  EXPECT_NE(r.outcome, Outcome::kSolverFailure);
  EXPECT_EQ(r.WarningCount(WarningKind::kBudgetExhausted), 0);
}

}  // namespace
}  // namespace stepsynth
