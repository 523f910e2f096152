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

// Several sweeps (problems/frontier_curves.hpp): one curve per sweep with its
// label in the legend; a point not verified or not confirmed by MuJoCo is an
// open circle, and the legend says what open means.
TEST(SvgPlot, SweepCurvesAreOneLabelledCurveEachWithOpenMarkersForUnconfirmedPoints) {
  auto point = [](double h, json slider, bool verified, json confirmed) {
    return json{{"step_height", h}, {"slider_height", slider}, {"peak_accel", nullptr},
                {"verified", verified}, {"mujoco_confirmed", confirmed}};
  };
  const json payload = {
      {"kind", "sweep"},
      {"objective", "slider_height"},
      {"title", "frontier: the lowest slider that climbs each step"},
      {"curves",
       {{{"label", "0.3 g"}, {"frontier", {point(0.04, 0.20, true, true), point(0.045, nullptr, false, nullptr)}}},
        {{"label", "0.5 g"}, {"frontier", {point(0.045, 0.10, true, true), point(0.04, 0.05, false, false)}}},
        {{"label", "0.7 g"}, {"frontier", {point(0.04, 0.03, true, nullptr), point(0.05, 0.06, true, true)}}}}}};
  const auto f = ResultFigures(payload);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].first, "frontier.svg");
  const std::string& svg = f[0].second;
  EXPECT_EQ(Count(svg, "class=\"series\""), 3u);
  for (const char* label : {">0.3 g<", ">0.5 g<", ">0.7 g<"}) EXPECT_NE(svg.find(label), std::string::npos) << label;
  // Open: 0.5 g at 0.04 m (neither), 0.7 g at 0.04 m (verified without MuJoCo's
  // opinion); the infeasible 0.3 g point is not drawn at all.
  EXPECT_EQ(Count(svg, "class=\"hollow\""), 2u);
  EXPECT_EQ(Count(svg, "<circle"), 5u + 1u);  // 5 drawn points and the legend's open marker
  EXPECT_NE(svg.find("open: not verified or not confirmed by MuJoCo"), std::string::npos);
  EXPECT_NE(svg.find("lowest slider height b_y, mm"), std::string::npos);
  EXPECT_EQ(svg.find("least peak acceleration"), std::string::npos) << "one question, one axis";
}

TEST(SvgPlot, SweepCurvesOfConfirmedPointsHaveNoOpenMarkerAndAnEmptyCurveSaysNoneFound) {
  const json payload = {
      {"kind", "sweep"},
      {"objective", "peak_accel"},
      {"curves",
       {{{"label", "min-accel"},
         {"frontier", {{{"step_height", 0.04}, {"peak_accel", 5.0}, {"verified", true}, {"mujoco_confirmed", true}}}}},
        {{"label", "0.3 g"},
         {"frontier", {{{"step_height", 0.04}, {"peak_accel", nullptr}, {"verified", false}, {"mujoco_confirmed", nullptr}}}}}}}};
  const std::string svg = ResultFigures(payload)[0].second;
  EXPECT_NE(svg.find(">0.3 g: none found<"), std::string::npos) << "a curve with no feasible point says so";
  EXPECT_NE(svg.find(">min-accel<"), std::string::npos);
  EXPECT_EQ(Count(svg, "class=\"hollow\""), 0u);
  EXPECT_EQ(svg.find("open: not verified"), std::string::npos);
  EXPECT_NE(svg.find("least peak acceleration, m/s^2"), std::string::npos);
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
