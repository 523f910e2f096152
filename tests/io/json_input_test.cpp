// JSON inputs: bounded nesting depth and size, regular files only, one clean
// std::invalid_argument naming the source for everything else.
#include "io/json_input.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string MessageOf(const std::string& text) {
  try {
    (void)ParseJsonInput(text, "p.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(JsonInput, ParsesUpToTheDepthLimit) {
  EXPECT_TRUE(ParseJsonInput(Nested(kMaxJsonDepth), "p.json").is_array());
  EXPECT_EQ(ParseJsonInput(R"({"a": [1, {"b": null}]})", "p.json")["a"][0], 1);
}

TEST(JsonInput, DeeperThanTheLimitIsRefusedBeforeParsing) {
  const std::string message = MessageOf(Nested(kMaxJsonDepth + 1));
  EXPECT_NE(message.find("p.json:1:257"), std::string::npos) << message;
  EXPECT_NE(message.find("deeper than 256"), std::string::npos) << message;
  // The depth that overflowed the stack of `stepsynth report` (issue 14).
  EXPECT_NE(MessageOf(Nested(100000)).find("deeper"), std::string::npos);
  EXPECT_NE(MessageOf(std::string(100000, '{')).find("deeper"), std::string::npos);
}

TEST(JsonInput, BracketsInsideStringsDoNotCount) {
  const std::string brackets = "[\"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"]";
  EXPECT_EQ(ParseJsonInput(brackets, "p.json")[0].get<std::string>().size(), 2001u);
}

TEST(JsonInput, NotJsonNamesTheSource) {
  const std::string message = MessageOf("{\"a\": ");
  EXPECT_NE(message.find("p.json: not JSON"), std::string::npos) << message;
  EXPECT_NE(MessageOf("").find("not JSON"), std::string::npos);
}

class JsonFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stepsynth_json_input_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(JsonFile, ReadsARegularFile) {
  std::ofstream(dir_ / "r.json") << R"({"outcome": "climbed"})";
  EXPECT_EQ(ReadJsonFile(dir_ / "r.json")["outcome"], "climbed");
}

TEST_F(JsonFile, RefusesMissingDirectoriesAndDevices) {
  EXPECT_THROW(ReadJsonFile(dir_ / "missing.json"), std::invalid_argument);
  EXPECT_THROW(ReadJsonFile(dir_), std::invalid_argument);
  try {
    (void)ReadJsonFile("/dev/zero");  // would read until memory runs out
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST_F(JsonFile, DeepFileIsRefusedWithItsName) {
  std::ofstream(dir_ / "deep.json") << Nested(100000);
  try {
    (void)ReadJsonFile(dir_ / "deep.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("deep.json:1:257"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth
