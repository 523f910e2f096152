// The report payloads of the design questions carry what the report needs.
#include "problems/report_payloads.hpp"

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems {
namespace {

TEST(ReportPayloads, CompareHasOneLabelledResultPerDesign) {
  ComparedDesign d;
  d.name = "climber";
  d.scenario = stepsynth::testing::Climber();
  d.result = Simulate(d.scenario);
  const nlohmann::json p = CompareReportPayload({d, d}, "compare: x");
  EXPECT_EQ(p["kind"], "compare");
  EXPECT_EQ(p["title"], "compare: x");
  ASSERT_EQ(p["results"].size(), 2u);
  EXPECT_EQ(p["results"][0]["label"], "climber");
  EXPECT_EQ(p["results"][0]["outcome"], ToString(d.result.outcome));
}

TEST(ReportPayloads, SweepPointsWithoutAnAnswerHaveNoValue) {
  Answer a;
  a.spec.base.step.height_m = 0.05;
  a.verdict = "invalid at this step height";
  const nlohmann::json p = SweepReportPayload({a}, Objective::kSliderHeight, "p");
  EXPECT_EQ(p["kind"], "sweep");
  ASSERT_EQ(p["frontier"].size(), 1u);
  EXPECT_DOUBLE_EQ(p["frontier"][0]["step_height"].get<double>(), 0.05);
  EXPECT_TRUE(p["frontier"][0]["slider_height"].is_null());
  EXPECT_FALSE(p["frontier"][0].contains("result"));
}

TEST(ReportPayloads, OptimiseCarriesTheVerdictAndMujocosOpinion) {
  Answer a;
  a.best = stepsynth::testing::Climber();
  a.result = Simulate(a.best);
  a.verdict = "the optimum is NOT confirmed by MuJoCo (not_confirmed_by_mujoco)";
  a.unverified = Unverified::kNotConfirmed;
  SecondOpinion o;
  o.engine = "MuJoCo 2.2.2";
  o.outcome = Outcome::kFlippedForward;
  a.mujoco = o;
  const nlohmann::json p = OptimiseReportPayload(a);
  EXPECT_EQ(p["kind"], "optimise");
  EXPECT_EQ(p["verified"], false);
  EXPECT_EQ(p["verdict"], a.verdict);
  EXPECT_EQ(p["mujoco_check"]["outcome"], "flipped_forward");
  EXPECT_EQ(p["mujoco_check"]["confirmed"], false);
}

}  // namespace
}  // namespace stepsynth::problems
