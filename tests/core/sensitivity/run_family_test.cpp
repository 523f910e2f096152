// The moved runs of the sensitivity replay (core/sensitivity/run_family.hpp):
// which parameter values they run at, per difference kind.
#include "core/sensitivity/run_family.hpp"

#include <gtest/gtest.h>

#include "core/sensitivity/discrete_values.hpp"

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

TEST(RunFamily, EveryRunIsInTheLastRestoresStateAtItsFirstUseAndADetachedRunIsLeftToItsCaller) {
  // Restore puts the nominal run into the snapshot at once and each moved
  // run at its first use: each then holds the snapshot with its discrete
  // values moved by offset * h * columns[k].d (the backward run by -h), as
  // an eager restore of every run gave; a run not used between two Restores
  // holds the second's state; a Detached run keeps the state its caller gives it.
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.damping_nspm = 0.0;
  for (bool central : {true, false}) {
    RunFamily fam(sc, MassAndDamping(sc), 1e-6, central, /*backward_runs=*/true);
    RigidRun start(sc);
    start.Initialise();
    std::vector<SensitivityColumn> columns(2);
    columns[0].d = {0.5, -2.0, 0.0, 1.0, 3.0, -1.0, 0.25};
    columns[1].d = {-1.5, 4.0, 0.0, 2.0, -3.0, 1.0, 0.75};
    SimState first = start.state(), second = start.state();
    first.t = 0.1, second.t = 0.2;
    first.y[kIx] = 0.01, second.y[kIx] = 0.02;
    SetDiscreteValues(first, {0.05, 0.001, 0.0, 0.07, 0.3, 0.09, 0.2});
    SetDiscreteValues(second, {0.15, 0.002, 0.0, 0.17, 0.4, 0.19, 0.1});
    const auto expect_in = [&](RigidRun& run, const SimState& snapshot, int k, double o, const char* what) {
      EXPECT_EQ(run.state().t, snapshot.t) << what;
      EXPECT_EQ(run.state().y, snapshot.y) << what;
      DiscreteValues d = DiscreteValuesOf(snapshot);
      for (int i = 0; i < kDiscreteValueCount; ++i) d[i] += o * fam.step(k) * columns[k].d[i];
      EXPECT_EQ(DiscreteValuesOf(run.state()), d) << what << " k = " << k << " offset " << o;
    };
    fam.Restore(first, columns);
    EXPECT_EQ(fam.nominal().state().y, first.y);
    expect_in(fam.moved(0, +1), first, 0, +1.0, "first, +");
    fam.Restore(second, columns);  // moved(0, -1) and the backward runs were not used since the first
    for (int k = 0; k < 2; ++k) {
      expect_in(fam.moved(k, +1), second, k, fam.offset(k, +1), "second, +");
      expect_in(fam.moved(k, -1), second, k, fam.offset(k, -1), "second, -");
      if (fam.has_backward(k)) expect_in(fam.backward(k), second, k, -1.0, "second, backward");
    }
    // A Detached run is not put into the pending state after its caller's.
    fam.Restore(first, columns);
    RigidRun& detached = fam.Detached(0, +1);
    detached.RestoreState(second);
    EXPECT_EQ(fam.moved(0, +1).state().t, second.t);
    EXPECT_EQ(&fam.moved(0, +1), &detached);
    expect_in(fam.moved(1, +1), first, 1, +1.0, "after a detached one");
  }
}

}  // namespace
}  // namespace stepsynth
