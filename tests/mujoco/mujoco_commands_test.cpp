// cli/export_mjcf_command.cpp and cli/crosscheck_command.cpp through the
// stepsynth binary: a bad scenario is exit 2 with one line naming the key and
// nothing written; an exported model loads in MuJoCo; crosscheck exits 0
// whatever the verdicts and writes both verdicts as JSON.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

#include "mujoco/mujoco_model.hpp"

namespace {

using stepsynth::testing::CliRun;
using stepsynth::testing::ReadFile;

namespace fs = std::filesystem;

class MujocoCommandsTest : public stepsynth::testing::CliTest {
 protected:
  MujocoCommandsTest() : CliTest("stepsynth_mujoco_cli") {}
};

TEST_F(MujocoCommandsTest, ExportOfABadScenarioIsAClearErrorAndWritesNothing) {
  std::string text = ReadFile(Example("thesis_final.toml"));
  text.replace(text.find("mass = \"1.69 lb\""), 16, "mass = -1");
  std::ofstream(dir_ / "bad.toml") << text;
  const CliRun r = Run("export-mjcf '" + (dir_ / "bad.toml").string() + "' -o '" + (dir_ / "m.xml").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("stepsynth: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("slider.mass"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.xml"));
  EXPECT_EQ(Run("export-mjcf '" + (dir_ / "missing.toml").string() + "' -o '" + (dir_ / "m.xml").string() + "'")
                .exit_code,
            2);
}

TEST_F(MujocoCommandsTest, ExportedModelLoadsWithoutMujocoErrors) {
  const fs::path xml = dir_ / "out" / "climbing.xml";
  const CliRun r = Run("export-mjcf '" + Example("climbing.toml") + "' -o '" + xml.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const stepsynth::mujoco::MujocoModel mj = stepsynth::mujoco::MujocoModel::FromXml(ReadFile(xml));
  mj.ResetToKey("initial");
  EXPECT_EQ(mj.WarningCount(), 0);
  EXPECT_EQ(mj.model()->nu, 2);  // all-wheel drive: two velocity actuators
}

TEST_F(MujocoCommandsTest, CrosscheckExitsZeroAndWritesBothVerdicts) {
  const fs::path json = dir_ / "c.json", xml = dir_ / "c.xml";
  const CliRun r = Run("crosscheck '" + Example("thesis_final.toml") + "' --duration 1.2 --json '" + json.string() +
                       "' --mjcf '" + xml.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stepsynth (rigid)"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["kind"], "crosscheck");
  EXPECT_TRUE(j["rigid"].contains("outcome"));
  EXPECT_TRUE(j["mujoco"]["events"].contains("front_liftoff"));
  EXPECT_TRUE(fs::exists(xml));
  EXPECT_EQ(Run("crosscheck '" + Example("thesis_final.toml") + "' --duration -1").exit_code, 2);
  EXPECT_EQ(j["mujoco"]["options"]["tyre_stiffness"], 1e5);  // the default, echoed
}

TEST_F(MujocoCommandsTest, CrosscheckRunsMujocoWithTheGivenOptionsAndRefusesUnknownOnes) {
  const CliRun r = Run("crosscheck '" + Example("thesis_final.toml") +
                       "' --duration 0.3 --mujoco-option tyre_stiffness=4e5 --mujoco-option wheel_mass_fraction=0.001 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mujoco"]["options"]["tyre_stiffness"], 4e5);
  EXPECT_EQ(j["mujoco"]["options"]["wheel_mass_fraction"], 0.001);
  EXPECT_EQ(j["mujoco"]["tyres"]["front"]["stiffness"], 4e5);  // the model that ran has it
  const CliRun bad = Run("crosscheck '" + Example("thesis_final.toml") + "' --mujoco-option tyre_softness=1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--mujoco-option: unknown mujoco option 'tyre_softness'"), std::string::npos) << bad.err;
}

}  // namespace
