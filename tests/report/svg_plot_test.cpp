// Static SVG figures: which files each payload gives, their series and event
// markers, and `stepsynth plot`.
#include "report/svg_plot.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace stepsynth {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

json Example(const std::string& name) {
  const Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name + ".toml");
  return ResultToJson(Simulate(s), s);
}

TEST(SvgPlot, ResultGivesThetaAndDeltaWithEventMarkers) {
  const json r = Example("thesis_final");
  const auto figures = ResultFigures(r);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].first, "theta.svg");
  EXPECT_EQ(figures[1].first, "delta.svg");
  for (const auto& [name, svg] : figures) {
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_EQ(Count(svg, "class=\"series\""), 1u);
    EXPECT_EQ(Count(svg, "class=\"event\""), r["events"].size()) << name;
    EXPECT_NE(svg.find("REAR_PIVOT"), std::string::npos) << "phase legend";
  }
}

TEST(SvgPlot, SweepGivesTheFrontierAndOptimiseTheConvergence) {
  const json sweep = {{"kind", "sweep"},
                      {"frontier", {{{"step_height", 0.05}, {"slider_height", 0.3}, {"peak_accel", 7.0}},
                                    {{"step_height", 0.03}, {"slider_height", 0.2}, {"peak_accel", nullptr}}}}};
  const auto f = ResultFigures(sweep);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].first, "frontier.svg");
  EXPECT_EQ(Count(f[0].second, "<circle"), 3u);  // one peak_accel is null
  const json optimise = {{"kind", "optimise"},
                         {"history", {{{"evaluation", 0}, {"objective", 1.0}, {"worst_constraint", -1.0}},
                                      {{"evaluation", 1}, {"objective", 0.5}, {"worst_constraint", 0.0}}}}};
  const auto o = ResultFigures(optimise);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].first, "convergence.svg");
  EXPECT_EQ(Count(o[0].second, "<circle"), 4u);
}

TEST(SvgPlot, CompareOverlaysTheDesigns) {
  const json compare = {{"kind", "compare"}, {"results", {Example("climbing"), Example("thesis_final")}}};
  const auto f = ResultFigures(compare);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(Count(f[0].second, "class=\"series\""), 2u);
}

TEST(SvgPlot, CliWritesTheFiles) {
  const fs::path dir = fs::temp_directory_path() / "stepsynth_svg_plot_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cli = STEPSYNTH_CLI;
  const std::string scenario = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  ASSERT_EQ(std::system((cli + " simulate " + scenario + " --json " + (dir / "r.json").string() + " > /dev/null").c_str()), 0);
  const int status = std::system((cli + " plot " + (dir / "r.json").string() + " --svg " + (dir / "fig").string() + " > /dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_TRUE(fs::exists(dir / "fig/theta.svg"));
  EXPECT_TRUE(fs::exists(dir / "fig/delta.svg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stepsynth
