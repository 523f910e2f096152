// `stepsynth report SWEEP.json SWEEP.json ... -o FILE.html` (issue 25): one
// page whose frontier has a curve per sweep, labelled by its acceleration
// limit; one file keeps its own page; a file of another kind among sweeps is
// refused, naming it, and nothing is written.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth::testing {
namespace {

class ReportFrontierCurves : public CliTest {
 protected:
  ReportFrontierCurves() : CliTest("stepsynth_report_frontier_curves") {}

  /// A tiny sweep JSON (the keys SweepToJson writes that the report reads) of
  /// two heights at `accel_mps2`: 40 mm verified and confirmed, 50 mm not.
  std::string Sweep(const std::string& name, double accel_mps2) const {
    const std::string answer = "{\"problem\": {\"requirements\": {\"accel_limit\": " + std::to_string(accel_mps2) +
                               ", \"brake_limit\": " + std::to_string(accel_mps2) + "}}}";
    std::ofstream(dir_ / name)
        << "{\"kind\": \"sweep\", \"name\": \"tiny\", \"objective\": \"slider_height\", "
        << "\"sweep\": {\"key\": \"step.height\", \"from\": 0.04, \"to\": 0.05, \"step\": 0.01}, \"frontier\": ["
        << "{\"step_height\": 0.04, \"feasible\": true, \"verified\": true, \"mujoco_confirmed\": true, "
        << "\"objective\": 0.1, \"verdict\": \"verified\", \"frontier_note\": null, \"answer\": " << answer << "}, "
        << "{\"step_height\": 0.05, \"feasible\": true, \"verified\": false, \"mujoco_confirmed\": false, "
        << "\"objective\": 0.16, \"verdict\": \"not confirmed\", \"frontier_note\": null, \"answer\": " << answer << "}]}";
    return Out(name);
  }

  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(ReportFrontierCurves, TwoSweepsAreOnePageWithACurveEach) {
  const CliRun r = Run("report '" + Sweep("f05.json", 4.903325) + "' '" + Sweep("f07.json", 6.864655) + "' -o '" +
                       Out("page.html") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = ReadFile(dir_ / "page.html");
  EXPECT_NE(html.find("\"curves\":["), std::string::npos);
  EXPECT_NE(html.find("\"label\":\"0.5 g\""), std::string::npos);
  EXPECT_NE(html.find("\"label\":\"0.7 g\""), std::string::npos);
  EXPECT_NE(html.find("\"source\":\"" + Out("f07.json") + "\""), std::string::npos);
  EXPECT_NE(html.find("frontierCurvesView"), std::string::npos);  // the page's view of several curves
}

TEST_F(ReportFrontierCurves, OneSweepKeepsItsOwnPage) {
  const CliRun r = Run("report '" + Sweep("f05.json", 4.903325) + "' -o '" + Out("page.html") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = ReadFile(dir_ / "page.html");
  EXPECT_NE(html.find("\"frontier\":["), std::string::npos);
  EXPECT_EQ(html.find("\"curves\":["), std::string::npos);
}

TEST_F(ReportFrontierCurves, ASweepAndARobustnessJsonAreRefusedNamingTheFile) {
  ASSERT_EQ(Run("robustness '" + Example("climbing.toml") + "' --samples 4 --threads 1 --quiet --json '" +
                Out("p.json") + "'")
                .exit_code,
            0);
  const CliRun r = Run("report '" + Sweep("f05.json", 4.903325) + "' '" + Out("p.json") + "' -o '" + Out("page.html") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(Out("p.json") + ": not a sweep but of kind \"robustness\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "page.html"));
}

}  // namespace
}  // namespace stepsynth::testing
