// The report payloads of the design questions carry what the report needs.
#include "problems/report_payloads.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "io/units.hpp"
#include "optimize/history.hpp"
#include "report/report_html.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/problems/sweep_point_answer.hpp"

namespace stepsynth::problems {
namespace {

TEST(ReportPayloads, CompareHasOneLabelledResultPerDesign) {
  ComparedDesign d;
  d.name = "climber";
  d.scenario = stepsynth::testing::Climber();
  d.result = Simulate(d.scenario);
  const nlohmann::json p = CompareReportPayload(CompareToJson({d, d}), "compare: x");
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
  const nlohmann::json p = SweepReportPayload(SweepToJson({a}, SweepSpec{}));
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
  const nlohmann::json p = OptimiseReportPayload(AnswerToJson(a));
  EXPECT_EQ(p["kind"], "optimise");
  EXPECT_EQ(p["verified"], false);
  EXPECT_EQ(p["verdict"], a.verdict);
  EXPECT_EQ(p["mujoco_check"]["outcome"], "flipped_forward");
  EXPECT_EQ(p["mujoco_check"]["confirmed"], false);
  EXPECT_TRUE(p["optimality"].is_null());  // no check was made
}

TEST(ReportPayloads, OptimiseCarriesTheKktCheck) {
  Answer a;
  a.best = stepsynth::testing::Climber();
  a.result = Simulate(a.best);
  optimize::KktCheck k;
  k.checked = true;
  k.feasible = true;
  k.local_optimum = true;
  k.tolerance = 1e-3;
  k.residual = 2e-9;
  k.active_bounds = {"slider.height (lower)"};
  a.optimality = k;
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_EQ(j["optimality"]["kkt_residual"], 2e-9);
  EXPECT_EQ(j["optimality"]["active_bounds"][0], "slider.height (lower)");
  EXPECT_EQ(j["optimality"]["verdict"], "local optimum (KKT residual 2e-09 <= 1e-03)");
  const nlohmann::json p = OptimiseReportPayload(j);
  EXPECT_EQ(p["optimality"], j["optimality"]);
  EXPECT_NE(a.Report().find("optimality: local optimum (KKT residual 2e-09 <= 1e-03); active bounds: slider.height (lower); "
                            "active constraints: none"),
            std::string::npos) << a.Report();
}

/// An answer with a result and `evaluations` evaluations in its history: a
/// falling objective, infeasible for the first tenth of the search.
Answer LongSearch(int evaluations) {
  Answer a;
  a.spec.name = "long search";
  a.best = stepsynth::testing::Climber();
  a.result = Simulate(a.best);
  a.verification = a.result;
  a.summary.x = {a.best.slider.height_m};
  a.summary.objective = a.best.slider.height_m;
  a.summary.feasible = true;
  a.summary.evaluations = evaluations;
  for (int i = 1; i <= evaluations; ++i) {
    const double progress = static_cast<double>(i) / evaluations;
    a.summary.history.push_back({i, 0.2 + 0.1 * std::exp(-5 * progress) + 0.01 * ((static_cast<long>(i) * 7919) % 13) / 13.0,
                                 progress < 0.1 ? -1.0 + progress : 0.001 * ((static_cast<long>(i) * 104729) % 7), true});
  }
  return a;
}

// Issue 27: a 100,000-evaluation run wrote a 14 MB JSON and a 10 MB report.
// Both go through the writers (AnswerToJson thins the history; the page
// thins the trajectories): each must stay under 1 MB.
TEST(ReportPayloads, AHundredThousandEvaluationAnswerWritesUnderAMegabyteOfJsonAndOfReport) {
  const Answer a = LongSearch(100000);
  const nlohmann::json json = AnswerToJson(a);
  const std::string written = json.dump(2) + "\n";  // as `optimise --json` writes it
  const std::string page = RenderReportHtml(OptimiseReportPayload(json));
  RecordProperty("json_bytes", static_cast<int>(written.size()));
  RecordProperty("report_bytes", static_cast<int>(page.size()));
  EXPECT_LT(written.size(), 1000000u);
  EXPECT_LT(page.size(), 1000000u);
  EXPECT_EQ(json["history_evaluations"], 100000);
  EXPECT_LE(json["history"].size(), optimize::kHistoryEntriesKept + 2);
  // The convergence the page draws ends at the last evaluation, at the best.
  const nlohmann::json payload = ExtractReportPayload(page);
  EXPECT_EQ(payload["history"].back()["evaluation"], 100000);
  EXPECT_EQ(payload["designs"][0]["label"], a.best.name);
}

TEST(ReportPayloads, EveryJsonTheDesignCommandsWriteBecomesItsPayloadWithOrWithoutAKind) {
  const Answer a = LongSearch(50);
  nlohmann::json answer = AnswerToJson(a);
  EXPECT_EQ(answer["kind"], "optimise");
  EXPECT_EQ(ReportPayloadOf(answer, "a.json")["designs"][0]["result"]["outcome"], "climbed");
  answer.erase("kind");  // a file written before the key was added
  EXPECT_EQ(ReportPayloadOf(answer, "a.json")["kind"], "optimise");

  SweepSpec spec;
  spec.from = spec.to = 0.04;
  nlohmann::json sweep = SweepToJson({a}, spec);
  EXPECT_EQ(sweep["kind"], "sweep");
  sweep.erase("kind");
  const nlohmann::json frontier = ReportPayloadOf(sweep, "s.json");
  EXPECT_EQ(frontier["kind"], "sweep");
  EXPECT_DOUBLE_EQ(frontier["frontier"][0]["slider_height"].get<double>(), a.best.slider.height_m);
  EXPECT_EQ(frontier["frontier"][0]["result"]["outcome"], "climbed");

  ComparedDesign d;
  d.name = "climber";
  d.scenario = a.best;
  d.result = a.result;
  nlohmann::json compare = CompareToJson({d});
  EXPECT_EQ(compare["kind"], "compare");
  compare.erase("kind");
  const nlohmann::json side_by_side = ReportPayloadOf(compare, "designs.json");
  EXPECT_EQ(side_by_side["kind"], "compare");
  EXPECT_EQ(side_by_side["title"], "compare: designs.json");
  EXPECT_EQ(side_by_side["results"][0]["label"], "climber");

  // What the page reads as it is passes unchanged.
  const nlohmann::json robustness = {{"kind", "robustness"}, {"probability", 0.5}};
  EXPECT_EQ(ReportPayloadOf(robustness, "r.json"), robustness);
}

/// A sweep at `accel_g` (accel and brake) of two heights, each with the
/// climber's climb: at 40 mm a verified, MuJoCo-confirmed slider of `low_m`;
/// at 50 mm a feasible `high_m` that MuJoCo did not confirm.
nlohmann::json TwoHeightSweep(double accel_g, double low_m, double high_m) {
  static const Result climb = Simulate(stepsynth::testing::Climber());
  auto point = [&](double step_m, double slider_m, bool confirmed) {
    Answer a = testing::SweepPointAnswer(step_m, slider_m, accel_g, accel_g, confirmed, confirmed);
    a.spec.name = "two heights";
    a.result = a.verification = climb;
    return a;
  };
  SweepSpec spec;
  spec.from = 0.04, spec.to = 0.05, spec.step = 0.01;
  return SweepToJson({point(0.04, low_m, true), point(0.05, high_m, false)}, spec);
}

// Issue 25: `stepsynth report SWEEP.json SWEEP.json` draws one frontier, a
// curve per sweep labelled as frontier.svg labels it, each with its points.
TEST(ReportPayloads, TwoSweepsAreTwoLabelledCurvesWithTheirPoints) {
  const nlohmann::json p = ReportPayloadOfFiles({{"f05.json", TwoHeightSweep(0.5, 0.10, 0.16)},
                                                 {"f07.json", TwoHeightSweep(0.7, 0.06, 0.09)}});
  EXPECT_EQ(p["kind"], "sweep");
  EXPECT_EQ(p["objective"], "slider_height");
  EXPECT_FALSE(p.contains("frontier"));
  ASSERT_EQ(p["curves"].size(), 2u);
  const double want[2][2] = {{0.10, 0.16}, {0.06, 0.09}};
  for (int c = 0; c < 2; ++c) {
    const nlohmann::json& curve = p["curves"][c];
    EXPECT_EQ(curve["label"], c == 0 ? "0.5 g" : "0.7 g");
    EXPECT_EQ(curve["source"], c == 0 ? "f05.json" : "f07.json");
    ASSERT_EQ(curve["frontier"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const nlohmann::json& pt = curve["frontier"][i];
      EXPECT_DOUBLE_EQ(pt["step_height"].get<double>(), i == 0 ? 0.04 : 0.05);
      EXPECT_DOUBLE_EQ(pt["slider_height"].get<double>(), want[c][i]);
      EXPECT_EQ(pt["feasible"], true);
      EXPECT_EQ(pt["verified"], i == 0);  // the filled marker and the open one
      EXPECT_EQ(pt["mujoco_confirmed"], i == 0);
      EXPECT_EQ(pt["result"]["outcome"], "climbed");
    }
  }
  // The page embeds both curves, their climbs thinned and drawn.
  const nlohmann::json embedded = ExtractReportPayload(RenderReportHtml(p));
  ASSERT_EQ(embedded["curves"].size(), 2u);
  EXPECT_EQ(embedded["curves"][1]["label"], "0.7 g");
  EXPECT_TRUE(embedded["curves"][1]["frontier"][0]["result"].contains("drawing"));
}

TEST(ReportPayloads, OneFileIsTheSinglePageAsBefore) {
  const nlohmann::json sweep = TwoHeightSweep(0.5, 0.10, 0.16);
  EXPECT_EQ(ReportPayloadOfFiles({{"s.json", sweep}}), ReportPayloadOf(sweep, "s.json"));
  EXPECT_TRUE(ReportPayloadOfFiles({{"s.json", sweep}}).contains("frontier"));
}

TEST(ReportPayloads, ASweepAndARobustnessSummaryAreRefusedNamingTheFile) {
  const nlohmann::json robustness = {{"kind", "robustness"}, {"probability", 0.5}, {"wilson95", {0.4, 0.6}},
                                     {"outcomes", nlohmann::json::object()}, {"samples", 8}};
  try {
    ReportPayloadOfFiles({{"s.json", TwoHeightSweep(0.5, 0.10, 0.16)}, {"p.json", robustness}});
    FAIL() << "a robustness summary was drawn as a frontier curve";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: not a sweep but of kind \"robustness\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::problems
