// Validate() on hand-built scenarios: the same checks the file loader applies,
// with messages naming the file key and the allowed range.
#include "core/scenario/scenario.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

std::string ErrorOf(const std::function<void(Scenario&)>& change) {
  Scenario s;
  change(s);
  try {
    Validate(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "expected \"" << (needle) << "\" in: " << (haystack)

TEST(Scenario, DefaultIsValid) { EXPECT_NO_THROW(Validate(Scenario{})); }

TEST(Scenario, DefaultInertiaIsAUniformBox) {
  Robot r;
  r.mass_kg = 2.0;
  r.wheelbase_m = 0.3;
  r.body_height_m = 0.4;
  EXPECT_DOUBLE_EQ(r.InertiaAboutCog(), 2.0 * (0.09 + 0.16) / 12.0);
  r.inertia_kgm2 = 0.01;
  EXPECT_DOUBLE_EQ(r.InertiaAboutCog(), 0.01);
}

TEST(Scenario, MessagesNameTheKeyTheValueAndTheRange) {
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.slider.mass_kg = -1; }), "slider.mass = -1 kg: must be > 0");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.mass_kg = 0; }), "robot.mass = 0 kg: must be > 0");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.wheelbase_m = -0.1; }), "robot.wheelbase");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.wheel_radius_m = 0; }), "robot.wheel_radius");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.stiffness_npm = -1; }),
                  "slider.stiffness = -1 N/m: must be >= 0");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.damping_nspm = -1; }), "slider.damping");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.rail_friction = -0.1; }),
                  "slider.rail_friction");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.tire_friction = 0; }), "robot.tire_friction");
}

TEST(Scenario, EveryNumberMustBeFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { s.robot.cog_y_m = nan; }), "robot.cog[1]");
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { s.slider.height_m = nan; }), "slider.height");
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { s.start_speed_mps = nan; }), "profile.start_speed");
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { s.initial.theta_dot_radps = INFINITY; }),
                  "initial.theta_dot");
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { s.simulation.settle_time_s = nan; }), "finite");
}

TEST(Scenario, RailAndRest) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.rail_min_m = s.slider.rail_max_m; }),
                  "slider.rail");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.rest_m = 1.0; }), "slider.rest");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.initial.delta_m = 0.5; }), "initial.delta");
  // The stops themselves are allowed.
  Scenario at_stop;
  at_stop.initial.delta_m = at_stop.slider.DeltaAtRearStop();
  EXPECT_NO_THROW(Validate(at_stop));
}

TEST(Scenario, StepHeightLimits) {
  Scenario flat;
  flat.step.height_m = 0.0;
  EXPECT_NO_THROW(Validate(flat));
  Scenario at_radius;
  at_radius.step.height_m = at_radius.robot.wheel_radius_m;
  EXPECT_NO_THROW(Validate(at_radius));
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.step.height_m = 0.5 * s.robot.wheel_radius_m; }),
                  "rigid model does not cover");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.step.height_m = s.robot.wheelbase_m; }),
                  "must be < robot.wheelbase");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.step.height_m = -0.01; }), "step.height");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.step.gap_m = -0.01; }), "step.gap");
}

TEST(Scenario, SimulationOptions) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.rtol = 1; }), "simulation.rtol");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.atol = 0; }), "simulation.atol");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.dt_s = 0; }), "simulation.dt");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.dt_s = 10; }),
                  "must be <= simulation.duration");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.duration_s = 0; }),
                  "simulation.duration");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.tip_limit_rad = 2.0; }),
                  "(0, pi/2]");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.nose_limit_rad = 0; }),
                  "simulation.nose_limit");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.sample_rate_hz = -1; }),
                  "simulation.sample_rate");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.stop_restitution = -0.1; }), "[0, 1]");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.corner_restitution = 1.2; }),
                  "simulation.corner_restitution = 1.2: must be in [0, 1] (0 plastic, 1 elastic)");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.corner_restitution = -0.1; }),
                  "simulation.corner_restitution");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.simulation.corner_landing = CornerLandingLaw::kCompliant;
                    s.robot.traction = Traction::kSlip;
                  }),
                  "simulation.corner_landing = \"compliant\": not modelled with robot.traction = \"slip\"");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.simulation.corner_landing = CornerLandingLaw::kCompliant;
                    s.drivetrain.rotor_inertia_kgm2 = 1e-6;
                  }),
                  "simulation.corner_landing = \"compliant\": not modelled with spinning wheels or rotors");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.simulation.corner_landing = CornerLandingLaw::kCompliant;
                    s.simulation.model = ModelFamily::kThesis;
                  }),
                  "simulation.corner_landing = \"compliant\": supported by simulation.model = \"rigid\" only");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.max_events = 0; }),
                  "simulation.max_events");
  Scenario right_angle;
  right_angle.simulation.tip_limit_rad = std::acos(-1.0) / 2;
  EXPECT_NO_THROW(Validate(right_angle));
}

TEST(Scenario, AnInclinedRailNeedsTheRigidModelAndAFiniteAngle) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.simulation.model = ModelFamily::kThesis;
                    s.slider.inclination_rad = 0.1;
                  }),
                  "slider.inclination = 0.1 rad: must be 0 with simulation.model = \"thesis\"");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.inclination_rad = std::nan(""); }),
                  "slider.inclination = nan rad: must be a finite number; must be in (-90, 90) deg");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.inclination_rad = -std::acos(-1.0) / 2; }),
                  "slider.inclination = -1.5708 rad: must be in (-90, 90) deg");
  Scenario inclined;
  inclined.slider.inclination_rad = -1.5;
  EXPECT_NO_THROW(Validate(inclined));
}

// Physical lower bounds, each with its bound in the message: masses (a
// denormal passes "> 0" and makes the mass ratio infinite) and the thesis's
// given inertias (the parallel-axis minimum about each axle).
TEST(Scenario, PhysicalLowerBoundsAreCheckedWithTheBoundInTheMessage) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.mass_kg = 5e-324; }), "robot.mass = 4.94066e-324 kg: below the physical lower bound 1e-06 kg");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.mass_kg = 5e-324, s.slider.mass_kg = 5e-324; }), "1e-06 kg");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.mass_kg = 1e-300; }), "slider.mass");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.simulation.model = ModelFamily::kThesis;
                    s.thesis.inertia = ThesisInertia::kGiven;
                    s.thesis.inertia_rear_kgm2 = 1e-300;
                    s.thesis.inertia_front_kgm2 = 1.0;
                  }),
                  "thesis.inertia_rear = 1e-300 kg m^2: below the parallel-axis minimum");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) {
                    s.thesis.inertia = ThesisInertia::kGiven;
                    s.thesis.inertia_rear_kgm2 = 1.0;
                    s.thesis.inertia_front_kgm2 = 1e-300;
                  }),
                  "thesis.inertia_front");
  Scenario heavy_enough;
  heavy_enough.thesis.inertia = ThesisInertia::kGiven;
  heavy_enough.thesis.inertia_rear_kgm2 = heavy_enough.thesis.inertia_front_kgm2 = 0.1;
  EXPECT_NO_THROW(Validate(heavy_enough));
}

TEST(Scenario, EnumNamesAreTheFileSpellings) {
  EXPECT_STREQ(ToString(DriveLayout::kAll), "all");
  EXPECT_STREQ(ToString(ModelFamily::kThesis), "thesis");
  EXPECT_STREQ(ToString(IntegratorKind::kEuler), "euler");
  EXPECT_STREQ(ToString(CvodeMethod::kBdf), "bdf");
  EXPECT_STREQ(ToString(ImpactModel::kComplementarity), "complementarity");
  EXPECT_STREQ(ToString(TractionTorque::kExact), "exact");
}

}  // namespace
}  // namespace stepsynth
