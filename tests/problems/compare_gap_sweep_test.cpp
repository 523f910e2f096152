// The start-gap column of `compare`: every design on one grid of start gaps,
// the ranges that climb, read from a designs file's [common] gap_sweep.
#include "problems/compare_gap_sweep.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "problems/questions.hpp"
#include "problems/report_payloads.hpp"

namespace stepsynth::problems {
namespace {

namespace fs = std::filesystem;

const fs::path kExamples = fs::path(STEPSYNTH_SOURCE_DIR) / "examples";

fs::path WriteFile(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "stepsynth_compare_gap_sweep_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << body;
  return p;
}

std::string Designs() {
  return "[[design]]\nname = \"clock\"\nscenario = \"" + (kExamples / "climbing.toml").string() +
         "\"\n[[design]]\nname = \"triggered\"\nscenario = \"" + (kExamples / "climbing_triggered.toml").string() +
         "\"\n";
}

TEST(CompareGapSweep, TheGridIncludesItsEndDespiteRounding) {
  const GapSweepSpec spec{0.3, 0.32, 0.01};
  const std::vector<double> g = spec.Gaps();
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[2], 0.32);
  EXPECT_EQ((GapSweepSpec{0.3, 1.2, 0.005}.Gaps().size()), 181u);
  EXPECT_TRUE(GapSweepSpec{}.Gaps().empty()) << "off by default";
}

// The property the triggers exist for (issue 12): over the same gaps, the
// clock-timed climbing design climbs only near the gap it was tuned for
// (0.3825 m), the range-triggered one from its sensing range (0.383 m) on.
TEST(CompareGapSweep, TheTriggeredDesignClimbsOverAWiderRangeOfGapsThanTheClockTimedOne) {
  const GapSweepSpec spec{0.37, 0.6, 0.01};
  const GapSweep clock = SweepStartGap(LoadScenarioToml(kExamples / "climbing.toml"), spec, 2);
  const GapSweep triggered = SweepStartGap(LoadScenarioToml(kExamples / "climbing_triggered.toml"), spec, 2);
  ASSERT_EQ(clock.gaps_m.size(), 24u);
  ASSERT_EQ(clock.outcomes.size(), 24u);
  ASSERT_TRUE(clock.Widest() && triggered.Widest());
  EXPECT_LE(clock.Widest()->Width(), 0.03) << GapRangesText(clock);
  EXPECT_LE(clock.climbed, 6) << GapRangesText(clock);
  EXPECT_GE(triggered.Widest()->from_m, 0.379) << "below its sensing range it is the clock design, late";
  EXPECT_LE(triggered.Widest()->from_m, 0.391) << GapRangesText(triggered);
  EXPECT_DOUBLE_EQ(triggered.Widest()->to_m, clock.gaps_m.back()) << GapRangesText(triggered);
  EXPECT_EQ(triggered.climbed, 23) << GapRangesText(triggered);  // 0.38 to 0.60 m
  // The runs are maximal: consecutive climbing gaps form one range, counted once.
  long counted = 0;
  for (std::size_t i = 0; i < triggered.gaps_m.size(); ++i) counted += triggered.outcomes[i] == Outcome::kClimbed;
  EXPECT_EQ(counted, triggered.climbed);
  EXPECT_EQ(triggered.climbs.size(), 1u);
}

TEST(CompareGapSweep, DesignsFileTurnsItOnForEveryDesignAndReportsIt) {
  const fs::path file = WriteFile("on.toml", "[common]\ngap_sweep = [\"0.38 m\", \"0.42 m\", \"20 mm\"]\n" + Designs());
  const std::vector<ComparedDesign> designs = LoadAndCompare(file.string());
  ASSERT_EQ(designs.size(), 2u);
  ASSERT_TRUE(designs[0].gap_sweep && designs[1].gap_sweep);
  EXPECT_EQ(designs[0].gap_sweep->gaps_m, (std::vector<double>{0.38, 0.40, 0.42}));
  EXPECT_EQ(designs[1].gap_sweep->climbed, 3) << GapRangesText(*designs[1].gap_sweep);
  EXPECT_EQ(GapRangesText(*designs[1].gap_sweep), "0.380-0.420 m");
  const std::string table = CompareTable(designs, UnitSystem::kSi);
  EXPECT_NE(table.find("start gaps that climb"), std::string::npos) << table;
  EXPECT_NE(table.find("0.380-0.420 m"), std::string::npos) << table;
  const nlohmann::json json = CompareToJson(designs);
  EXPECT_EQ(json["designs"][1]["gap_sweep"]["climbed"], 3);
  EXPECT_EQ(json["designs"][1]["gap_sweep"]["outcomes"].size(), 3u);
  const nlohmann::json payload = CompareReportPayload(CompareToJson(designs), "t");
  ASSERT_TRUE(payload.contains("gap_sweep"));
  EXPECT_EQ(payload["gap_sweep"][1]["label"], "triggered");
  EXPECT_DOUBLE_EQ(payload["gap_sweep"][1]["gap"].get<double>(), 0.5);
  EXPECT_EQ(payload["gap_sweep"][1]["sweep"]["widest"], (nlohmann::json{0.38, 0.42}));
  // Off: no column, no payload key.
  const std::vector<ComparedDesign> off = LoadAndCompare(WriteFile("off.toml", Designs()).string());
  EXPECT_FALSE(off[0].gap_sweep.has_value());
  EXPECT_EQ(CompareTable(off, UnitSystem::kSi).find("start gaps that climb"), std::string::npos);
  EXPECT_FALSE(CompareReportPayload(CompareToJson(off), "t").contains("gap_sweep"));
}

TEST(CompareGapSweep, BadGridsAreErrorsNamingTheKeyAndTheRange) {
  const std::pair<std::string, std::string> cases[] = {
      {"gap_sweep = [\"0.3 m\", \"1.2 m\"]", "[from, to, step]"},
      {"gap_sweep = \"0.3 m\"", "[from, to, step]"},
      {"gap_sweep = [\"0.5 m\", \"0.3 m\", \"5 mm\"]", "0 <= from <= to"},
      {"gap_sweep = [\"-0.1 m\", \"0.3 m\", \"5 mm\"]", "0 <= from <= to"},
      {"gap_sweep = [\"0.3 m\", \"1.2 m\", \"0 mm\"]", "must be > 0"},
      {"gap_sweep = [\"0.3 m\", \"1.2 m\", \"5 s\"]", "gap_sweep[2]"},
      {"gap_sweep = [0.0, 1000.0, 0.001]", "take a larger step"},
  };
  int k = 0;
  for (const auto& [line, expected] : cases) {
    const fs::path file = WriteFile("bad" + std::to_string(k++) + ".toml", "[common]\n" + line + "\n" + Designs());
    try {
      LoadAndCompare(file.string());
      ADD_FAILURE() << "accepted " << line;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("common.gap_sweep"), std::string::npos) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << line << ": " << what;
    }
  }
}

}  // namespace
}  // namespace stepsynth::problems
