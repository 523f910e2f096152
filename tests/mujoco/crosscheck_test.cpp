// mujoco/crosscheck: every example in both engines. The outcomes must agree,
// or the difference is the one docs/physics-crosscheck.md explains (listed
// here with the reason): the rigid model's verdict ends the run at the
// first touch of the step, MuJoCo shows what the robot does afterwards.
#include "mujoco/crosscheck.hpp"

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::mujoco {
namespace {

TEST(Crosscheck, RigidEventTimesTakeTheFirstOfEachKind) {
  Result r;
  auto event = [](double t, EventKind kind, Side side) {
    Event e;
    e.t_s = t, e.kind = kind, e.side = side;
    return e;
  };
  r.events = {event(0.1, EventKind::kLiftoff, Side::kFront), event(0.2, EventKind::kLandingTop, Side::kFront),
              event(0.25, EventKind::kLiftoff, Side::kFront), event(0.3, EventKind::kLiftoff, Side::kRear),
              event(0.4, EventKind::kLandingTop, Side::kRear)};
  const ClimbEventTimes e = RigidEventTimes(r);
  EXPECT_DOUBLE_EQ(*e.front_liftoff_s, 0.1);
  EXPECT_DOUBLE_EQ(*e.front_on_top_s, 0.2);
  EXPECT_DOUBLE_EQ(*e.rear_liftoff_s, 0.3);
  EXPECT_DOUBLE_EQ(*e.rear_on_top_s, 0.4);
  EXPECT_FALSE(RigidEventTimes(Result{}).front_liftoff_s.has_value());
}

TEST(Crosscheck, RigidEventTimesReadLiftsAndArrivalsFromThePhases) {
  // The front wheel's landing on the top lifts the rear inside the impact
  // (REAR_PIVOT -> FRONT_PIVOT): no rear_liftoff event, but the rear left the
  // ground then; later the rear rolls over the corner onto the top.
  Phase rear_pivot;
  rear_pivot.front = Surface::kNone;
  Phase front_pivot_top;
  front_pivot_top.rear = Surface::kNone, front_pivot_top.front = Surface::kTop;
  Phase rear_corner = front_pivot_top;
  rear_corner.rear = Surface::kCorner;
  Phase top = front_pivot_top;
  top.rear = Surface::kTop;
  Result r;
  auto event = [](double t, EventKind kind, Side side, const Phase& from, const Phase& to) {
    Event e;
    e.t_s = t, e.kind = kind, e.side = side, e.from = from, e.to = to;
    return e;
  };
  r.events = {event(0.2, EventKind::kLiftoff, Side::kFront, Phase{}, rear_pivot),
              event(0.397, EventKind::kLandingTop, Side::kFront, rear_pivot, front_pivot_top),
              event(0.6, EventKind::kLandingCorner, Side::kRear, front_pivot_top, rear_corner),
              event(0.7, EventKind::kRolledOver, Side::kRear, rear_corner, top),
              event(1.208, EventKind::kLiftoff, Side::kRear, top, front_pivot_top)};
  const ClimbEventTimes e = RigidEventTimes(r);
  EXPECT_DOUBLE_EQ(*e.front_liftoff_s, 0.2);
  EXPECT_DOUBLE_EQ(*e.front_on_top_s, 0.397);
  EXPECT_DOUBLE_EQ(*e.rear_liftoff_s, 0.397);
  EXPECT_DOUBLE_EQ(*e.rear_on_top_s, 0.7);
}

/// Measured differences (docs/physics-crosscheck.md, "Every example").
const std::map<std::string, std::pair<Outcome, Outcome>> kExpectedDifferences = {
    // (examples/climbing.toml, re-tuned for the frictional impacts and the
    // at-rest rule, climbs and comes to rest in both engines: no entry.)
    // (thesis_final, thesis_prelim: the front wheel meets the riser; since
    // issue 26 it is wedged in the step's foot and the robot tips over it,
    // flipped_forward in both engines: no entry.)
    // A synthesis answer under the default (acceleration-prescribed) drive:
    // climbed in the rigid model, not in MuJoCo's speed servo
    // (docs/physics-crosscheck.md, "The synthesised designs").
    {"robust_candidate_0.5g", {Outcome::kClimbed, Outcome::kFlippedBackward}},
};

TEST(Crosscheck, EveryExampleAgreesOrDiffersAsDocumented) {
  const std::filesystem::path dir = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    const Crosscheck c = RunCrosscheck(LoadScenarioToml(entry.path()));
    const std::string name = entry.path().stem().string();
    ++checked;
    EXPECT_EQ(c.mujoco.warnings, 0) << name << ": " << c.mujoco.warning_summary;
    const auto expected = kExpectedDifferences.find(name);
    if (expected == kExpectedDifferences.end()) {
      EXPECT_EQ(ToString(c.mujoco.outcome), std::string(ToString(c.rigid.outcome))) << name << ": " << c.mujoco.message;
    } else {
      EXPECT_EQ(ToString(c.rigid.outcome), std::string(ToString(expected->second.first))) << name;
      EXPECT_EQ(ToString(c.mujoco.outcome), std::string(ToString(expected->second.second)))
          << name << ": " << c.mujoco.message;
    }
    const nlohmann::json j = CrosscheckToJson(c);
    EXPECT_EQ(j["rigid"]["outcome"], ToString(c.rigid.outcome));
    EXPECT_EQ(j["mujoco"]["outcome"], ToString(c.mujoco.outcome));
    EXPECT_EQ(j["same_outcome"], c.SameOutcome());
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace stepsynth::mujoco
