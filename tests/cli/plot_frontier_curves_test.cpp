// `stepsynth plot SWEEP.json SWEEP.json ... --svg DIR` (issue 25): one
// frontier.svg with a curve per sweep, labelled by each sweep's acceleration
// limit; sweeps of different questions are refused, naming the files, and
// nothing is written.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth::testing {
namespace {

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

class PlotFrontierCurves : public CliTest {
 protected:
  PlotFrontierCurves() : CliTest("stepsynth_plot_frontier_curves") {}

  /// my_robot's problem at `limit` (accel and brake): the slider height and the
  /// first two levels (within the limit) free.
  std::string Problem(const std::string& limit) const {
    const std::filesystem::path p = dir_ / ("problem_" + limit.substr(0, 3) + ".toml");
    std::ofstream(p) << "base = \"" << Example("my_robot.toml") << "\"\n[requirements]\naccel_limit = \"" << limit
                     << "\"\nbrake_limit = \"" << limit << "\"\nrail_length = \"40 cm\"\nsuccess_probability = 0\n"
                     << "[variables]\n\"slider.height\" = [\"8 cm\", \"32 cm\"]\n\"profile.accel\" = [\"0.3 g\", \""
                     << limit << "\", \"" << limit << "\"]\n\"profile.brake\" = [\"0.3 g\", \"" << limit << "\", \""
                     << limit << "\"]\n\"profile.accel_time\" = 0.3\n\"profile.brake_time\" = 0.2\n\"profile.after\" = 0\n"
                     << "\"profile.after_time\" = 0.2\n";
    return p.string();
  }

  /// A two-height sweep of `question` on Problem(limit), written to `json`.
  void Sweep(const std::string& question, const std::string& limit, const std::string& json) {
    const CliRun r = Run("optimise " + question + " '" + Problem(limit) +
                         "' --max-evaluations 20 --threads 1 --no-mujoco --quiet --sweep step.height=4cm:5cm:1cm --json '" +
                         Out(json) + "'");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    ASSERT_TRUE(std::filesystem::exists(dir_ / json)) << r.err;
  }

  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(PlotFrontierCurves, ThreeSweepsAreThreeLabelledCurvesInOneFigure) {
  Sweep("shortest-slider", "0.5 g", "a.json");
  Sweep("shortest-slider", "0.6 g", "b.json");
  Sweep("shortest-slider", "0.7 g", "c.json");
  const CliRun plot = Run("plot '" + Out("a.json") + "' '" + Out("b.json") + "' '" + Out("c.json") + "' -o '" +
                          Out("svg") + "'");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  std::size_t files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir_ / "svg")) ++files, (void)f;
  EXPECT_EQ(files, 1u);
  const std::string svg = ReadFile(dir_ / "svg" / "frontier.svg");
  EXPECT_EQ(Count(svg, "class=\"series\""), 3u);
  // ">0.5 g<", or ">0.5 g: none found<" when 20 evaluations found no design.
  for (const char* label : {">0.5 g", ">0.6 g", ">0.7 g"}) EXPECT_NE(svg.find(label), std::string::npos) << label;
  // --no-mujoco: no point is confirmed by MuJoCo, so no drawn point is filled.
  EXPECT_EQ(Count(svg, "<circle cx="), 0u);
}

TEST_F(PlotFrontierCurves, OneSweepKeepsItsOwnFigure) {
  Sweep("shortest-slider", "0.7 g", "c.json");
  const CliRun plot = Run("plot '" + Out("c.json") + "' --svg '" + Out("svg") + "'");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const std::string svg = ReadFile(dir_ / "svg" / "frontier.svg");
  EXPECT_EQ(Count(svg, "class=\"series\""), 2u);  // slider height and peak acceleration, as before
  EXPECT_EQ(Count(svg, "class=\"hollow\""), 0u);
}

TEST_F(PlotFrontierCurves, SweepsOfDifferentQuestionsAreRefusedNamingTheFiles) {
  Sweep("shortest-slider", "0.7 g", "slider.json");
  Sweep("min-accel", "0.7 g", "accel.json");
  const CliRun plot = Run("plot '" + Out("slider.json") + "' '" + Out("accel.json") + "' --svg '" + Out("svg") + "'");
  EXPECT_EQ(plot.exit_code, 2);
  EXPECT_NE(plot.err.find("slider.json is a frontier of slider_height"), std::string::npos) << plot.err;
  EXPECT_NE(plot.err.find("accel.json of peak_accel"), std::string::npos) << plot.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "svg" / "frontier.svg"));
}

TEST_F(PlotFrontierCurves, AFileThatIsNoSweepAmongSeveralIsRefusedByName) {
  Sweep("shortest-slider", "0.7 g", "c.json");
  ASSERT_EQ(Run("simulate '" + Example("climbing.toml") + "' --json '" + Out("r.json") + "'").exit_code, 0);
  const CliRun plot = Run("plot '" + Out("c.json") + "' '" + Out("r.json") + "' --svg '" + Out("svg") + "'");
  EXPECT_EQ(plot.exit_code, 2);
  EXPECT_NE(plot.err.find("r.json: not a sweep"), std::string::npos) << plot.err;
}

}  // namespace
}  // namespace stepsynth::testing
