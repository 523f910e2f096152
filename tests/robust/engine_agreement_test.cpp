#include "robust/engine_agreement.hpp"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

using testing::ClimbingExample;
using testing::Uniform;

std::vector<SampleRecord> Records(const std::vector<bool>& climbed) {
  std::vector<SampleRecord> out;
  for (std::size_t i = 0; i < climbed.size(); ++i) {
    SampleRecord r;
    r.index = static_cast<long>(i);
    r.climbed = climbed[i];
    r.outcome = climbed[i] ? "climbed" : "rear_blocked";
    out.push_back(r);
  }
  return out;
}

class EngineAgreementTest : public ::testing::Test {
 protected:
  Scenario nominal = ClimbingExample();
  SampleSpace space{nominal, UncertaintyModel{.inputs = {Uniform(Target::kStepGap, -0.01, 0.01)}}};
};

TEST_F(EngineAgreementTest, CountsEachSampleInOneCellOfTheTwoByTwoTable) {
  const auto records = Records({true, true, false, false, true});
  // The fake engine climbs on the even samples (it sees the sampled gap, so
  // tell the samples apart by asking in order).
  int call = 0;
  const OutcomeEngine engine = [&](const Scenario&) { return call++ % 2 == 0 ? Outcome::kClimbed : Outcome::kFlippedForward; };
  const EngineAgreement a = CompareWithEngine(space, nominal, 1, records, 5, "fake", engine);
  EXPECT_EQ(a.samples, 5);
  EXPECT_EQ(a.both_climbed, 2);  // samples 0 and 4
  EXPECT_EQ(a.rigid_only, 1);    // sample 1
  EXPECT_EQ(a.engine_only, 1);   // sample 2
  EXPECT_EQ(a.neither, 1);       // sample 3
  EXPECT_EQ(a.agree(), 3);
  EXPECT_DOUBLE_EQ(a.both_probability(), 0.4);
  EXPECT_LE(a.both_wilson95().first, 0.4);
  EXPECT_GE(a.both_wilson95().second, 0.4);
  EXPECT_EQ(a.first_sample, 0);
  EXPECT_EQ(a.last_sample, 4);
  // The two samples whose verdicts differ are listed with both outcomes.
  ASSERT_EQ(a.disagreements.size(), 2u);
  EXPECT_EQ(a.disagreements[0].sample, 1);
  EXPECT_EQ(a.disagreements[0].rigid, "climbed");
  EXPECT_EQ(a.disagreements[0].engine, "flipped_forward");
  EXPECT_EQ(a.disagreements[1].sample, 2);
  EXPECT_EQ(a.disagreements[1].rigid, "rear_blocked");
  EXPECT_EQ(a.disagreements[1].engine, "climbed");
  EXPECT_EQ(ToJson(a).at("disagreements").size(), 2u);
}

TEST_F(EngineAgreementTest, AsksOnlyTheFirstValidSamplesAndCountsAnEngineFailureApart) {
  auto records = Records({true, false, true, true});
  records[0].valid = false;  // no run to compare: skipped, not counted
  int calls = 0;
  const OutcomeEngine engine = [&](const Scenario& s) -> Outcome {
    ++calls;
    EXPECT_EQ(s.simulation.sample_rate_hz, 0.0);  // the engine needs no trajectory
    if (calls == 2) throw std::runtime_error("the engine cannot run this one");
    return Outcome::kClimbed;
  };
  const EngineAgreement a = CompareWithEngine(space, nominal, 1, records, 2, "fake", engine);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(a.first_sample, 1);
  EXPECT_EQ(a.last_sample, 2);
  EXPECT_EQ(a.samples, 1);
  EXPECT_EQ(a.errors, 1);
  EXPECT_EQ(a.engine_only, 1);  // sample 1: rigid failed, the engine climbed
  const nlohmann::json j = ToJson(a);
  EXPECT_EQ(j.at("errors"), 1);
  EXPECT_EQ(j.at("engine"), "fake");
  EXPECT_NE(AgreementText(a).find("could not be run"), std::string::npos);
}

}  // namespace
}  // namespace stepsynth::robust
