// The dimensioned drawing of a design: every geometric key's dimension with
// its value in the printed system, to scale but for a long start gap, and
// `stepsynth draw`.
#include "report/design_drawing.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "report/report_html.hpp"

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

nlohmann::json Example(const std::string& name) {
  return ScenarioToJson(LoadScenarioToml(fs::path(STEPSYNTH_SOURCE_DIR) / "examples" / name));
}

TEST(DesignDrawing, EveryGeometricKeyIsDimensionedInTheUnitsAsked) {
  const std::string si = DesignDrawingSvg(Example("my_robot.toml"), UnitSystem::kSi);
  for (const char* label : {"wheelbase 200.00 mm", "wheel radius 40.00 mm", "a_x 90.00 mm", "a_y 60.00 mm",
                            "slider rest 240.00 mm", "slider height 260.00 mm", "rail -100.00 mm to 400.00 mm",
                            "step height 45.00 mm", "step gap 350.00 mm"}) {
    EXPECT_NE(si.find(label), std::string::npos) << label;
  }
  const std::string imperial = DesignDrawingSvg(Example("thesis_final.toml"), UnitSystem::kImperial);
  for (const char* label : {"wheelbase 6.750 in", "wheel radius 1.500 in", "a_x 3.250 in", "slider rest 6.000 in",
                            "slider height 7.000 in", "rail -3.000 in to 9.000 in", "step height 1.625 in"}) {
    EXPECT_NE(imperial.find(label), std::string::npos) << label;
  }
  EXPECT_EQ(imperial.find(" mm"), std::string::npos);
  EXPECT_TRUE(si.starts_with("<svg") && si.ends_with("</svg>\n"));
}

/// The rail's line (class rail): x1, y1, x2, y2 in pixels, y down.
std::vector<double> RailLine(const std::string& svg) {
  static const std::regex rail(
      R"re(<line x1="([-0-9.]+)" y1="([-0-9.]+)" x2="([-0-9.]+)" y2="([-0-9.]+)" class="rail")re");
  std::smatch m;
  if (!std::regex_search(svg, m, rail)) return {};
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

TEST(DesignDrawing, AnInclinedRailIsDrawnAtItsAngleAndLabelledAlongIt) {
  nlohmann::json s = Example("thesis_final.toml");
  const std::vector<double> flat = RailLine(DesignDrawingSvg(s, UnitSystem::kImperial));
  ASSERT_EQ(flat.size(), 4u);
  EXPECT_EQ(flat[1], flat[3]);  // horizontal
  s["slider"]["inclination"] = 20.0 * M_PI / 180.0;  // rising toward the front
  const std::string svg = DesignDrawingSvg(s, UnitSystem::kImperial);
  const std::vector<double> tilted = RailLine(svg);
  ASSERT_EQ(tilted.size(), 4u);
  // The front end (x2) is higher on the page (smaller y), at the rail's angle.
  EXPECT_NEAR(std::atan2(tilted[1] - tilted[3], tilted[2] - tilted[0]) * 180.0 / M_PI, 20.0, 0.5);
  EXPECT_NE(svg.find("rail -3.000 in to 9.000 in along it, inclined 20 deg"), std::string::npos);
}

/// The x of a wheel centre (cx of the circles of class wheel), in drawing order.
std::vector<double> WheelCentres(const std::string& svg) {
  static const std::regex wheel(R"re(<circle cx="([-0-9.]+)" cy="[-0-9.]+" r="([-0-9.]+)" class="wheel")re");
  std::vector<double> out;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), wheel); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

TEST(DesignDrawing, ToScaleAndALongGapIsShortenedAndSaysSo) {
  nlohmann::json s = Example("my_robot.toml");
  s["step"]["gap"] = 0.1;  // half a wheelbase: drawn to scale
  const std::string near = DesignDrawingSvg(s, UnitSystem::kSi);
  EXPECT_EQ(near.find("not to scale"), std::string::npos);
  const std::vector<double> x = WheelCentres(near);
  ASSERT_EQ(x.size(), 2u);
  // The riser is a wheelbase + a radius + the gap from the rear axle: the
  // pixel distances keep the ratio of the lengths.
  static const std::regex riser(R"re(<path d="M([-0-9.]+),[-0-9.]+ L[^"]*" class="step")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(near, m, riser));
  EXPECT_NEAR((std::stod(m[1]) - x[0]) / (x[1] - x[0]), (0.2 + 0.04 + 0.1) / 0.2, 0.01);

  s["step"]["gap"] = 3.0;
  EXPECT_NE(DesignDrawingSvg(s, UnitSystem::kSi).find("step gap 3000.00 mm (not to scale)"), std::string::npos);
  s["slider"].erase("rest");
  EXPECT_THROW(DesignDrawingSvg(s, UnitSystem::kSi), std::invalid_argument);
}

TEST(DesignDrawing, TheReportEmbedsOnePerResult) {
  nlohmann::json payload = {{"kind", "simulate"}, {"outcome", "timeout"}, {"margins", nlohmann::json::object()},
                            {"events", nlohmann::json::array()}, {"scenario", Example("climbing.toml")},
                            {"trajectory", {{"t", {0.0, 1.0}}}}};
  const nlohmann::json embedded = PrepareReportPayload(payload);
  ASSERT_TRUE(embedded.contains("drawing"));
  EXPECT_NE(embedded["drawing"].get<std::string>().find("slider height 247.47 mm"), std::string::npos);
  payload["scenario"].erase("robot");  // a hand-made result without the geometry: no drawing, no error
  EXPECT_FALSE(PrepareReportPayload(payload).contains("drawing"));
}

TEST(DesignDrawing, DrawCommandWritesTheSvgInTheScenariosUnits) {
  const fs::path dir = fs::temp_directory_path() / ("stepsynth_draw_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "d.svg";
  const std::string cmd = std::string("'") + STEPSYNTH_CLI + "' draw '" + STEPSYNTH_SOURCE_DIR +
                          "/examples/climbing.toml' -o '" + out.string() + "' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("slider height 9.743 in"), std::string::npos);
  const std::string bad = std::string("'") + STEPSYNTH_CLI + "' draw '" + STEPSYNTH_SOURCE_DIR +
                          "/examples/climbing.toml' -o '" + (dir / "e.svg").string() + "' --units cubits >/dev/null 2>&1";
  const int refused = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(refused) && WEXITSTATUS(refused) == 2);
  EXPECT_FALSE(fs::exists(dir / "e.svg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stepsynth
