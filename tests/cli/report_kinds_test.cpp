// `stepsynth report` and `stepsynth plot` read every JSON stepsynth writes
// (issue 27): simulate, optimise, optimise --sweep, compare, robustness,
// merge, crosscheck, sensitivities, robustness --form. Each kind is made from the examples by the command that
// writes it, then rendered; the page must embed that kind and `plot` must
// draw the figures of that kind.
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth::testing {
namespace {

class ReportKinds : public CliTest {
 protected:
  ReportKinds() : CliTest("stepsynth_report_kinds") {}

  /// Runs `command` (which writes `json`), then `report` and `plot` of it;
  /// checks the page's kind and the figure files.
  void RendersAs(const std::string& command, const std::string& json, const std::string& kind,
                 const std::set<std::string>& figures) {
    const CliRun made = Run(command);
    ASSERT_EQ(made.exit_code, 0) << command << "\n" << made.out << made.err;
    const std::string page = (dir_ / (kind + ".html")).string();
    const CliRun report = Run("report '" + json + "' -o '" + page + "'");
    ASSERT_EQ(report.exit_code, 0) << report.err;
    const std::string html = ReadFile(page);
    EXPECT_NE(html.find("\"kind\":\"" + kind + "\""), std::string::npos) << "the page of " << json << " is not a " << kind << " page";
    const std::filesystem::path svg = dir_ / ("svg_" + kind);
    const CliRun plot = Run("plot '" + json + "' --svg '" + svg.string() + "'");
    ASSERT_EQ(plot.exit_code, 0) << plot.err;
    std::set<std::string> drawn;
    for (const auto& f : std::filesystem::directory_iterator(svg)) drawn.insert(f.path().filename().string());
    EXPECT_EQ(drawn, figures);
    for (const std::string& f : drawn) EXPECT_NE(ReadFile(svg / f).find("</svg>"), std::string::npos) << f;
  }

  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(ReportKinds, Simulate) {
  RendersAs("simulate '" + Example("thesis_final.toml") + "' --json '" + Out("r.json") + "'", Out("r.json"), "simulate",
            {"theta.svg", "delta.svg"});
}

TEST_F(ReportKinds, OptimiseDrawsItsConvergence) {
  RendersAs("optimise shortest-slider '" + Example("problems/my_robot.toml") +
                "' --max-evaluations 40 --threads 1 --no-mujoco --quiet --json '" + Out("a.json") + "'",
            Out("a.json"), "optimise", {"convergence.svg", "theta.svg", "delta.svg"});
  // Best so far against evaluations: the series are named so.
  const std::string convergence = ReadFile(dir_ / "svg_optimise" / "convergence.svg");
  EXPECT_NE(convergence.find("best feasible slider_height"), std::string::npos);
}

TEST_F(ReportKinds, Sweep) {
  RendersAs("optimise shortest-slider '" + Example("problems/my_robot.toml") +
                "' --max-evaluations 20 --threads 1 --no-mujoco --quiet --sweep step.height=4cm:5cm:1cm --json '" +
                Out("s.json") + "'",
            Out("s.json"), "sweep", {"frontier.svg"});
}

TEST_F(ReportKinds, Compare) {
  RendersAs("compare '" + Example("problems/compare.toml") + "' --no-mujoco --json '" + Out("c.json") + "'", Out("c.json"),
            "compare", {"theta.svg", "delta.svg"});
}

TEST_F(ReportKinds, RobustnessDrawsItsOutcomeHistogram) {
  RendersAs("robustness '" + Example("climbing.toml") + "' --samples 12 --threads 1 --quiet --json '" + Out("p.json") + "'",
            Out("p.json"), "robustness", {"outcomes.svg", "sensitivity.svg"});
  const std::string outcomes = ReadFile(dir_ / "svg_robustness" / "outcomes.svg");
  EXPECT_NE(outcomes.find("class=\"bar\""), std::string::npos);
  EXPECT_NE(outcomes.find("climbed"), std::string::npos);
}

TEST_F(ReportKinds, Merge) {
  const std::string shard = "robustness '" + Example("climbing.toml") + "' --samples 12 --threads 1 --quiet --shard ";
  ASSERT_EQ(Run(shard + "1/2 --json '" + Out("1.jsonl") + "'").exit_code, 0);
  ASSERT_EQ(Run(shard + "2/2 --json '" + Out("2.jsonl") + "'").exit_code, 0);
  RendersAs("merge '" + Out("1.jsonl") + "' '" + Out("2.jsonl") + "' --json '" + Out("m.json") + "'", Out("m.json"),
            "robustness", {"outcomes.svg", "sensitivity.svg"});
}

TEST_F(ReportKinds, Crosscheck) {
  RendersAs("crosscheck '" + Example("climbing.toml") + "' --json '" + Out("x.json") + "'", Out("x.json"), "crosscheck",
            {"theta.svg", "delta.svg"});
}

// The sensitivities' JSON: its page, and a bar chart per margin with a
// gradient (climbing.toml's seven margins all have one).
TEST_F(ReportKinds, SensitivitiesRankTheKeysOfEachMargin) {
  RendersAs("sensitivities '" + Example("climbing.toml") + "' --wrt step.gap,slider.mass --json '" + Out("g.json") + "'",
            Out("g.json"), "sensitivities",
            {"sensitivity_climb_margin.svg", "sensitivity_front_clearance.svg", "sensitivity_rear_clearance.svg",
             "sensitivity_tip_margin.svg", "sensitivity_nose_margin.svg", "sensitivity_travel_margin.svg",
             "sensitivity_traction_margin.svg"});
  const std::string html = ReadFile(dir_ / "sensitivities.html");
  EXPECT_NE(html.find("\"event_sequence\""), std::string::npos);
  EXPECT_NE(ReadFile(dir_ / "svg_sensitivities" / "sensitivity_climb_margin.svg").find("step.gap"), std::string::npos);
}

TEST_F(ReportKinds, ReliabilityShowsTheDesignPointByImportance) {
  RendersAs("robustness '" + Example("optimum_0.5g_seed2.toml") + "' --form --importance-samples 8 --threads 1 --json '" +
                Out("r.json") + "'",
            Out("r.json"), "reliability", {"reliability.svg"});
  const std::string html = ReadFile(dir_ / "reliability.html");
  EXPECT_NE(html.find("reliabilityView"), std::string::npos);  // the page's view of this kind
  EXPECT_NE(html.find("\"design_point\""), std::string::npos);
  EXPECT_NE(html.find("\"importance_sampling\""), std::string::npos);  // the estimate's line reads it
  EXPECT_NE(ReadFile(dir_ / "svg_reliability" / "reliability.svg").find("step.gap"), std::string::npos);
}

TEST_F(ReportKinds, AJsonOfNoKindNamesTheKindsItKnows) {
  std::ofstream(dir_ / "other.json") << "{\"answer\": 42}";
  const CliRun r = Run("report '" + Out("other.json") + "' -o '" + Out("o.html") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("robustness, crosscheck"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "o.html"));
}

}  // namespace
}  // namespace stepsynth::testing
