// The unit system of the input files (io/unit_system.hpp THE RULE) and the
// printed quantities of each system.
#include "io/unit_system.hpp"

#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

std::filesystem::path Example(const std::string& name) { return std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples" / name; }

TEST(UnitSystem, AQuantityTellsItsSystemByItsUnit) {
  EXPECT_EQ(UnitSystemOf("20 cm"), UnitSystem::kSi);
  EXPECT_EQ(UnitSystemOf("2.5 kg"), UnitSystem::kSi);
  EXPECT_EQ(UnitSystemOf("0.15 N/mm"), UnitSystem::kSi);
  EXPECT_EQ(UnitSystemOf("6.75 in"), UnitSystem::kImperial);
  EXPECT_EQ(UnitSystemOf("+4lb"), UnitSystem::kImperial);
  EXPECT_EQ(UnitSystemOf("3 lbf/in"), UnitSystem::kImperial);
  // Said alike in both systems, or no quantity at all.
  EXPECT_EQ(UnitSystemOf("0.7 g"), std::nullopt);  // also grams: a spelling of both families says nothing
  EXPECT_EQ(UnitSystemOf("5 deg"), std::nullopt);
  EXPECT_EQ(UnitSystemOf("0.3 s"), std::nullopt);
  EXPECT_EQ(UnitSystemOf("0.25"), std::nullopt);
  EXPECT_EQ(UnitSystemOf("rigid"), std::nullopt);
  EXPECT_EQ(UnitSystemOf("12 parsecs"), std::nullopt);
}

TEST(UnitSystem, TheMajorityOfAFilesQuantitiesDecides) {
  const toml::table mixed = toml::parse(R"(
    a = "1 in"
    b = ["2 in", "3 cm"]
    [t]
    c = { d = "4 lb" }
    e = 5.0
    f = "0.5 g"
  )");
  const UnitHints h = CountUnitHints(mixed);
  EXPECT_EQ(h.imperial, 3);
  EXPECT_EQ(h.si, 1);
  EXPECT_EQ(DetectUnitSystem({}), UnitSystem::kSi);  // nothing says: SI
  EXPECT_EQ(DetectUnitSystem({"/nonexistent/x.toml"}), UnitSystem::kSi);
}

TEST(UnitSystem, TheExamplesAreReadInTheSystemTheyAreWrittenIn) {
  EXPECT_EQ(DetectUnitSystem({Example("my_robot.toml")}), UnitSystem::kSi);
  EXPECT_EQ(DetectUnitSystem({Example("thesis_final.toml")}), UnitSystem::kImperial);
  EXPECT_EQ(DetectUnitSystem({Example("climbing.toml")}), UnitSystem::kImperial);
  // The preliminary robot's Table 4.1 is in cm and kg (its step in inches).
  EXPECT_EQ(DetectUnitSystem({Example("thesis_prelim.toml")}), UnitSystem::kSi);
  EXPECT_EQ(DetectUnitSystem({Example("problems/my_robot.toml"), Example("my_robot.toml")}), UnitSystem::kSi);
}

TEST(UnitSystem, EachSystemPrintsItsUnits) {
  EXPECT_EQ(ShowLength(0.29845, UnitSystem::kSi), "298.45 mm");
  EXPECT_EQ(ShowLength(0.29845, UnitSystem::kImperial), "11.750 in");
  EXPECT_EQ(ShowLength(-0.0008, UnitSystem::kSi, true), "-0.80 mm");
  EXPECT_EQ(ShowLength(0.0008, UnitSystem::kImperial, true), "+0.031 in");
  EXPECT_EQ(ShowMass(1.2156, UnitSystem::kSi), "1.216 kg");
  EXPECT_EQ(ShowMass(4 * 0.45359237, UnitSystem::kImperial), "4.000 lb");
  EXPECT_EQ(ParseUnitSystem("imperial"), UnitSystem::kImperial);
  EXPECT_EQ(ParseUnitSystem("metric"), std::nullopt);
  EXPECT_STREQ(ToString(UnitSystem::kSi), "si");
}

}  // namespace
}  // namespace stepsynth
