#include "robust/uncertainty.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::robust {
namespace {

Scenario Climbing() { return LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml"); }

std::vector<std::string> Names(const SampleSpace& s) {
  std::vector<std::string> out;
  for (const Parameter& p : s.parameters()) out.push_back(p.name);
  return out;
}

TEST(SampleSpace, DefaultSetOnTheClimbingExample) {
  const Scenario sc = Climbing();
  const SampleSpace space(sc, DefaultUncertainty());
  // Switches: the ramps at 0.274, 0.4825 and 0.6835 s (the knot at t = 0 is the
  // start, not a switch); levels: the three non-zero plateaus.
  EXPECT_EQ(Names(space), (std::vector<std::string>{
                              "step.gap", "profile.knot_time[1]", "profile.knot_time[2]",
                              "profile.knot_time[3]", "profile.knot_level[0]", "profile.knot_level[1]",
                              "profile.knot_level[2]", "robot.tire_friction"}));
  EXPECT_EQ(space.parameters()[1].knots, (std::vector<int>{1, 2}));
  EXPECT_EQ(space.parameters()[5].knots, (std::vector<int>{2, 3}));
  EXPECT_DOUBLE_EQ(space.parameters()[0].nominal, 0.3825);
}

TEST(SampleSpace, ApplyMovesSwitchesRigidlyAndScalesPlateaus) {
  const Scenario sc = Climbing();
  const SampleSpace space(sc, DefaultUncertainty());
  std::vector<double> draws = {0.004, -0.003, 0.002, 0.0, 0.05, -0.05, 0.0, 0.75}, applied;
  space.AppliedValues(sc, draws, applied);
  Scenario out;
  space.Apply(sc, applied, out);
  EXPECT_DOUBLE_EQ(out.step.gap_m, 0.3825 + 0.004);
  EXPECT_EQ(out.robot.tire_friction, 0.75);
  const auto& k = out.profile.knots();
  const auto& k0 = sc.profile.knots();
  EXPECT_DOUBLE_EQ(k[1].time_s, k0[1].time_s - 0.003);
  EXPECT_DOUBLE_EQ(k[2].time_s - k[1].time_s, k0[2].time_s - k0[1].time_s);  // the ramp keeps its length
  EXPECT_DOUBLE_EQ(k[3].time_s, k0[3].time_s + 0.002);
  EXPECT_DOUBLE_EQ(k[0].accel_mps2, k0[0].accel_mps2 * 1.05);
  EXPECT_DOUBLE_EQ(k[1].accel_mps2, k0[1].accel_mps2 * 1.05);
  EXPECT_DOUBLE_EQ(k[2].accel_mps2, k0[2].accel_mps2 * 0.95);
  EXPECT_EQ(k[6].accel_mps2, 0.0);
  // Everything else is the nominal's.
  Scenario back = out;
  back.step = sc.step, back.robot = sc.robot, back.profile = sc.profile;
  EXPECT_EQ(back, sc);
}

TEST(SampleSpace, DrawsDependOnSeedIndexAndNameOnly) {
  const Scenario sc = Climbing();
  const SampleSpace space(sc, DefaultUncertainty());
  UncertaintyModel gap_only;
  gap_only.inputs = {DefaultUncertainty().inputs[0]};
  const SampleSpace small(sc, gap_only);
  std::vector<double> a, b, c, d;
  space.Draw(5, 11, a);
  space.Draw(5, 11, b);
  space.Draw(6, 11, c);
  small.Draw(5, 11, d);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(d[0], a[0]);  // other parameters do not shift the gap's stream
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_GE(a[p], space.parameters()[p].distribution.SupportMin());
    EXPECT_LE(a[p], space.parameters()[p].distribution.SupportMax());
  }
}

TEST(Distribution, TruncatedNormalStaysInsideAndDiscreteCoversValues) {
  Distribution n;
  n.kind = Distribution::Kind::kNormal;
  n.mean = 0.0, n.sd = 1.0, n.lower = -0.5, n.upper = 2.0;
  for (double u : {1e-12, 0.01, 0.5, 0.99, 1 - 1e-12}) {
    EXPECT_GE(n.FromUniform(u), -0.5);
    EXPECT_LE(n.FromUniform(u), 2.0);
  }
  EXPECT_NEAR(n.FromUniform(1e-15), -0.5, 1e-6);
  Distribution d;
  d.kind = Distribution::Kind::kDiscrete;
  d.values = {3.0, 7.0};
  EXPECT_EQ(d.FromUniform(0.49), 3.0);
  EXPECT_EQ(d.FromUniform(0.51), 7.0);
}

TEST(SampleSpace, RejectsDistributionsThatGiveImpossibleValues) {
  const Scenario sc = Climbing();
  UncertaintyModel m;
  UncertainInput mass;
  mass.target = Target::kSliderMass;
  mass.distribution.kind = Distribution::Kind::kNormal;
  mass.distribution.sd = 0.01;
  mass.distribution.lower = -INFINITY, mass.distribution.upper = INFINITY;
  m.inputs = {mass};
  try {
    SampleSpace s(sc, m);
    FAIL() << "an untruncated normal on a mass was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slider.mass"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::robust
