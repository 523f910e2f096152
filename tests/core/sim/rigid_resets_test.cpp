// core/sim/rigid_resets: a wheel that a landing's plastic impact releases
// (it touches the surface, airborne, with no normal speed) is put on the
// surface exactly, so that its landing guard starts at +slack and a push back
// into the surface is seen. Placed at the located root (1 nm inside) its
// guard started at 0 or below: these three border designs of the agreement
// benchmark (scripts/agreement_benchmark.py, seed 1: designs #96, #157 and
// #178 of the second robot) then drove a wheel through the step and ended as
// a `timeout` with the rear axle inside the block, or with the front wheel
// "landing on the ground" 45 mm below the top.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

/// The second robot (examples/my_robot.toml's body) with a border design.
std::string SecondRobot(const std::string& drive, const std::string& traction, const std::string& slider,
                        double gap_m, const std::string& profile) {
  return "name = \"released wheel\"\n"
         "[robot]\nmass = \"2.5 kg\"\nwheelbase = \"20 cm\"\nwheel_radius = \"4 cm\"\ncog = [\"9 cm\", \"6 cm\"]\n"
         "height = \"12 cm\"\ndrive = \"" + drive + "\"\ntire_friction = 0.9\ntraction = \"" + traction + "\"\n"
         "[slider]\n" + slider + "damping = 1.5\nrail = [\"-10 cm\", \"40 cm\"]\n"
         "[step]\nheight = \"4.5 cm\"\ngap = " + std::to_string(gap_m) + "\n"
         "[profile]\nstart_speed = \"10 cm/s\"\n" + profile + "after = 0.0\n"
         "[simulation]\nsample_rate = 2000\n";
}

struct Case {
  const char* name;
  std::string toml;
  Outcome outcome;
};

/// The deepest a wheel centre came inside the step block, less the radius
/// (StepGeometry::GapToStep: negative inside), over the run's samples.
double DeepestInsideStep(const Scenario& s, const Result& r) {
  const RigidModel model(s);
  double least = 1.0;
  for (const Sample& x : r.trajectory) {
    const double fx = x.x_m + model.wheelbase * std::cos(x.theta_rad);
    const double fz = x.z_m + model.wheelbase * std::sin(x.theta_rad);
    least = std::min({least, model.step.GapToStep(x.x_m, x.z_m), model.step.GapToStep(fx, fz)});
  }
  return least;
}

TEST(RigidResets, AWheelALandingReleasesNeverPassesThroughTheStepLater) {
  const Case cases[] = {
      // All-wheel drive, "slip": the rear lands on the corner, is released,
      // and the front's slip then pushes it back in. Climbs (MuJoCo: climbs).
      {"#96", SecondRobot("all", "slip",
                          "mass = \"1.2961957278800305 kg\"\nstiffness = \"0.1467035239268707 N/mm\"\n"
                          "rest = \"26.036677452599655 cm\"\nheight = \"30.900558293241325 cm\"\n",
                          0.30090625000000004,
                          "accel = \"0.6752941956922366 g\"\naccel_time = \"0.3272440377720321 s\"\n"
                          "brake = \"0.6859135341899125 g\"\nbrake_time = \"0.1731803374946619 s\"\n"),
       Outcome::kClimbed},
      // Rear drive, "slip": the front bounces on the top and comes down again.
      {"#157", SecondRobot("rear", "slip",
                           "mass = \"0.995944693204862 kg\"\nstiffness = \"0.16984065543577362 N/mm\"\n"
                           "rest = \"24.111349284367027 cm\"\nheight = \"24.629364926118708 cm\"\n",
                           0.40078125,
                           "accel = \"0.7024189736478528 g\"\naccel_time = \"0.3213053119516135 s\"\n"
                           "brake = \"0.6303962576563955 g\"\nbrake_time = \"0.212245359858922 s\"\n"),
       Outcome::kFlippedForward},
      // Rear drive, the default drive: the rear bounces off the riser face.
      {"#178", SecondRobot("rear", "rolling",
                           "mass = \"1.3255646368804923 kg\"\nstiffness = \"0.16712471735585846 N/mm\"\n"
                           "rest = \"22.511524167270878 cm\"\nheight = \"27.30921965551499 cm\"\n",
                           0.30390625000000004,
                           "accel = \"0.629782200775453 g\"\naccel_time = \"0.34257448481115094 s\"\n"
                           "brake = \"0.688151076824225 g\"\nbrake_time = \"0.23305160041626272 s\"\n"),
       Outcome::kClimbed},
  };
  for (const Case& c : cases) {
    const Scenario s = ParseScenarioToml(c.toml, c.name);
    const Result r = Simulate(s);
    EXPECT_EQ(r.outcome, c.outcome) << c.name << ": " << r.message;
    EXPECT_GT(DeepestInsideStep(s, r), -1e-6) << c.name << ": a wheel inside the step block";
  }
}

// With robot.traction = "slip" a landing's contact sets are judged with the
// tyres' slip as it was: climbing_triggered.toml's front lifts as the rear
// tyres start to slip, and the slipping drive pushes it straight back down;
// judged rolling, each landing released the front again, a chatter of 1000
// landings in 0.5 s that ended the run as a solver failure (Zeno).
TEST(RigidResets, ALandingsContactSetIsJudgedWithTheTyresSlip) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing_triggered.toml");
  s.robot.traction = Traction::kSlip;
  const Result r = Simulate(s);
  EXPECT_NE(r.outcome, Outcome::kSolverFailure) << r.message;
  EXPECT_LT(r.events.size(), 100u);
}

}  // namespace
}  // namespace stepsynth
