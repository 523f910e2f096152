// The robustness column of `compare`: every design's probability of climbing
// on the same draws, read from a designs file's [common] keys.
#include "problems/compare_robustness.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "problems/questions.hpp"
#include "problems/report_payloads.hpp"

namespace stepsynth::problems {
namespace {

namespace fs = std::filesystem;

const fs::path kClimbing = fs::path(STEPSYNTH_SOURCE_DIR) / "examples/climbing.toml";

fs::path WriteFile(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "stepsynth_compare_robustness_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << body;
  return p;
}

ComparedDesign Design(const std::string& name, const Scenario& sc) {
  ComparedDesign d;
  d.name = name;
  d.scenario = sc;
  return d;
}

TEST(CompareRobustness, OffByDefaultLeavesEveryDesignUnmeasured) {
  std::vector<ComparedDesign> designs{Design("climbing", LoadScenarioToml(kClimbing))};
  AddRobustness(designs, CompareRobustnessSpec{});
  EXPECT_FALSE(designs[0].robust.has_value());
  EXPECT_EQ(CompareToJson(designs)["designs"][0]["robust"], nullptr);
}

TEST(CompareRobustness, EachDesignIsMeasuredOnTheSameSeededDraws) {
  const Scenario climbing = LoadScenarioToml(kClimbing);
  Scenario unreachable = climbing;  // a step six wheel radii high: no sample can climb it
  unreachable.step.height_m = 6 * climbing.robot.wheel_radius_m;
  std::vector<ComparedDesign> designs{Design("climbing", climbing), Design("unreachable", unreachable)};
  CompareRobustnessSpec spec;
  spec.samples = 40;
  spec.seed = 5;
  AddRobustness(designs, spec);
  ASSERT_TRUE(designs[0].robust && designs[1].robust);
  EXPECT_EQ(designs[1].robust->climbed, 0);
  EXPECT_EQ(designs[1].robust->samples, 40);
  // The same as the robust library's own count on a set drawn with that seed.
  // A sampled climb counts as an optimise answer counts it (front clearance >= -2 mm).
  const robust::RobustSampleSet set(robust::SampleSpace(climbing, spec.uncertainty), 40, 5);
  robust::RobustMarginOptions counting;
  counting.counting = spec.counting;
  const robust::RobustMargin direct = robust::RobustClimbMargin(climbing, set, counting);
  EXPECT_EQ(designs[0].robust->climbed, direct.climbed);
  EXPECT_GT(designs[0].robust->climbed, 0) << "the example climbs for part of the default scatter";
  EXPECT_LT(designs[0].robust->climbed, 40) << "the example is fragile: some samples fail";
  const auto lo = designs[0].robust->wilson95.first, hi = designs[0].robust->wilson95.second;
  EXPECT_LE(lo, designs[0].robust->probability);
  EXPECT_GE(hi, designs[0].robust->probability);
  // Reported in the table, the JSON and the report payload.
  EXPECT_NE(CompareTable(designs, UnitSystem::kSi).find("P(climbed) rigid " + ProbabilityText(*designs[0].robust)), std::string::npos);
  EXPECT_EQ(CompareToJson(designs)["designs"][1]["robust"]["climbed"], 0);
  const nlohmann::json payload = CompareReportPayload(CompareToJson(designs), "t");
  ASSERT_TRUE(payload.contains("robustness"));
  EXPECT_EQ(payload["robustness"].size(), 2u);
  EXPECT_EQ(payload["robustness"][0]["robust"]["samples"], 40);
}

TEST(CompareRobustness, DesignsFileCommonKeysTurnItOnAndNameTheirErrors) {
  const std::string design = "[[design]]\nname = \"c\"\nscenario = \"" + kClimbing.string() + "\"\n";
  const fs::path on = WriteFile("on.toml", "[common]\nrobustness_samples = 16\nrobustness_seed = 3\n" + design);
  std::string progress;
  const std::vector<ComparedDesign> designs =
      LoadAndCompare(on.string(), {}, [&](const std::string& line) { progress += line; });
  ASSERT_TRUE(designs[0].robust.has_value());
  EXPECT_EQ(designs[0].robust->samples, 16);
  // The long stage says when it starts and what it found, with the time so far.
  EXPECT_NE(progress.find("compare: c: P(climbed) on 16 samples ..."), std::string::npos) << progress;
  EXPECT_NE(progress.find("compare: c: P(climbed) " + ProbabilityText(*designs[0].robust) + " ["), std::string::npos) << progress;
  const fs::path negative = WriteFile("neg.toml", "[common]\nrobustness_samples = -1\n" + design);
  try {
    LoadAndCompare(negative.string());
    ADD_FAILURE() << "accepted robustness_samples = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robustness_samples"), std::string::npos) << e.what();
  }
  const fs::path no_table = WriteFile("notable.toml", "[common]\nrobustness_samples = 8\nuncertainty = \"" +
                                                          kClimbing.string() + "\"\n" + design);
  try {
    LoadAndCompare(no_table.string());
    ADD_FAILURE() << "accepted an uncertainty file without [uncertainty]";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("common.uncertainty"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::problems
