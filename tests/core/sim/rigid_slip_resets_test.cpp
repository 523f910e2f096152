// The tyre-slip resets (core/sim/rigid_slip_resets.cpp) while a wheel is on
// the step's corner (robot.traction = "slip", docs/model.md section 3, "Slip
// beside the step's corner or face"): a border design whose rear wheel comes
// down on the corner while the front stands on the top, an impact that leaves
// the driven axles slower than their rims. Both driven tyres then slide at
// exactly mu N (the front on the top slips, the rear on the corner slides
// against the same rims), they are pulled back up to the rims' speed and roll
// again where the axle meets the rims, with E - W + D constant throughout.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

/// Border design #96 of the agreement benchmark (docs/physics-crosscheck.md,
/// scripts/agreement_benchmark.py, seed 1): the second robot
/// (examples/my_robot.toml) with all-wheel drive at the climbing border.
Scenario RearLandsOnTheCorner(Traction traction) {
  Scenario sc = ParseScenarioToml(R"(
name = "border_96"
[robot]
mass = "2.5 kg"
wheelbase = "20 cm"
wheel_radius = "4 cm"
cog = ["9 cm", "6 cm"]
height = "12 cm"
drive = "all"
tire_friction = 0.9
[slider]
mass = "1.2961957278800305 kg"
stiffness = "0.1467035239268707 N/mm"
damping = 1.5
rest = "26.036677452599655 cm"
height = "30.900558293241325 cm"
rail = ["-10 cm", "40 cm"]
[step]
height = "4.5 cm"
gap = 0.30090625000000004
[profile]
start_speed = "10 cm/s"
accel = "0.6752941956922366 g"
accel_time = "0.3272440377720321 s"
brake = "0.6859135341899125 g"
brake_time = "0.1731803374946619 s"
after = 0.0
[simulation]
sample_rate = 2000
)");
  sc.robot.traction = traction;
  return sc;
}

bool OnTheCorner(const Phase& p) { return p.rear == Surface::kCorner && p.front == Surface::kTop; }

TEST(RigidSlipResets, BesideTheRearOnTheCornerTheTyresSlipAtMuNUntilTheAxleMeetsTheRims) {
  const Scenario sc = RearLandsOnTheCorner(Traction::kSlip);
  const Result r = Simulate(sc);
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.message;
  const auto landing = std::find_if(r.events.begin(), r.events.end(), [](const Event& e) {
    return e.Is(EventKind::kLandingCorner, Side::kRear) && OnTheCorner(e.to);
  });
  ASSERT_NE(landing, r.events.end()) << r.FullReport();
  // The flat front tyre beside the corner slips backward (its axle behind the
  // rims), and the driven rear on the corner slides against the same rims.
  EXPECT_EQ(landing->to.slip, Slip::kBackward) << ToString(*landing);
  const auto slide = std::find_if(landing, r.events.end(), [](const Event& e) {
    return e.Is(EventKind::kStepSlideStart, Side::kRear);
  });
  ASSERT_NE(slide, r.events.end()) << r.FullReport();
  EXPECT_EQ(slide->t_s, landing->t_s) << "settled at the landing's restart";
  EXPECT_EQ(slide->to.corner_slip, CornerSlip::kSlideBackward);
  const auto end = std::find_if(slide, r.events.end(), [](const Event& e) { return e.kind == EventKind::kSlipEnd; });
  ASSERT_NE(end, r.events.end());
  const bool held = std::any_of(r.events.begin(), end, [](const Event& e) { return e.kind == EventKind::kBrakeHold; });
  ASSERT_FALSE(held) << "the rims' speed below assumes no brake hold";
  auto rim = [&](double t) { return sc.start_speed_mps + sc.profile.VelocityChange(t); };
  const double mu = sc.robot.tire_friction, L = sc.robot.wheelbase_m;
  int slipping = 0;
  for (const Sample& s : r.trajectory) {
    if (s.t_s <= slide->t_s || !OnTheCorner(s.phase) || s.phase.slip != Slip::kBackward ||
        s.phase.corner_slip != CornerSlip::kSlideBackward)
      continue;
    ++slipping;
    // Both at the friction limit, forward: the rims pull the axles on.
    EXPECT_NEAR(s.traction_n, mu * (s.rear_load_n + s.front_load_n), 1e-9 * (1.0 + s.rear_load_n + s.front_load_n))
        << "t = " << s.t_s;
    const double front_axle_speed = s.speed_mps - L * std::sin(s.theta_rad) * s.theta_dot_radps;
    EXPECT_LT(front_axle_speed, rim(s.t_s)) << "t = " << s.t_s;
  }
  EXPECT_GT(slipping, 20) << "samples in the slide on the corner";
  // Rolling again exactly where the driven axle has caught up with its rims.
  const auto at_end =
      std::find_if(r.trajectory.begin(), r.trajectory.end(), [&](const Sample& s) { return s.t_s >= end->t_s; });
  ASSERT_NE(at_end, r.trajectory.end());
  const double axle = end->side == Side::kRear
                          ? at_end->speed_mps
                          : at_end->speed_mps - L * std::sin(at_end->theta_rad) * at_end->theta_dot_radps;
  EXPECT_NEAR(axle, rim(end->t_s), 1e-6) << ToString(*end);
  // The energy balance holds through the landings, the slip and the rest of the run.
  const Sample& s0 = r.trajectory.front();
  const double e0 = s0.energy_j - s0.drive_work_j + s0.dissipated_j;
  for (const Sample& s : r.trajectory)
    ASSERT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, e0, 1e-6) << "t = " << s.t_s << " " << s.phase.Name();
}

TEST(RigidSlipResets, WithTheDefaultRollingDriveNoTyreSlipsBesideTheCorner) {
  const Result r = Simulate(RearLandsOnTheCorner(Traction::kRolling));
  for (const Event& e : r.events) EXPECT_EQ(e.to.slip, Slip::kNone) << ToString(e);
  for (const Sample& s : r.trajectory) EXPECT_EQ(s.phase.slip, Slip::kNone) << "t = " << s.t_s;
}

}  // namespace
}  // namespace stepsynth
