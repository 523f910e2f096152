// The keys `stepsynth sensitivities` differentiates by default
// (commands/sensitivity_run.hpp SensitivityKeysFor): the rail's inclination is
// one of them for an inclined rail, and asked for by name for a horizontal
// one, whose default keys stay the thesis design's.
#include "commands/sensitivity_run.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth::commands {
namespace {

const SensitivityKey* Find(const std::vector<SensitivityKey>& keys, const std::string& key) {
  const auto it = std::find_if(keys.begin(), keys.end(), [&](const SensitivityKey& k) { return k.parameter.key == key; });
  return it == keys.end() ? nullptr : &*it;
}

TEST(SensitivityKeys, TheRailsInclinationIsADefaultKeyOfAnInclinedRailAndOnRequestForAHorizontalOne) {
  Scenario horizontal;
  const std::vector<SensitivityKey> horizontal_keys = SensitivityKeysFor(horizontal);  // Find points into it
  const SensitivityKey* at_zero = Find(horizontal_keys, "slider.inclination");
  ASSERT_NE(at_zero, nullptr);
  EXPECT_FALSE(at_zero->by_default);
  EXPECT_STREQ(at_zero->unit, "rad");
  // Asked for by name it is differentiated, the other keys are not.
  const std::vector<SensitivityKey> asked = SelectSensitivityKeys(horizontal, {"slider.inclination"}, {});
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].parameter.key, "slider.inclination");
  EXPECT_EQ(asked[0].parameter.value, 0.0);

  Scenario inclined;
  inclined.slider.inclination_rad = 0.1;
  const std::vector<SensitivityKey> keys = SensitivityKeysFor(inclined);
  const SensitivityKey* tilted = Find(keys, "slider.inclination");
  ASSERT_NE(tilted, nullptr);
  EXPECT_TRUE(tilted->by_default);
  EXPECT_EQ(tilted->parameter.value, 0.1);
  // One more default key than the horizontal rail's, the rest the same.
  auto defaults = [](const std::vector<SensitivityKey>& all) {
    return std::count_if(all.begin(), all.end(), [](const SensitivityKey& k) { return k.by_default; });
  };
  EXPECT_EQ(defaults(keys), defaults(SensitivityKeysFor(horizontal)) + 1);
}

}  // namespace
}  // namespace stepsynth::commands
