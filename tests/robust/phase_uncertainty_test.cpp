// profile.knot_level and profile.knot_time on a phased drive profile
// (robust/phase_uncertainty.*): the phases' levels scatter like a knot
// profile's plateaus, their durations and time-outs jitter like switch times.
#include "robust/phase_uncertainty.hpp"

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "robust/evaluation.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::robust {
namespace {

// approach (0, range trigger, 4 s time-out) | accelerate 6.864655 for 0.274 s |
// brake: ramp 6.864655 -> -6.864655, 0.2085 s | reaccelerate: ramp -> 5, 0.201 s | coast: ramp -> 0.
Scenario Triggered() {
  return LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing_triggered.toml");
}
constexpr double kA = 6.864655;

UncertaintyModel Only(const std::string& table) {
  const auto m = ParseUncertaintyToml("[uncertainty]\n" + table);
  if (!m) throw std::logic_error("no [uncertainty] table");
  return *m;
}
const UncertaintyModel kLevels = Only("\"profile.knot_level\" = { uniform = [-0.05, 0.05], mode = \"fraction\" }\n");

std::vector<std::string> Names(const SampleSpace& s) {
  std::vector<std::string> out;
  for (const Parameter& p : s.parameters()) out.push_back(p.name);
  return out;
}
double Level(const Scenario& s, int phase, int knot) {
  return s.drive_phases[static_cast<std::size_t>(phase)].level.knots()[static_cast<std::size_t>(knot)].accel_mps2;
}

TEST(PhaseUncertainty, PlateausRunOnIntoTheNextPhasesOpeningRamp) {
  const SampleSpace space(Triggered(), kLevels);
  // The coasting levels (approach, coast) are left alone in fraction mode.
  ASSERT_EQ(Names(space), (std::vector<std::string>{"profile.knot_level[accelerate]", "profile.knot_level[brake]",
                                                    "profile.knot_level[reaccelerate]"}));
  EXPECT_EQ(space.parameters()[0].phase_knots, (std::vector<PhaseKnot>{{1, 0}, {2, 0}}));
  EXPECT_EQ(space.parameters()[1].phase_knots, (std::vector<PhaseKnot>{{2, 1}, {3, 0}}));
  EXPECT_EQ(space.parameters()[2].phase_knots, (std::vector<PhaseKnot>{{3, 1}, {4, 0}}));
  EXPECT_DOUBLE_EQ(space.parameters()[0].nominal, kA);
  EXPECT_DOUBLE_EQ(space.parameters()[1].nominal, -kA);
  EXPECT_DOUBLE_EQ(space.parameters()[2].nominal, 5.0);
  // Offset mode keeps the zero plateaus, named after the phase they begin in.
  const SampleSpace offset(Triggered(), Only("\"profile.knot_level\" = { uniform = [-0.5, 0.5] }\n"));
  EXPECT_EQ(Names(offset), (std::vector<std::string>{"profile.knot_level[approach]", "profile.knot_level[accelerate]",
                                                     "profile.knot_level[brake]", "profile.knot_level[reaccelerate]",
                                                     "profile.knot_level[coast]"}));
}

TEST(PhaseUncertainty, OnlyKnotLevelScattersTheTriggeredScenariosPhaseLevelsDeterministically) {
  const Scenario sc = Triggered();
  const SampleSpace space(sc, kLevels);
  std::set<double> accelerate_levels;
  for (long i = 0; i < 20; ++i) {
    const Scenario s = SampleScenario(space, sc, 3, i);
    std::vector<double> draws;
    space.Draw(3, static_cast<std::uint64_t>(i), draws);
    EXPECT_DOUBLE_EQ(Level(s, 1, 0), kA * (1.0 + draws[0])) << i;
    EXPECT_EQ(Level(s, 2, 0), Level(s, 1, 0)) << "the brake's ramp starts at the accelerate level";
    EXPECT_DOUBLE_EQ(Level(s, 2, 1), -kA * (1.0 + draws[1])) << i;
    EXPECT_EQ(Level(s, 3, 0), Level(s, 2, 1));
    EXPECT_DOUBLE_EQ(Level(s, 3, 1), 5.0 * (1.0 + draws[2])) << i;
    EXPECT_EQ(Level(s, 4, 0), Level(s, 3, 1));
    EXPECT_EQ(Level(s, 0, 0), 0.0) << "the approach coasts";
    EXPECT_EQ(Level(s, 4, 1), 0.0);
    EXPECT_LE(std::abs(Level(s, 1, 0) / kA - 1.0), 0.05 + 1e-12);
    accelerate_levels.insert(Level(s, 1, 0));
    // Nothing else moves: the triggers, durations, gap and friction are the nominal's.
    Scenario back = s;
    for (std::size_t p = 0; p < back.drive_phases.size(); ++p) back.drive_phases[p].level = sc.drive_phases[p].level;
    back.name = sc.name;
    EXPECT_EQ(back, sc) << i;
  }
  EXPECT_EQ(accelerate_levels.size(), 20u) << "the samples differ in their phase levels";
  // Deterministic per (seed, sample, parameter): the same sample again, the
  // same draw with other parameters declared; another seed differs.
  EXPECT_EQ(SampleScenario(space, sc, 3, 7).drive_phases, SampleScenario(space, sc, 3, 7).drive_phases);
  EXPECT_NE(Level(SampleScenario(space, sc, 4, 7), 1, 0), Level(SampleScenario(space, sc, 3, 7), 1, 0));
  const SampleSpace wider(sc, DefaultUncertainty());
  const Scenario a = SampleScenario(space, sc, 3, 7), b = SampleScenario(wider, sc, 3, 7);
  EXPECT_EQ(Level(a, 1, 0), Level(b, 1, 0));
  EXPECT_EQ(Level(a, 3, 1), Level(b, 3, 1));
}

TEST(PhaseUncertainty, DurationsTimeOutsAndInnerSwitchesJitterLikeKnotTimes) {
  Scenario sc = Triggered();
  // An inner switch: accelerate holds kA to 0.1 s, then ramps to 6 m/s^2 in 1 ms.
  sc.drive_phases[1].level = AccelerationProfile({{0.0, kA}, {0.1, kA}, {0.101, 6.0}});
  sc.drive_phases[2].level = AccelerationProfile({{0.0, 6.0}, {0.001, -kA}});
  const SampleSpace space(sc, Only("\"profile.knot_time\" = { uniform = [\"-10 ms\", \"10 ms\"] }\n"));
  ASSERT_EQ(Names(space), (std::vector<std::string>{"profile.knot_time[approach.timeout]",
                                                    "profile.knot_time[accelerate.1]", "profile.knot_time[accelerate]",
                                                    "profile.knot_time[brake]", "profile.knot_time[reaccelerate]"}))
      << "the ramps at a phase's start move with the phase";
  EXPECT_EQ(space.parameters()[1].phase_knots, (std::vector<PhaseKnot>{{1, 1}, {1, 2}}));
  std::vector<double> applied;
  space.AppliedValues(sc, std::vector<double>{0.01, -0.004, 0.003, -0.002, 0.001}, applied);
  Scenario out;
  space.Apply(sc, applied, out);
  EXPECT_DOUBLE_EQ(out.drive_phases[0].timeout_s, 4.01);
  const auto& k = out.drive_phases[1].level.knots();
  EXPECT_DOUBLE_EQ(k[1].time_s, 0.096);
  EXPECT_DOUBLE_EQ(k[2].time_s - k[1].time_s, 0.001) << "the ramp keeps its length";
  EXPECT_DOUBLE_EQ(out.drive_phases[1].until->threshold, 0.274 + 0.003);
  EXPECT_DOUBLE_EQ(out.drive_phases[2].until->threshold, 0.2085 - 0.002);
  EXPECT_DOUBLE_EQ(out.drive_phases[3].until->threshold, 0.201 + 0.001);
  EXPECT_EQ(out.drive_phases[0].until, sc.drive_phases[0].until) << "a sensed trigger is not a knot time";
  EXPECT_TRUE(IsValid(out));
  // A jitter larger than a duration leaves it > 0; one past the next knot keeps the order.
  space.AppliedValues(sc, std::vector<double>{-5.0, 0.5, -1.0, 0.0, 0.0}, applied);
  space.Apply(sc, applied, out);
  EXPECT_GT(out.drive_phases[0].timeout_s, 0.0);
  EXPECT_GT(out.drive_phases[1].until->threshold, 0.0);
  const auto& late = out.drive_phases[1].level.knots();
  EXPECT_GT(late[1].time_s, late[0].time_s);
  EXPECT_GT(late[2].time_s, late[1].time_s);
}

TEST(PhaseUncertainty, AnElapsedTriggersNoiseAddsToItsDurationJitter) {
  Scenario sc = Triggered();
  sc.drive_phases[1].until->noise = 0.002;  // the accelerate timer: 2 ms sd
  const SampleSpace space(sc, Only("\"profile.knot_time\" = { uniform = [\"-10 ms\", \"10 ms\"] }\n"
                                   "\"trigger.noise\" = { normal = [0, 1], truncate = [-3, 3] }\n"));
  // The table's keys come sorted: knot_time, then noise; the noise applies on top either way.
  ASSERT_EQ(Names(space), (std::vector<std::string>{"profile.knot_time[approach.timeout]",
                                                    "profile.knot_time[accelerate]", "profile.knot_time[brake]",
                                                    "profile.knot_time[reaccelerate]", "trigger.noise[approach]",
                                                    "trigger.noise[accelerate]"}));
  std::vector<double> applied;
  space.AppliedValues(sc, std::vector<double>{0.0, 0.004, 0.0, 0.0, 0.0, 1.5}, applied);
  Scenario out;
  space.Apply(sc, applied, out);
  EXPECT_NEAR(out.drive_phases[1].until->threshold, 0.274 + 0.004 + 0.003, 1e-15);
}

TEST(PhaseUncertainty, AnotherPhaseStructureIsAnErrorNotAnOutOfRangeWrite) {
  const Scenario sc = Triggered();
  const SampleSpace space(sc, kLevels);
  Scenario shorter = sc;
  shorter.drive_phases[2].level = AccelerationProfile({{0.0, -kA}});
  std::vector<double> applied{kA, -kA, 5.0};
  Scenario out;
  try {
    space.Apply(shorter, applied, out);
    ADD_FAILURE() << "a phase with fewer knots must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("brake"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::robust
