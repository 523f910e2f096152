// problems/confirmation: the second opinion on a rigid climb. An engine that
// throws is an unconfirmed opinion, never an exception or a confirmation; a
// design is sent to it only after the rigid verification passed, and verified
// only if it climbs; the reasons have stable JSON names; the JSON carries the
// outcome and margins.
#include "problems/confirmation.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "problems/questions.hpp"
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
  // A model that did not run measured nothing: its margins are unknown (null
  // in the JSON, no "+0.00 mm" in the line), never zeros.
  EXPECT_TRUE(std::isnan(o.margins.climb_margin_m));
  EXPECT_TRUE(std::isnan(o.margins.tip_margin_rad));
  EXPECT_TRUE(SecondOpinionToJson(o)["margins"]["climb_margin"].is_null());
  EXPECT_EQ(SecondOpinionLine(o, UnitSystem::kSi).find("mm"), std::string::npos) << SecondOpinionLine(o, UnitSystem::kSi);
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
  const std::string line = SecondOpinionLine(o, UnitSystem::kSi);
  EXPECT_NE(line.find("flipped_forward"), std::string::npos) << line;
  EXPECT_NE(line.find("NOT confirmed"), std::string::npos) << line;
  EXPECT_NE(line.find("-0.80 mm"), std::string::npos) << line;
  EXPECT_NE(SecondOpinionLine(o, UnitSystem::kImperial).find("-0.031 in"), std::string::npos)
      << SecondOpinionLine(o, UnitSystem::kImperial);
}

Requirements ClimberLimits() {
  Requirements req;
  req.climb_margin_m = 0.002;
  req.accel_limit_mps2 = req.brake_limit_mps2 = 0.7 * kStandardGravity;
  return req;
}

/// A stand-in for MuJoCo that answers `outcome` and counts its calls.
ConfirmPolicy FakeEngine(Outcome outcome, int* calls) {
  return {.required = true, .engine = [outcome, calls](const Scenario&) {
            ++*calls;
            SecondOpinion o;
            o.engine = "fake";
            o.outcome = outcome;
            return o;
          }};
}

TEST(VerifyAndConfirm, VerifiedOnlyWhenTheRigidCheckPassesAndTheEngineClimbs) {
  Result verification;
  std::optional<SecondOpinion> opinion;
  Unverified reason = Unverified::kNone;
  std::string why;
  int calls = 0;
  EXPECT_TRUE(VerifyAndConfirm(testing::Climber(), ClimberLimits(), FakeEngine(Outcome::kClimbed, &calls), &verification,
                               &opinion, &reason, &why)) << why;
  ASSERT_TRUE(opinion.has_value());
  EXPECT_TRUE(opinion->confirmed());
  EXPECT_EQ(reason, Unverified::kNone);
  EXPECT_FALSE(VerifyAndConfirm(testing::Climber(), ClimberLimits(), FakeEngine(Outcome::kFlippedForward, &calls),
                                &verification, &opinion, &reason, &why));
  EXPECT_EQ(reason, Unverified::kNotConfirmed);
  EXPECT_NE(why.find("flipped_forward"), std::string::npos) << why;
  EXPECT_EQ(calls, 2);
  // A design the rigid model does not verify is never sent to the engine.
  EXPECT_FALSE(VerifyAndConfirm(testing::ThesisFinal(), ClimberLimits(), FakeEngine(Outcome::kClimbed, &calls),
                                &verification, &opinion, &reason, &why));
  EXPECT_EQ(reason, Unverified::kTighterTolerances);
  EXPECT_FALSE(opinion.has_value());
  EXPECT_EQ(calls, 2);
  // Required with no engine: not verified, with its own reason, never silently confirmed.
  EXPECT_FALSE(VerifyAndConfirm(testing::Climber(), ClimberLimits(), ConfirmPolicy{}, &verification, &opinion, &reason, &why));
  EXPECT_EQ(reason, Unverified::kNoEngine);
  // Not required: the rigid verification alone.
  EXPECT_TRUE(VerifyAndConfirm(testing::Climber(), ClimberLimits(), ConfirmPolicy{.required = false, .engine = {}},
                               &verification, &opinion, &reason, &why));
  EXPECT_FALSE(opinion.has_value());
}

TEST(Unverified, EveryReasonHasADistinctName) {
  const Unverified all[] = {Unverified::kNone,          Unverified::kNoPoint,  Unverified::kInfeasible,
                            Unverified::kTighterTolerances, Unverified::kNotConfirmed, Unverified::kNoEngine,
                            Unverified::kRobustProbability};
  for (Unverified a : all)
    for (Unverified b : all)
      if (a != b) { EXPECT_STRNE(ToString(a), ToString(b)); }
  EXPECT_STREQ(ToString(Unverified::kNotConfirmed), "not_confirmed_by_mujoco");
}

}  // namespace
}  // namespace stepsynth::problems
