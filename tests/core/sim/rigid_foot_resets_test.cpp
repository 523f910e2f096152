// Specification of the runs through the step's foot (core/sim/rigid_foot_resets.cpp):
// a wheel rolling on the ground into the riser is wedged there (entry (a)),
// a wheel whose rise up the face stops slides back down and is wedged
// (entry (b)), `*_blocked` then means wedged at rest (or at the end), and
// the energy balance E - W + D holds through every entry and exit.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

bool HasEvent(const Result& r, const std::string& name) {
  return std::any_of(r.events.begin(), r.events.end(), [&](const Event& e) { return ToString(e) == name; });
}

double WorstEnergyDrift(const Result& r) {
  const Sample& s0 = r.trajectory.front();
  const double e0 = s0.energy_j - s0.drive_work_j + s0.dissipated_j;
  double worst = 0.0;
  for (const Sample& s : r.trajectory) worst = std::max(worst, std::abs(s.energy_j - s.drive_work_j + s.dissipated_j - e0));
  return worst;
}

/// The thesis's final robot coasting into the riser on both wheels (no
/// wheelie, no drive after t = 0): its front wheel meets the face on the
/// ground and, undriven or without the friction to climb it, is wedged.
Scenario RollIntoTheRiser(DriveLayout drive, double friction) {
  Scenario sc;
  sc.robot.drive = drive;
  sc.robot.tire_friction = friction;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.start_speed_mps = 0.2;
  sc.step.gap_m = 0.05;
  sc.simulation.sample_rate_hz = 500.0;
  sc.simulation.duration_s = 3.0;
  return sc;
}

TEST(RigidFootResets, AFrontWheelRollingIntoTheRiserIsWedgedAndTheRobotBlockedAtRestThere) {
  // Rear drive: the undriven front meets the riser at 0.2 m/s and is not
  // sent up the face (it takes no tangential impulse): it is wedged, the
  // rear's rims keep turning at 0.2 m/s and slide (the robot cannot move).
  const Result r = Simulate(RollIntoTheRiser(DriveLayout::kRear, 0.8));
  EXPECT_TRUE(HasEvent(r, "front_wedged"));
  EXPECT_EQ(r.outcome, Outcome::kFrontBlocked) << r.message;
  EXPECT_NE(r.message.find("wedged"), std::string::npos) << r.message;
  EXPECT_LT(WorstEnergyDrift(r), 1e-6) << "J";
  // The slip of the rear tyres dissipates: D grows after the wedge at mu N_rear |v_rim|.
  EXPECT_GT(r.trajectory.back().dissipated_j, r.trajectory.front().dissipated_j);
}

// Entry (b): the sampled 0.5 g design of docs/physics-crosscheck.md whose
// rear wheel, rising up the face by friction, stops (sample 3 of
// `stepsynth robustness /tmp/exp/fin_s1.toml --samples 200 --seed 2`, which
// MuJoCo climbs): before issue 26 the run ended there, `rear_blocked`
// (rear_stopped_on_step at 0.628 s); now the wheel slides back down, the
// front lands on the top, and the braking pitches the body nose-down about
// the front and carries the rear over (MuJoCo: rear on the top at 0.706 s).
constexpr const char* kSample3 = R"toml(
name = "0.5 g robust design, robustness sample 3 (seed 2)"
[robot]
mass = 1.81436948
wheelbase = 0.17145
wheel_radius = 0.038099999999999995
cog = [0.08255, 0.07619999999999999]
height = 0.127
drive = "all"
tire_friction = 0.8113701830348006
[slider]
mass = 1.7470548462448352
stiffness = 299.98996636591573
damping = 2.2380441012665817
rail_friction = 0.005
rest = 0.1341857922444727
height = 0.304795145035968
rail = [-0.09441420775552731, 0.3627857922444727]
inertia = 0.0
[step]
height = 0.041275
gap = 0.38144101612713466
[profile]
start_speed = 2.0201594000627313e-05
knots = [
  [0.0, 5.096098415014549], [0.32505538505581505, 5.096098415014549],
  [0.32605538505581505, -4.715600136206768], [0.8283067022348964, -4.715600136206768],
  [0.8293067022348964, 4.680820330886522], [0.9754891896003715, 4.680820330886522],
  [0.9764891896003715, 0.0],
]
[simulation]
sample_rate = 500.0
)toml";

TEST(RigidFootResets, ARearWheelWhoseRiseUpTheFaceStopsSlidesBackAndTheRobotClimbs) {
  const Scenario sc = ParseScenarioToml(kSample3);
  const Result r = Simulate(sc);
  EXPECT_TRUE(HasEvent(r, "rear_landing_face"));
  EXPECT_TRUE(HasEvent(r, "rear_stopped_on_step"));
  EXPECT_EQ(r.outcome, Outcome::kClimbed) << r.message;
  // The rear meets the face from the air while the brake holds the front on
  // the top: the hold's zeroing of the front axle's speed at a restart is
  // booked as the brake's work (it left E - W + D 0.046 J off at 0.6745 s).
  EXPECT_LT(WorstEnergyDrift(r), 1e-6) << "J";
}

TEST(RigidFootResets, TheEnergyBalanceHoldsThroughTheWedgeForEveryDriveLayout) {
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    for (double mu : {0.3, 0.8}) {
      const Result r = Simulate(RollIntoTheRiser(drive, mu));
      ASSERT_FALSE(r.trajectory.empty());
      EXPECT_LT(WorstEnergyDrift(r), 1e-6) << static_cast<int>(drive) << " mu " << mu << ": " << r.message;
      EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
    }
  }
}

}  // namespace
}  // namespace stepsynth
