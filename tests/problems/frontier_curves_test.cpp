// Several sweeps as one frontier figure's payload (problems/frontier_curves.hpp):
// a curve per sweep, labelled by its acceleration limit; a mixed question or a
// file that is no sweep is refused, naming the files.
#include "problems/frontier_curves.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "io/units.hpp"
#include "problems/questions.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/problems/sweep_point_answer.hpp"

namespace stepsynth::problems {
namespace {

using nlohmann::json;

Answer Point(double step_m, double slider_m, double accel_g, double brake_g, bool verified, bool confirmed,
             Objective objective = Objective::kSliderHeight) {
  return testing::SweepPointAnswer(step_m, slider_m, accel_g, brake_g, verified, confirmed, objective);
}

json SweepAt(double accel_g, double brake_g, Objective objective = Objective::kSliderHeight) {
  SweepSpec spec;
  spec.from = 0.04, spec.to = 0.05, spec.step = 0.01;
  return SweepToJson({Point(0.04, 0.05, accel_g, brake_g, true, true, objective),
                      Point(0.05, 0.08, accel_g, brake_g, false, false, objective)},
                     spec);
}

TEST(FrontierCurves, EachSweepIsOneCurveLabelledByItsAccelerationLimit) {
  const json p = FrontierCurvesPayload({{"a.json", SweepAt(0.3, 0.3)}, {"b.json", SweepAt(0.5, 0.5)},
                                        {"c.json", SweepAt(0.7, 0.7)}});
  EXPECT_EQ(p["kind"], "sweep");
  EXPECT_EQ(p["objective"], "slider_height");
  ASSERT_EQ(p["curves"].size(), 3u);
  EXPECT_EQ(p["curves"][0]["label"], "0.3 g");
  EXPECT_EQ(p["curves"][1]["label"], "0.5 g");
  EXPECT_EQ(p["curves"][2]["label"], "0.7 g");
  EXPECT_EQ(p["curves"][1]["source"], "b.json");
  ASSERT_EQ(p["curves"][1]["frontier"].size(), 2u);
  EXPECT_DOUBLE_EQ(p["curves"][1]["frontier"][1]["slider_height"].get<double>(), 0.08);
  // What the figure draws open: the second point is neither verified nor confirmed.
  EXPECT_EQ(p["curves"][1]["frontier"][0]["verified"], true);
  EXPECT_EQ(p["curves"][1]["frontier"][0]["mujoco_confirmed"], true);
  EXPECT_EQ(p["curves"][1]["frontier"][1]["verified"], false);
  EXPECT_EQ(p["curves"][1]["frontier"][1]["mujoco_confirmed"], false);
}

TEST(FrontierCurves, DifferentBrakeLimitsAndNoSliderAreInTheLabel) {
  json sweep = SweepAt(0.5, 0.7);
  EXPECT_EQ(FrontierCurveLabel(sweep), "accel 0.5 g, brake 0.7 g");
  sweep["no_slider"] = true;
  EXPECT_EQ(FrontierCurveLabel(sweep), "accel 0.5 g, brake 0.7 g, no slider");
}

TEST(FrontierCurves, ASweepWithNoAnswerIsLabelledByItsName) {
  Answer a;
  a.spec.name = "nothing found";
  a.spec.base.step.height_m = 0.05;
  EXPECT_EQ(FrontierCurveLabel(SweepToJson({a}, SweepSpec{})), "nothing found");
}

TEST(FrontierCurves, TwoCurvesOfOneLabelAreToldApartByTheirFiles) {
  const json p = FrontierCurvesPayload({{"seed1.json", SweepAt(0.5, 0.5)}, {"seed2.json", SweepAt(0.5, 0.5)}});
  EXPECT_EQ(p["curves"][0]["label"], "0.5 g (seed1.json)");
  EXPECT_EQ(p["curves"][1]["label"], "0.5 g (seed2.json)");
}

TEST(FrontierCurves, MixedQuestionsAreRefusedNamingBothFiles) {
  try {
    FrontierCurvesPayload({{"slider.json", SweepAt(0.5, 0.5)},
                           {"accel.json", SweepAt(0.5, 0.5, Objective::kPeakAccel)}});
    FAIL() << "a slider-height sweep and a peak-acceleration sweep were drawn as one figure";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("slider.json is a frontier of slider_height"), std::string::npos) << m;
    EXPECT_NE(m.find("accel.json of peak_accel"), std::string::npos) << m;
  }
}

TEST(FrontierCurves, AFileThatIsNoSweepIsRefusedByName) {
  const json answer = AnswerToJson(Point(0.04, 0.05, 0.5, 0.5, true, true));
  try {
    FrontierCurvesPayload({{"s.json", SweepAt(0.5, 0.5)}, {"answer.json", answer}});
    FAIL() << "an answer was drawn as a sweep";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("answer.json: not a sweep"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::problems
