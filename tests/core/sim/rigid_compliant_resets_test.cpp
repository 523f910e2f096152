// Specification of the compliant corner landing's events in a run
// (core/sim/rigid_compliant_resets.cpp, the guards compliant_release,
// compliant_roll_over and compliant_below_top of rigid_guards.cpp): a front
// wheel that lands on the corner during a pop-up meets the tyre's force
// instead of the plastic impact, and the run goes on after the tyre leaves
// the corner; the default is the impact.
#include <algorithm>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

/// examples/climbing.toml with a profile under which the front wheel comes
/// down on the step's corner from the air (rigid_guards_test.cpp's hop).
Scenario CompliantBorderDesign() {
  Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
  sc.step.gap_m = 0.38289992913835014;
  sc.robot.tire_friction = 0.9403893759127075;
  sc.profile = AccelerationProfile({{0.0, 6.938295167884596}, {0.2661765087068137, 6.938295167884596},
                                    {0.2671765087068137, -6.6725765985861365}, {0.4886798463304508, -6.6725765985861365},
                                    {0.4896798463304508, 4.83595404739971}, {0.6775327692286885, 4.83595404739971},
                                    {0.6785327692286885, 0.0}});
  sc.simulation.sample_rate_hz = 0.0;
  return sc;
}

std::vector<Event>::const_iterator FirstFrontCornerLanding(const Result& r) {
  return std::find_if(r.events.begin(), r.events.end(),
                      [](const Event& e) { return e.Is(EventKind::kLandingCorner, Side::kFront); });
}

TEST(RigidCompliantResets, TheDefaultCornerLandingIsThePlasticImpact) {
  const Result r = Simulate(CompliantBorderDesign());
  const auto landing = FirstFrontCornerLanding(r);
  ASSERT_NE(landing, r.events.end()) << r.FullReport();
  EXPECT_GT(landing->energy_loss_j, 0.0);
  EXPECT_EQ(landing->to.compliant, CompliantCorner::kNone);
  EXPECT_TRUE(std::none_of(r.events.begin(), r.events.end(),
                           [](const Event& e) { return e.kind == EventKind::kCornerRelease; }));
}

TEST(RigidCompliantResets, ACompliantLandingCarriesTheWheelUntilItsTyreLeavesTheCornerWithEveryIntegrator) {
  Scenario sc = CompliantBorderDesign();
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  std::vector<double> margins;
  for (IntegratorKind kind : {IntegratorKind::kCvode, IntegratorKind::kDopri5, IntegratorKind::kTsit5}) {
    sc.simulation.integrator = kind;
    const Result r = Simulate(sc);
    ASSERT_NE(r.outcome, Outcome::kSolverFailure) << ToString(kind) << "\n" << r.FullReport();
    const auto landing = FirstFrontCornerLanding(r);
    ASSERT_NE(landing, r.events.end()) << ToString(kind) << "\n" << r.FullReport();
    EXPECT_EQ(landing->energy_loss_j, 0.0) << "no impulse";
    EXPECT_EQ(landing->to.compliant, CompliantCorner::kFront);
    EXPECT_EQ(landing->to.front, Surface::kNone) << "the wheel is no rigid contact while its tyre is pressed in";
    // MuJoCo's tyre (the same K and damping) leaves the corner after 5-11 ms
    // (docs/physics-crosscheck.md); this one too.
    const auto release = std::find_if(landing, r.events.end(), [](const Event& e) {
      return e.Is(EventKind::kCornerRelease, Side::kFront) || e.Is(EventKind::kLandingTop, Side::kFront);
    });
    ASSERT_NE(release, r.events.end()) << ToString(kind) << "\n" << r.FullReport();
    EXPECT_GT(release->t_s - landing->t_s, 0.002) << ToString(kind);
    EXPECT_LT(release->t_s - landing->t_s, 0.02) << ToString(kind);
    EXPECT_EQ(release->to.compliant, CompliantCorner::kNone);
    margins.push_back(r.margins.climb_margin_m);
  }
  EXPECT_NEAR(margins[1], margins[0], 1e-5) << "DOPRI5 against CVODE";
  EXPECT_NEAR(margins[2], margins[0], 1e-5) << "TSIT5 against CVODE";
}

// A sample inside the contact reads the tyre's force as the wheel's load (the
// contact solve has the wheel in the air, its load 0 there).
TEST(RigidCompliantResets, TheSampledLoadOfTheWheelOnTheTyreIsTheTyresForce) {
  Scenario sc = CompliantBorderDesign();
  sc.simulation.corner_landing = CornerLandingLaw::kCompliant;
  sc.simulation.sample_rate_hz = 20000.0;
  sc.simulation.duration_s = 0.45;
  const Result r = Simulate(sc);
  const auto landing = FirstFrontCornerLanding(r);
  ASSERT_NE(landing, r.events.end()) << r.FullReport();
  int pressed = 0;
  for (const Sample& s : r.trajectory) {
    if (s.phase.compliant != CompliantCorner::kFront) continue;
    EXPECT_GE(s.front_load_n, 0.0) << s.t_s;
    pressed += s.front_load_n > 0.0;
  }
  EXPECT_GT(pressed, 20) << "samples with the tyre's force on the front wheel";
}

}  // namespace
}  // namespace stepsynth
