// The continuous progress through the climb: crafted runs just before and
// just after every stage boundary, in order, give increasing values; a climb
// is exactly kClimbStages; real simulations rank as expected.
#include "problems/progress.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems {
namespace {

Event MakeEvent(double t, EventKind kind, Side side) {
  Event e;
  e.t_s = t, e.kind = kind, e.side = side;
  return e;
}

Sample At(double t, double front_load, double rear_load, double z) {
  Sample s;
  s.t_s = t;
  s.front_load_n = front_load;
  s.rear_load_n = rear_load;
  s.z_m = z;
  return s;
}

/// A run that reached `stage` milestones; `late` puts it at the end of the
/// next stage (its continuation close to 1), otherwise at its start.
Result Crafted(const Scenario& sc, int stage, bool late) {
  const double H = sc.step.height_m, r0 = sc.robot.wheel_radius_m;
  Result r;
  r.outcome = Outcome::kStalled;
  r.end_time_s = 1.0;
  r.margins.front_clearance_m = r.margins.rear_clearance_m = late ? 0.05 : -0.05;
  r.peaks.theta_max_rad = stage >= 1 && late ? 0.99 * std::asin(H / sc.robot.wheelbase_m) : 0.0;
  const std::pair<EventKind, Side> kinds[] = {{EventKind::kLiftoff, Side::kFront},
                                               {EventKind::kOverRiser, Side::kFront},
                                               {EventKind::kLandingTop, Side::kFront},
                                               {EventKind::kLiftoff, Side::kRear}};
  const double times[] = {0.1, 0.2, 0.3, 0.4};
  for (int k = 0; k < std::min(stage, 4); ++k) r.events.push_back(MakeEvent(times[k], kinds[k].first, kinds[k].second));
  if (stage >= 6) r.events.push_back(MakeEvent(0.5, EventKind::kOverRiser, Side::kRear));
  if (stage >= 7) r.events.push_back(MakeEvent(0.6, EventKind::kLandingTop, Side::kRear));
  const bool rise = stage >= 5 || (stage == 4 && late);
  const double rise_m = stage >= 5 ? 1.05 * H : 0.95 * H;
  // Front load: falls to almost 0 only in a late stage 0; rear load: from
  // t = 0.3 (the front landing) falls to almost 0 only in a late stage 3.
  const double front = stage == 0 && late ? 0.01 : 10.0;
  const double rear = stage == 3 && late ? 0.01 : stage >= 4 ? 0.0 : 10.0;
  r.trajectory = {At(0.0, 10.0, 10.0, r0), At(0.3, front, 10.0, r0), At(0.35, front, rear, r0),
                  At(0.45, front, rear, rise ? r0 + rise_m : r0), At(0.55, front, rear, rise ? r0 + rise_m : r0)};
  const double L = sc.robot.wheelbase_m, gap = sc.step.gap_m;
  if (stage == 1 && late) {  // the front wheel at the riser line, H up
    Sample& s = r.trajectory[2];
    s.theta_rad = 1.01 * std::asin(H / L);
    s.x_m = L + gap - L * std::cos(s.theta_rad);
  }
  if (stage == 5 && late) r.trajectory[4].x_m = L + gap;  // the rear wheel at the riser line, H up
  r.margins.nose_margin_rad = late ? 1.0 : 0.0;
  if (stage >= 7) r.end_time_s = 0.6 + (late ? 0.99 : 0.0) * sc.simulation.settle_time_s;
  return r;
}

TEST(ClimbProgress, IncreasesAcrossEveryStageBoundaryAndInsideEachStage) {
  const Scenario sc = testing::Climber();
  double previous = -1.0;
  for (int stage = 0; stage < kClimbStages; ++stage) {
    for (bool late : {false, true}) {
      const ClimbProgressParts p = MeasureClimbProgress(Crafted(sc, stage, late), sc);
      EXPECT_EQ(static_cast<int>(p.stage), stage) << "stage " << stage << (late ? " late" : " early");
      EXPECT_GE(p.fraction, 0.0);
      EXPECT_LT(p.fraction, 1.0);
      EXPECT_GT(p.value, previous) << "stage " << stage << (late ? " late" : " early");
      if (late) {
        EXPECT_GT(p.fraction, 0.5) << "stage " << stage << ": the continuation moved";
      }
      previous = p.value;
    }
  }
  Result climbed = Crafted(sc, 7, true);
  climbed.outcome = Outcome::kClimbed;
  EXPECT_DOUBLE_EQ(ClimbProgress(climbed, sc), kClimbStages);
  EXPECT_GT(kClimbStages, previous);
}

TEST(ClimbProgress, ARunStillSwingingOnTheTopMovesTowardRestAsTheSwingDecays) {
  // On the top for longer than the settle time when the run ends (timeout),
  // the slider still swinging: the smaller the swing, the more progress, and
  // never a climb's kClimbStages.
  const Scenario sc = testing::Climber();
  Result r = Crafted(sc, 7, true);
  r.outcome = Outcome::kTimeout;
  r.end_time_s = 6.0;
  double previous = 0.0;
  for (double amplitude : {0.05, 0.02, 0.01, 0.006}) {
    Sample end = r.trajectory.back();
    end.t_s = 6.0;
    end.delta_m = amplitude;  // at a turning point: the swing is the displacement from rest
    end.delta_dot_mps = 0.0;
    r.trajectory.push_back(end);
    const ClimbProgressParts p = MeasureClimbProgress(r, sc);
    r.trajectory.pop_back();
    EXPECT_EQ(p.stage, ClimbStage::kRearOnTop);
    EXPECT_GT(p.value, previous) << amplitude;
    EXPECT_LT(p.value, kClimbStages);
    previous = p.value;
  }
}

TEST(ClimbProgress, MilestonesCountOnlyInOrder) {
  const Scenario sc = testing::Climber();
  Result r = Crafted(sc, 3, false);
  r.events.insert(r.events.begin(), MakeEvent(0.05, EventKind::kLiftoff, Side::kRear));  // before the front lands: not a pop-up
  r.events.pop_back();  // no front landing on the top any more
  EXPECT_EQ(MeasureClimbProgress(r, sc).stage, ClimbStage::kFrontOverRiser);
  EXPECT_EQ(ClimbStageNames(r, sc), (std::vector<std::string>{"front lifts", "front over the riser"}));
}

TEST(ClimbProgress, RealRunsRankByHowFarTheyGot) {
  const Scenario climber = testing::Climber();
  EXPECT_DOUBLE_EQ(ClimbProgress(Simulate(climber), climber), kClimbStages);
  const Scenario blocked = testing::Climber(0.19);  // the rear wheels meet the riser
  const double p_blocked = ClimbProgress(Simulate(blocked), blocked);
  EXPECT_GT(p_blocked, static_cast<double>(ClimbStage::kFrontOnTop));
  EXPECT_LT(p_blocked, kClimbStages);
  Scenario idle = climber;
  idle.profile = AccelerationProfile({{0.0, 0.0}});
  idle.start_speed_mps = 0.0;
  EXPECT_LT(ClimbProgress(Simulate(idle), idle), 1.0);
}

}  // namespace
}  // namespace stepsynth::problems
