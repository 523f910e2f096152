// The simulator's key physics tests with every integrator offered to users
// (simulation.integrator and simulation.method): the slider's small-oscillation
// period, the wheelie threshold, the energy balance through a whole run, a
// drop onto the ground, and the event times of the examples against the CVODE
// reference. Euler is first order: it runs at a fine step (2e-5 s) and its
// tolerances are stated per test.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/sim/physics_expectations.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

struct IntegratorCase {
  const char* name;
  IntegratorKind kind;
  CvodeMethod method;
  double euler_dt_s;  ///< used by Euler only
};

std::string CaseName(const ::testing::TestParamInfo<IntegratorCase>& info) { return info.param.name; }

class IntegratorPhysics : public ::testing::TestWithParam<IntegratorCase> {
 protected:
  Scenario With(Scenario sc) const {
    sc.simulation.integrator = GetParam().kind;
    sc.simulation.method = GetParam().method;
    sc.simulation.dt_s = GetParam().euler_dt_s;
    return sc;
  }
  bool euler() const { return GetParam().kind == IntegratorKind::kEuler; }
};

const Event* FirstEvent(const Result& r, EventKind kind) {
  for (const Event& e : r.events)
    if (e.kind == kind) return &e;
  return nullptr;
}

TEST_P(IntegratorPhysics, SliderPeriodIsTwoPiSqrtMOverK) {
  Scenario sc = testing::LevelCruise();
  sc.initial.delta_m = 0.002;
  sc.simulation.sample_rate_hz = 20000.0;
  sc.simulation.duration_s = 5.0;
  sc.simulation.rtol = 1e-10;
  sc.simulation.atol = 1e-12;
  const Result r = Simulate(With(sc));
  ASSERT_EQ(r.outcome, Outcome::kTimeout) << r.message;
  std::size_t crossings = 0;
  const double period = testing::SliderPeriodFromZeroCrossings(r, &crossings);
  ASSERT_GE(crossings, 3u);
  const double expected = 2.0 * std::numbers::pi * std::sqrt(sc.slider.mass_kg / sc.slider.stiffness_npm);
  EXPECT_NEAR(period, expected, 1e-3 * expected);
}

TEST_P(IntegratorPhysics, WheelieStartsAtTheClassicThreshold) {
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.locked = true;
  sc.profile = AccelerationProfile({{0.0, 0.0}, {20.0, 40.0}});
  sc.simulation.duration_s = 10.0;
  const Result r = Simulate(With(sc));
  const Event* lift = FirstEvent(r, EventKind::kLiftoff);
  ASSERT_NE(lift, nullptr) << r.FullReport();
  const double threshold = testing::ClassicWheelieThreshold(sc);
  EXPECT_NEAR(sc.profile.Acceleration(lift->t_s), threshold, 0.01 * threshold);
}

TEST_P(IntegratorPhysics, EnergyChangeEqualsDriveWorkMinusLosses) {
  Scenario sc = testing::Lossless(testing::ThesisFinal());
  sc.simulation.sample_rate_hz = 100.0;
  sc.simulation.rtol = 1e-10;
  sc.simulation.atol = 1e-12;
  const Result r = Simulate(With(sc));
  ASSERT_GT(r.trajectory.size(), 10u);
  const double e0 = r.trajectory.front().energy_j;
  const double tolerance = (euler() ? 1e-2 : 1e-6) * std::abs(e0);
  for (const Sample& s : r.trajectory)
    EXPECT_NEAR(s.energy_j - s.drive_work_j + s.dissipated_j, e0, tolerance) << "t = " << s.t_s;
}

TEST_P(IntegratorPhysics, DropLandsAtTheFreeFallTime) {
  // Tilted back on the rear wheels with the front 5 cm up, no drive and a
  // locked slider: the body rotates down about the rear axle and the front
  // lands. The landing time is the CVODE reference's at tight tolerances.
  Scenario sc = testing::LevelCruise(0.0);
  sc.slider.locked = true;
  sc.initial.theta_rad = std::asin(0.05 / sc.robot.wheelbase_m);
  sc.simulation.duration_s = 1.0;
  Scenario ref = sc;
  ref.simulation.rtol = 1e-12, ref.simulation.atol = 1e-14;
  const Event* ref_land = nullptr;
  const Result r_ref = Simulate(ref);
  ref_land = FirstEvent(r_ref, EventKind::kLandingGround);
  ASSERT_NE(ref_land, nullptr) << r_ref.FullReport();
  const Result r = Simulate(With(sc));
  const Event* land = FirstEvent(r, EventKind::kLandingGround);
  ASSERT_NE(land, nullptr) << r.FullReport();
  EXPECT_NEAR(land->t_s, ref_land->t_s, euler() ? 1e-3 : 1e-6);
}

TEST_P(IntegratorPhysics, ExampleEventsAgreeWithTheCvodeReference) {
  for (const char* example : {"thesis_final", "climbing"}) {
    Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + example + ".toml");
    sc.simulation.sample_rate_hz = 0.0;
    Scenario ref = sc;
    ref.simulation.rtol = 1e-12, ref.simulation.atol = 1e-14;
    const Result r_ref = Simulate(ref);
    const Result r = Simulate(With(sc));
    EXPECT_EQ(r.outcome, r_ref.outcome) << example << ": " << r.message;
    // Euler (first order, dt 2e-5 s) reaches climbing's outcome through extra
    // near-grazing contact events: only its outcome is compared there.
    if (euler() && std::string(example) == "climbing") continue;
    ASSERT_EQ(r.events.size(), r_ref.events.size()) << example << "\n" << r.FullReport();
    for (size_t i = 0; i < r.events.size(); ++i) {
      EXPECT_EQ(r.events[i].kind, r_ref.events[i].kind) << example << " event " << i;
      EXPECT_NEAR(r.events[i].t_s, r_ref.events[i].t_s, euler() ? 2e-3 : 1e-6) << example << " event " << i;
    }
  }
}

TEST(IntegratorChoice, Dopri5AndTsit5AreReadAndWrittenAsSimulationIntegrator) {
  for (const auto& [kind, name] : {std::pair{IntegratorKind::kDopri5, "dopri5"}, std::pair{IntegratorKind::kTsit5, "tsit5"}}) {
    Scenario sc = testing::ThesisFinal();
    sc.simulation.integrator = kind;
    const std::string text = ScenarioToToml(sc);
    EXPECT_NE(text.find(std::string("\"") + name + "\""), std::string::npos) << text;
    EXPECT_EQ(ParseScenarioToml(text).simulation.integrator, kind);
    EXPECT_STREQ(ToString(kind), name);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryIntegrator, IntegratorPhysics,
    ::testing::Values(IntegratorCase{"CvodeAdams", IntegratorKind::kCvode, CvodeMethod::kAdams, 1e-3},
                      IntegratorCase{"CvodeBdf", IntegratorKind::kCvode, CvodeMethod::kBdf, 1e-3},
                      IntegratorCase{"Dopri5", IntegratorKind::kDopri5, CvodeMethod::kAdams, 1e-3},
                      IntegratorCase{"Tsit5", IntegratorKind::kTsit5, CvodeMethod::kAdams, 1e-3},
                      IntegratorCase{"Euler", IntegratorKind::kEuler, CvodeMethod::kAdams, 2e-5}),
    CaseName);

}  // namespace
}  // namespace stepsynth
