// The moved runs of the sensitivity replay (core/sensitivity/run_family.hpp):
// which parameter values they run at, per difference kind.
#include "core/sensitivity/run_family.hpp"

#include <gtest/gtest.h>

#include "tests/core/sensitivity/sensitivity_check.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {
using testing::Key;

std::vector<SensitivityParameter> MassAndDamping(const Scenario& sc) {
  SensitivityParameter damping = Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; });
  damping.lower = 0.0;  // at its lower bound: forward only
  return {Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }), damping};
}

TEST(RunFamily, CentralRunsAreAtPlusAndMinusAStepAndAKeyAtItsLowerBoundIsForward) {
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.damping_nspm = 0.0;
  RunFamily fam(sc, MassAndDamping(sc), 1e-6);
  const double m = sc.slider.mass_kg, h = 1e-6 * m;
  EXPECT_DOUBLE_EQ(fam.step(0), h);
  EXPECT_EQ(fam.moved(0, +1).scenario().slider.mass_kg, m + h);
  EXPECT_EQ(fam.moved(0, -1).scenario().slider.mass_kg, m - h);
  EXPECT_EQ(fam.offset(0, -1), -1.0);
  EXPECT_DOUBLE_EQ(fam.span(0), 2 * h);
  EXPECT_TRUE(fam.has_backward(0));
  EXPECT_EQ(&fam.backward(0), &fam.moved(0, -1));
  // The damping at 0 cannot go below: +h and the nominal value.
  EXPECT_EQ(fam.offset(1, -1), 0.0);
  EXPECT_EQ(fam.moved(1, -1).scenario().slider.damping_nspm, 0.0);
  EXPECT_FALSE(fam.has_backward(1));
}

TEST(RunFamily, ForwardRunsWithBackwardRunsHaveAMinusStepRunBesideTheNominalSide) {
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.damping_nspm = 0.0;
  RunFamily plain(sc, MassAndDamping(sc), 1e-6, /*central=*/false);
  EXPECT_FALSE(plain.has_backward(0));
  RunFamily fam(sc, MassAndDamping(sc), 1e-6, /*central=*/false, /*backward_runs=*/true);
  const double m = sc.slider.mass_kg, h = 1e-6 * m;
  EXPECT_EQ(fam.offset(0, -1), 0.0);  // every difference of the replay is forward
  EXPECT_DOUBLE_EQ(fam.span(0), h);
  EXPECT_EQ(fam.moved(0, -1).scenario().slider.mass_kg, m);
  ASSERT_TRUE(fam.has_backward(0));
  EXPECT_EQ(fam.backward(0).scenario().slider.mass_kg, m - h);
  // No backward run below a lower bound.
  EXPECT_FALSE(fam.has_backward(1));
}

}  // namespace
}  // namespace stepsynth
