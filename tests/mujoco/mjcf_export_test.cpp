// mujoco/mjcf_export: the exported model loads cleanly, carries the robot's
// mass properties, gives the tyres the chosen stiffness, and reproduces the
// thesis's Table 3.1 drop test (free slider m b_x^2, locked slider m L_b^2).
#include "mujoco/mjcf_export.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "mujoco/mujoco_model.hpp"

namespace stepsynth::mujoco {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Scenario ThesisFinal() { return LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml"); }

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The scenario name is the one string of the scenario in the model: escaped,
// a name with quotes, markup or an include writes well-formed XML that MuJoCo
// loads, and includes nothing.
TEST(MjcfExport, AnyScenarioNameWritesWellFormedXml) {
  for (const std::string name : {std::string("a \"quoted\" name"), std::string("x\"><include file=\"/etc/passwd\"/><x y=\""),
                                 std::string("<!-- & ' > \t\n\x01\xff"), std::string("\0", 1)}) {
    Scenario s = ThesisFinal();
    s.name = name;
    const MjcfExport out = ExportMjcf(s);  // compiles the model through MuJoCo
    EXPECT_EQ(out.xml.find("<include"), std::string::npos) << name;
    EXPECT_NO_THROW(MujocoModel::FromXml(out.xml)) << name;
  }
}

// The step's top holds the whole run: a long run gets a longer step.
TEST(MjcfExport, TheStepIsLongEnoughForTheRun) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  const std::string six = ExportMjcf(s).xml;
  s.simulation.duration_s = 40.0;
  const std::string forty = ExportMjcf(s).xml;
  auto half_length = [](const std::string& xml) {
    const std::size_t at = xml.find("size=\"", xml.find("name=\"step\""));
    return std::stod(xml.substr(at + 6));
  };
  EXPECT_DOUBLE_EQ(half_length(six), 25.0);  // the 50 m default holds a 6 s run
  EXPECT_GT(2.0 * half_length(forty), 40.0 * 4.4);  // |v0| + the integral of |a|, over 40 s
}

TEST(MjcfExport, ThesisFinalLoadsWithoutMujocoErrorsOrWarnings) {
  const MjcfExport out = ExportMjcf(ThesisFinal());
  const MujocoModel mj = MujocoModel::FromXml(out.xml);
  mj.ResetToKey(names::kInitialKey);
  for (int i = 0; i < 100; ++i) mj_step(mj.model(), mj.data());
  EXPECT_EQ(mj.WarningCount(), 0) << mj.WarningSummary();
  EXPECT_NE(out.xml.find("noslip_iterations=\"20\""), std::string::npos);
  EXPECT_NE(out.xml.find("cone=\"elliptic\""), std::string::npos);
  EXPECT_NE(out.xml.find("integrator=\"implicit\""), std::string::npos);
}

TEST(MjcfExport, BaseAndWheelsKeepTheRobotsMassCogAndInertia) {
  const Scenario s = ThesisFinal();
  const MujocoModel mj = MujocoModel::FromXml(ExportMjcf(s).xml);
  mj.ResetToKey(names::kInitialKey);
  const mjModel* m = mj.model();
  const mjData* d = mj.data();
  const int base = mj.Id(mjOBJ_BODY, names::kBase);
  const int slider = mj.Id(mjOBJ_BODY, "slider");
  EXPECT_NEAR(m->body_subtreemass[base], s.robot.mass_kg + s.slider.mass_kg, 1e-12);
  // Robot without the slider: sum over base and wheels of mass and mass * position.
  double mass = 0.0, mx = 0.0, mz = 0.0;
  for (const char* b : {names::kBase, "rear_wheel", "front_wheel"}) {
    const int id = mj.Id(mjOBJ_BODY, b);
    mass += m->body_mass[id];
    mx += m->body_mass[id] * d->xipos[3 * id];
    mz += m->body_mass[id] * (d->xipos[3 * id + 2] - s.robot.wheel_radius_m);
  }
  EXPECT_NEAR(mass, s.robot.mass_kg, 1e-12);
  EXPECT_NEAR(mx / mass, s.robot.cog_x_m, 1e-12);
  EXPECT_NEAR(mz / mass, s.robot.cog_y_m, 1e-12);
  EXPECT_NEAR(d->xipos[3 * slider], s.slider.rest_m, 1e-12);
  EXPECT_NEAR(d->xipos[3 * slider + 2] - s.robot.wheel_radius_m, s.slider.height_m, 1e-12);
}

TEST(MjcfExport, TheDrivetrainsWheelsRotorAndTorqueLimitAreInTheModel) {
  // docs/physics-crosscheck.md, "Drivetrain": the wheels' mass and spin
  // inertia, the rotor as the driven hinge's armature G^2 I_rotor, the motor's
  // torque envelope as the actuator's force range.
  Scenario s = ThesisFinal();
  s.drivetrain.wheel_mass_kg = 0.08;
  s.drivetrain.gear_ratio = 10.0;
  s.drivetrain.rotor_inertia_kgm2 = 4e-6;
  s.drivetrain.stall_torque_nm = 0.1;
  s.drivetrain.free_speed_radps = 1675.0;
  const MujocoModel mj = MujocoModel::FromXml(ExportMjcf(s).xml);
  const mjModel* m = mj.model();
  const double r = s.robot.wheel_radius_m;
  for (const char* wheel : {"rear_wheel", "front_wheel"}) {
    const int id = mj.Id(mjOBJ_BODY, wheel);
    EXPECT_NEAR(m->body_mass[id], 0.08, 1e-12) << wheel;
    EXPECT_NEAR(m->body_inertia[3 * id + 1], 0.5 * 0.08 * r * r, 1e-12) << wheel;  // about the spin axis y
  }
  EXPECT_NEAR(m->dof_armature[m->jnt_dofadr[mj.Id(mjOBJ_JOINT, names::kJointRearSpin)]], 100.0 * 4e-6, 1e-15);
  EXPECT_EQ(m->dof_armature[m->jnt_dofadr[mj.Id(mjOBJ_JOINT, names::kJointFrontSpin)]], 0.0);  // undriven
  const int act = mj.Id(mjOBJ_ACTUATOR, names::kRearDrive);
  EXPECT_EQ(m->actuator_forcelimited[act], 1);
  EXPECT_NEAR(m->actuator_forcerange[2 * act + 1], 1.0, 1e-12);
  EXPECT_NEAR(m->actuator_forcerange[2 * act], -1.0, 1e-12);
  // The robot's mass and COG are kept with the heavier wheels.
  double mass = 0.0;
  for (const char* b : {names::kBase, "rear_wheel", "front_wheel"}) mass += m->body_mass[mj.Id(mjOBJ_BODY, b)];
  EXPECT_NEAR(mass, s.robot.mass_kg, 1e-12);
  // Without a drivetrain the model is the one of before: no armature, no force range.
  const std::string ideal = ExportMjcf(ThesisFinal()).xml;
  EXPECT_EQ(ideal.find("armature"), std::string::npos);
  EXPECT_EQ(ideal.find("forcerange"), std::string::npos);
}

TEST(MjcfExport, TyresSinkByTheirLoadOverTheChosenStiffness) {
  Scenario s = ThesisFinal();
  s.start_speed_mps = 0.0;
  s.profile = AccelerationProfile();
  MjcfOptions o;
  o.tyre_stiffness_npm = 2e4;  // softer than the default, so the sinkage is well resolved
  const MjcfExport out = ExportMjcf(s, o);
  const MujocoModel mj = MujocoModel::FromXml(out.xml);
  mj.ResetToKey(names::kInitialKey);
  for (int i = 0; i < 3000; ++i) mj_step(mj.model(), mj.data());  // 0.3 s: settled
  const mjData* d = mj.data();
  double total = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    mjtNum f[6];
    mj_contactForce(mj.model(), d, i, f);
    total += f[0];
    // Each tyre's normal force is its stiffness times its sinkage.
    EXPECT_NEAR(f[0], o.tyre_stiffness_npm * -d->contact[i].dist, 0.03 * f[0]) << "contact " << i;
  }
  EXPECT_NEAR(total, (s.robot.mass_kg + s.slider.mass_kg) * kGravity, 0.01 * total);
}

TEST(MjcfExport, BadScenarioIsAClearError) {
  Scenario s = ThesisFinal();
  s.slider.mass_kg = -1.0;
  EXPECT_NE(MessageOf([&] { ExportMjcf(s); }).find("slider.mass"), std::string::npos);
  MjcfOptions o;
  o.tyre_stiffness_npm = 0.0;
  const std::string message = MessageOf([&] { ExportMjcf(ThesisFinal(), o); });
  EXPECT_NE(message.find("tyre_stiffness"), std::string::npos) << message;
  EXPECT_THROW(ExportMjcf(s), std::invalid_argument);
}

TEST(MujocoModel, RejectedMjcfIsAnErrorMessageNotACrash) {
  const std::string message =
      MessageOf([] { MujocoModel::FromXml("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>"); });
  EXPECT_NE(message.find("MuJoCo rejected the model"), std::string::npos) << message;
  EXPECT_NE(MessageOf([] { MujocoModel::FromXml("not xml at all"); }).find("MuJoCo rejected"), std::string::npos);
}

/// Thesis Table 3.1: a 2 kg slider at (b_x, b_y) with L_b = |(b_x, b_y)| on a
/// massless body held about the rear axle and released from rest.
struct DropCase {
  double b_x, l_b, free_inertia, locked_inertia;
};
class MujocoDropTest : public ::testing::TestWithParam<DropCase> {};

TEST_P(MujocoDropTest, EffectiveInertiaMatchesTable31) {
  const DropCase c = GetParam();
  for (bool locked : {false, true}) {
    Scenario s = ThesisFinal();
    s.robot.mass_kg = 2.5e-4;        // nearly massless (slider / robot = 8000, inside the schema's 1e4 window); MuJoCo needs some mass and inertia
    s.robot.inertia_kgm2 = 1e-7;     // negligible beside m b_x^2 >= 0.02 kg m^2, and room for the wheels' share
    s.slider.mass_kg = 2.0;
    s.slider.rest_m = c.b_x;
    s.slider.height_m = std::sqrt(c.l_b * c.l_b - c.b_x * c.b_x);
    s.slider.rail_min_m = c.b_x - 1.0;
    s.slider.rail_max_m = c.b_x + 1.0;
    s.slider.rail_friction = 0.0;
    s.slider.inertia_kgm2 = 0.0;
    s.slider.locked = locked;
    MjcfOptions o;
    o.pin_rear_axle = true;
    const MujocoModel mj = MujocoModel::FromXml(ExportMjcf(s, o).xml);
    mj.ResetToKey(names::kInitialKey);
    const int pitch = mj.model()->jnt_dofadr[mj.Id(mjOBJ_JOINT, names::kJointPitch)];
    const double inertia = s.slider.mass_kg * kGravity * c.b_x / -mj.data()->qacc[pitch];
    const double expected = locked ? c.locked_inertia : c.free_inertia;
    EXPECT_NEAR(inertia, expected, 0.01 * expected) << (locked ? "locked" : "free") << " b_x = " << c.b_x;
  }
}
// The same drop on an inclined rail (docs/model.md section 11): MuJoCo's
// slide joint along (cos phi, 0, sin phi) gives the rigid model's closed form,
// a free slider resisting with m (s . e)^2 against gravity's part across the
// rail m g cos(phi) at the arm s . e, and sliding off at
// delta'' = g sin(phi) - (s across e) theta''; a locked one m L_B^2.
TEST_P(MujocoDropTest, OnAnInclinedRailTheSlideJointFollowsTheRail) {
  const DropCase c = GetParam();
  const double b_y = std::sqrt(c.l_b * c.l_b - c.b_x * c.b_x);
  for (double phi : {-20.0 * kDeg, 10.0 * kDeg, 35.0 * kDeg}) {
    for (bool locked : {false, true}) {
      Scenario s = ThesisFinal();
      s.robot.mass_kg = 2.5e-4;
      s.robot.inertia_kgm2 = 1e-7;
      s.slider.mass_kg = 2.0;
      s.slider.rest_m = c.b_x;
      s.slider.height_m = b_y;
      s.slider.rail_min_m = c.b_x - 1.0;
      s.slider.rail_max_m = c.b_x + 1.0;
      s.slider.rail_friction = 0.0;
      s.slider.inertia_kgm2 = 0.0;
      s.slider.locked = locked;
      s.slider.inclination_rad = phi;
      MjcfOptions o;
      o.pin_rear_axle = true;
      const MujocoModel mj = MujocoModel::FromXml(ExportMjcf(s, o).xml);
      mj.ResetToKey(names::kInitialKey);
      const int pitch = mj.model()->jnt_dofadr[mj.Id(mjOBJ_JOINT, names::kJointPitch)];
      const double theta_dd = mj.data()->qacc[pitch];
      if (locked) {
        EXPECT_NEAR(s.slider.mass_kg * kGravity * c.b_x / -theta_dd, c.locked_inertia, 0.01 * c.locked_inertia);
        continue;
      }
      const double along = c.b_x * std::cos(phi) + b_y * std::sin(phi);
      const double across = b_y * std::cos(phi) - c.b_x * std::sin(phi);
      const double inertia = s.slider.mass_kg * kGravity * std::cos(phi) * along / -theta_dd;
      EXPECT_NEAR(inertia, s.slider.mass_kg * along * along, 0.01 * s.slider.mass_kg * along * along)
          << "phi " << phi / kDeg << " b_x = " << c.b_x;
      const int slide = mj.model()->jnt_dofadr[mj.Id(mjOBJ_JOINT, names::kJointSlider)];
      const double delta_dd = -mj.data()->qacc[slide];  // qpos = -delta
      const double expected = kGravity * std::sin(phi) - across * theta_dd;
      EXPECT_NEAR(delta_dd, expected, 0.01 * std::abs(expected) + 1e-3) << "phi " << phi / kDeg;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Table31, MujocoDropTest,
                         ::testing::Values(DropCase{0.1, 2.00, 0.02, 8.06}, DropCase{0.38, 2.04, 0.289, 8.35},
                                           DropCase{0.999, 2.24, 1.99, 10.0}),
                         [](const ::testing::TestParamInfo<DropCase>& info) {
                           return "b_x_" + std::to_string(static_cast<int>(info.param.b_x * 1000)) + "mm";
                         });

}  // namespace
}  // namespace stepsynth::mujoco
