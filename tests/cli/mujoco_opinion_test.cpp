// commands/mujoco_opinion.cpp through the stepsynth binary: MuJoCo's second opinion
// on a rigid `climbed` in `simulate` (text and JSON mujoco_check, --no-mujoco
// skips it), in `optimise` (an answer is verified only when MuJoCo also climbs)
// and in `compare`. The examples are docs/physics-crosscheck.md's: climbing
// climbs in both engines, robust_candidate_0.5g climbs in the rigid model and
// tips backward in MuJoCo.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace {

using stepsynth::testing::CliRun;
using stepsynth::testing::ReadFile;

namespace fs = std::filesystem;

class MujocoOpinionTest : public stepsynth::testing::CliTest {
 protected:
  MujocoOpinionTest() : CliTest("stepsynth_mujoco_opinion") {}

  /// `simulate EXAMPLE --json` plus `extra`; returns the JSON (the text in *text).
  nlohmann::json Simulate(const std::string& example, const std::string& extra, std::string* text) {
    const fs::path json = dir_ / "r.json";
    const CliRun r = Run("simulate '" + Example(example) + "' --rate 0 --json '" + json.string() + "' " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    *text = r.out;
    return nlohmann::json::parse(ReadFile(json));
  }
};

TEST_F(MujocoOpinionTest, SimulateConfirmsTheClimbingExample) {
  std::string text;
  const nlohmann::json j = Simulate("climbing.toml", "", &text);
  ASSERT_EQ(j["outcome"], "climbed");
  ASSERT_TRUE(j["mujoco_check"].is_object()) << j["mujoco_check"];
  EXPECT_EQ(j["mujoco_check"]["outcome"], "climbed");
  EXPECT_EQ(j["mujoco_check"]["confirmed"], true);
  EXPECT_TRUE(j["mujoco_check"]["margins"]["climb_margin"].is_number());
  EXPECT_NE(text.find("second opinion MuJoCo"), std::string::npos) << text;
  EXPECT_NE(text.find("-> confirmed"), std::string::npos) << text;
}

TEST_F(MujocoOpinionTest, SimulateFlagsADocumentedDifferenceAsNotConfirmed) {
  std::string text;
  const nlohmann::json j = Simulate("robust_candidate_0.5g.toml", "", &text);
  ASSERT_EQ(j["outcome"], "climbed");
  EXPECT_EQ(j["mujoco_check"]["outcome"], "flipped_backward");
  EXPECT_EQ(j["mujoco_check"]["confirmed"], false);
  EXPECT_NE(text.find("flipped_backward"), std::string::npos) << text;
  EXPECT_NE(text.find("NOT confirmed"), std::string::npos) << text;
}

TEST_F(MujocoOpinionTest, NoMujocoSkipsItAndARunThatDoesNotClimbIsNotSent) {
  std::string text;
  const nlohmann::json skipped = Simulate("climbing.toml", "--no-mujoco", &text);
  EXPECT_EQ(skipped["outcome"], "climbed");
  EXPECT_TRUE(skipped["mujoco_check"].is_null());
  EXPECT_NE(text.find("not asked (--no-mujoco)"), std::string::npos) << text;
  const nlohmann::json blocked = Simulate("thesis_final.toml", "", &text);
  EXPECT_EQ(blocked["outcome"], "flipped_forward");  // tripped over its wedged front wheel (issue 26)
  EXPECT_TRUE(blocked["mujoco_check"].is_null());
  EXPECT_EQ(text.find("second opinion"), std::string::npos) << text;
}

TEST_F(MujocoOpinionTest, AnOptimiseAnswerIsVerifiedOnlyWithMujocosConfirmation) {
  // The slider height around the climbing example's, everything else fixed.
  const fs::path problem = dir_ / "tiny.toml";
  std::ofstream(problem) << "name = \"tiny\"\nbase = \"" << Example("climbing.toml")
                         << "\"\n[requirements]\nsuccess_probability = 0\naccel_limit = \"0.7 g\"\nbrake_limit = \"0.7 g\"\n"
                            "[variables]\n\"slider.height\" = [\"9.7 in\", \"9.8 in\", \"9.743 in\"]\n"
                            "[solver]\nstrategy = \"backend\"\nalgorithm = \"LN_COBYLA\"\nmax_evaluations = 6\n";
  const fs::path json = dir_ / "a.json";
  const CliRun r = Run("optimise shortest-slider '" + problem.string() + "' --quiet --json '" + json.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(ReadFile(json));
  ASSERT_EQ(a["verification"]["outcome"], "climbed") << r.out;
  EXPECT_EQ(a["mujoco_check"]["outcome"], "climbed") << r.out;
  EXPECT_EQ(a["verified"], true) << r.out;
  EXPECT_NE(r.out.find("confirmed by MuJoCo"), std::string::npos) << r.out;

  const CliRun off = Run("optimise shortest-slider '" + problem.string() + "' --quiet --no-mujoco --json '" + json.string() + "'");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const nlohmann::json b = nlohmann::json::parse(ReadFile(json));
  EXPECT_TRUE(b["mujoco_check"].is_null());
  EXPECT_EQ(b["problem"]["solver"]["confirm_with_mujoco"], false);
  EXPECT_NE(off.out.find("not asked"), std::string::npos) << off.out;
}

TEST_F(MujocoOpinionTest, CompareShowsMujocosOutcomeOfEachClimb) {
  const fs::path designs = dir_ / "designs.toml";
  std::ofstream(designs) << "[[design]]\nname = \"climbing\"\nscenario = \"" << Example("climbing.toml")
                         << "\"\n[[design]]\nname = \"robust\"\nscenario = \"" << Example("robust_candidate_0.5g.toml")
                         << "\"\n[[design]]\nname = \"thesis\"\nscenario = \"" << Example("thesis_final.toml") << "\"\n";
  const fs::path json = dir_ / "c.json";
  const CliRun r = Run("compare '" + designs.string() + "' --json '" + json.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(ReadFile(json));
  ASSERT_EQ(c["designs"].size(), 3u);
  EXPECT_EQ(c["designs"][0]["mujoco_check"]["outcome"], "climbed");
  EXPECT_EQ(c["designs"][1]["mujoco_check"]["confirmed"], false);
  EXPECT_TRUE(c["designs"][2]["mujoco_check"].is_null());
  EXPECT_NE(r.out.find("MuJoCo"), std::string::npos) << r.out;
}

}  // namespace
