// mujoco/mjcf_option_set.hpp: the MuJoCo model's numerical features set by
// name, each checked as MjcfOptions::IsValid checks it, and echoed whole.
#include "mujoco/mjcf_option_set.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace {

using stepsynth::mujoco::MjcfOptions;
using stepsynth::mujoco::MjcfOptionsToJson;
using stepsynth::mujoco::SetMjcfOption;

std::string ErrorOf(const std::string& assignment) {
  MjcfOptions o;
  try {
    SetMjcfOption(o, assignment);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MjcfOptionSet, EachNameSetsItsField) {
  MjcfOptions o;
  SetMjcfOption(o, "tyre_stiffness=2e6");
  SetMjcfOption(o, "tyre_damping_ratio=0.5");
  SetMjcfOption(o, "drive_time_constant=0.02");
  SetMjcfOption(o, "wheel_mass_fraction=0.0001");
  SetMjcfOption(o, "noslip_iterations=0");
  SetMjcfOption(o, "timestep", 5e-5);
  EXPECT_EQ(o.tyre_stiffness_npm, 2e6);
  EXPECT_EQ(o.tyre_damping_ratio, 0.5);
  EXPECT_EQ(o.drive_time_constant_s, 0.02);
  EXPECT_EQ(o.wheel_mass_fraction, 1e-4);
  EXPECT_EQ(o.noslip_iterations, 0);
  EXPECT_EQ(o.timestep_s, 5e-5);
  const MjcfOptions defaults;
  EXPECT_EQ(o.impratio, defaults.impratio);  // untouched
  EXPECT_EQ(o.contact_impedance, defaults.contact_impedance);
}

TEST(MjcfOptionSet, TheEchoHoldsEveryOptionByName) {
  MjcfOptions o;
  SetMjcfOption(o, "impratio=0.1");
  const nlohmann::json j = MjcfOptionsToJson(o);
  EXPECT_EQ(j.size(), stepsynth::mujoco::MjcfOptionNames().size());
  EXPECT_EQ(j["impratio"], 0.1);
  EXPECT_EQ(j["tyre_stiffness"], MjcfOptions{}.tyre_stiffness_npm);
  EXPECT_EQ(j["noslip_iterations"], MjcfOptions{}.noslip_iterations);
}

TEST(MjcfOptionSet, BadInputIsAnErrorNamingTheOptionAndLeavesTheOptionsAsTheyWere) {
  EXPECT_NE(ErrorOf("tyre_softness=1").find("unknown mujoco option 'tyre_softness' (known: tyre_stiffness,"), std::string::npos);
  EXPECT_NE(ErrorOf("tyre_stiffness").find("expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(ErrorOf("tyre_stiffness=stiff").find("tyre_stiffness = 'stiff': not a finite plain number"), std::string::npos);
  EXPECT_NE(ErrorOf("tyre_stiffness=1e5 N/m").find("not a finite plain number"), std::string::npos);
  EXPECT_NE(ErrorOf("tyre_stiffness=nan").find("not a finite plain number"), std::string::npos);
  EXPECT_NE(ErrorOf("tyre_stiffness=-1").find("tyre_stiffness = -1 N/m: must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf("wheel_mass_fraction=0.3").find("wheel_mass_fraction = 0.3: must be in (0, 0.25)"), std::string::npos);
  EXPECT_NE(ErrorOf("noslip_iterations=2.5").find("noslip_iterations = 2.5: must be a whole number"), std::string::npos);
  EXPECT_NE(ErrorOf("noslip_iterations=5000").find("must be in [0, 1000]"), std::string::npos);
  MjcfOptions o;
  SetMjcfOption(o, "tyre_stiffness=3e5");
  EXPECT_THROW(SetMjcfOption(o, "tyre_damping_ratio=-1"), std::invalid_argument);
  EXPECT_EQ(o.tyre_stiffness_npm, 3e5);
  EXPECT_EQ(o.tyre_damping_ratio, MjcfOptions{}.tyre_damping_ratio);
}

}  // namespace
