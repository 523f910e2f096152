// problems/confirmation: the second opinion on a rigid climb. An engine that
// throws is an unconfirmed opinion, never an exception or a confirmation; the
// reasons have stable JSON names; the JSON carries the outcome and margins.
#include "problems/confirmation.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems {
namespace {

TEST(SecondOpinion, IsConfirmedExactlyWhenTheEngineSaysClimbed) {
  SecondOpinion o;
  EXPECT_FALSE(o.confirmed()) << "a default opinion is a failure, not a confirmation";
  o.outcome = Outcome::kClimbed;
  EXPECT_TRUE(o.confirmed());
  for (Outcome other : {Outcome::kFlippedForward, Outcome::kFlippedBackward, Outcome::kTimeout, Outcome::kRearBlocked}) {
    o.outcome = other;
    EXPECT_FALSE(o.confirmed()) << ToString(other);
  }
}

TEST(SecondOpinion, AnEngineThatThrowsIsAnUnconfirmedFailureWithItsMessage) {
  const ConfirmPolicy policy{.required = true,
                             .engine = [](const Scenario&) -> SecondOpinion { throw std::runtime_error("no tyres"); }};
  const SecondOpinion o = AskSecondOpinion(policy, testing::Climber());
  EXPECT_EQ(o.outcome, Outcome::kSolverFailure);
  EXPECT_FALSE(o.confirmed());
  EXPECT_NE(o.message.find("no tyres"), std::string::npos) << o.message;
  EXPECT_THROW(AskSecondOpinion(ConfirmPolicy{}, testing::Climber()), std::logic_error);
}

TEST(SecondOpinion, TheEngineSeesTheScenarioItIsAskedAbout) {
  double seen_height = 0.0;
  const ConfirmPolicy policy{.required = true, .engine = [&](const Scenario& s) {
                               seen_height = s.slider.height_m;
                               SecondOpinion o;
                               o.outcome = Outcome::kClimbed;
                               return o;
                             }};
  Scenario sc = testing::Climber();
  sc.slider.height_m = 0.2468;
  EXPECT_TRUE(AskSecondOpinion(policy, sc).confirmed());
  EXPECT_DOUBLE_EQ(seen_height, 0.2468);
}

TEST(SecondOpinion, JsonCarriesOutcomeConfirmationAndMarginsAndIsNullWhenNotAsked) {
  EXPECT_TRUE(SecondOpinionToJson(std::nullopt).is_null());
  SecondOpinion o;
  o.engine = "MuJoCo 2.2.2";
  o.outcome = Outcome::kFlippedForward;
  o.margins.climb_margin_m = -0.0008;
  o.margins.tip_margin_rad = NAN;
  o.message = "nose limit";
  const nlohmann::json j = SecondOpinionToJson(o);
  EXPECT_EQ(j["outcome"], "flipped_forward");
  EXPECT_EQ(j["confirmed"], false);
  EXPECT_EQ(j["engine"], "MuJoCo 2.2.2");
  EXPECT_DOUBLE_EQ(j["margins"]["climb_margin"].get<double>(), -0.0008);
  EXPECT_TRUE(j["margins"]["tip_margin"].is_null());
  const std::string line = SecondOpinionLine(o);
  EXPECT_NE(line.find("flipped_forward"), std::string::npos) << line;
  EXPECT_NE(line.find("NOT confirmed"), std::string::npos) << line;
  EXPECT_NE(line.find("-0.80 mm"), std::string::npos) << line;
}

TEST(Unverified, EveryReasonHasADistinctName) {
  const Unverified all[] = {Unverified::kNone,          Unverified::kNoPoint,  Unverified::kInfeasible,
                            Unverified::kTighterTolerances, Unverified::kNotConfirmed, Unverified::kNoEngine,
                            Unverified::kRobustProbability};
  for (Unverified a : all)
    for (Unverified b : all)
      if (a != b) EXPECT_STRNE(ToString(a), ToString(b));
  EXPECT_STREQ(ToString(Unverified::kNotConfirmed), "not_confirmed_by_mujoco");
}

}  // namespace
}  // namespace stepsynth::problems
