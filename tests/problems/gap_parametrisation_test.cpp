// The landing parametrisation: the gap computed from the flat-ground probe
// lands the front wheel where asked on the real step.
#include "problems/gap_parametrisation.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems {
namespace {

/// Front axle's distance past the riser when the front wheel lands on the top; NAN if it does not.
double LandingPastRiser(const Scenario& sc) {
  Scenario s = sc;
  s.simulation.sample_rate_hz = 1000.0;
  const Result r = Simulate(s);
  double t_land = NAN;
  for (const Event& e : r.events)
    if (e.Is(EventKind::kLandingTop, Side::kFront)) {
      t_land = e.t_s;
      break;
    }
  if (std::isnan(t_land)) return NAN;
  const Sample& first = r.trajectory.front();
  const double L = sc.robot.wheelbase_m;
  const double riser = first.x_m + L * std::cos(first.theta_rad) + sc.robot.wheel_radius_m + sc.step.gap_m;
  for (const Sample& q : r.trajectory)
    if (q.t_s >= t_land) return q.x_m + L * std::cos(q.theta_rad) - riser;
  return NAN;
}

TEST(GapParametrisation, TheProbeGapLandsTheFrontWheelWhereAsked) {
  Scenario sc = testing::Climber();
  const FrontLandingProbe probe = ProbeFrontLanding(sc);
  ASSERT_TRUE(probe.rises);
  for (double landing : {0.02, 0.05}) {
    sc.step.gap_m = GapForLanding(sc, landing);
    ASSERT_GT(sc.step.gap_m, 0.0);
    EXPECT_NEAR(LandingPastRiser(sc), landing, 0.005) << "landing " << landing << " gap " << sc.step.gap_m;
  }
}

TEST(GapParametrisation, AFrontWheelThatNeverRisesTakesItsHighestPoint) {
  Scenario sc = testing::Climber();
  sc.profile = AccelerationProfile({{0.0, 0.5}});
  const FrontLandingProbe probe = ProbeFrontLanding(sc);
  EXPECT_FALSE(probe.rises);
  EXPECT_GE(probe.travel_m, 0.0);
}

}  // namespace
}  // namespace stepsynth::problems
