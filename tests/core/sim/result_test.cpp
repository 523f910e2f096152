// Outcome names and the text reports.
#include "core/sim/result.hpp"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

TEST(Outcome, NamesAreTheDocumentedOnes) {
  EXPECT_STREQ(ToString(Outcome::kClimbed), "climbed");
  EXPECT_STREQ(ToString(Outcome::kFlippedBackward), "flipped_backward");
  EXPECT_STREQ(ToString(Outcome::kFlippedForward), "flipped_forward");
  EXPECT_STREQ(ToString(Outcome::kFrontBlocked), "front_blocked");
  EXPECT_STREQ(ToString(Outcome::kRearBlocked), "rear_blocked");
  EXPECT_STREQ(ToString(Outcome::kStalled), "stalled");
  EXPECT_STREQ(ToString(Outcome::kFellBack), "fell_back");
  EXPECT_STREQ(ToString(Outcome::kAirborne), "airborne");
  EXPECT_STREQ(ToString(Outcome::kTimeout), "timeout");
  EXPECT_STREQ(ToString(Outcome::kSolverFailure), "solver_failure");
}

TEST(Outcome, OnlyClimbedIsSuccess) {
  for (int i = 0; i <= static_cast<int>(Outcome::kSolverFailure); ++i) {
    const auto o = static_cast<Outcome>(i);
    EXPECT_EQ(IsSuccess(o), o == Outcome::kClimbed) << ToString(o);
  }
}

TEST(Event, NamesAreTheJsonOnes) {
  Event e;
  e.kind = EventKind::kLiftoff, e.side = Side::kFront;
  EXPECT_EQ(ToString(e), "front_liftoff");
  e.kind = EventKind::kStopImpact, e.side = Side::kRear;
  EXPECT_EQ(ToString(e), "rear_stop_impact");
  e.kind = EventKind::kLandingTop;
  EXPECT_EQ(ToString(e), "rear_landing_top");
  e.kind = EventKind::kTipLimit, e.side = Side::kNone;
  EXPECT_EQ(ToString(e), "tip_limit");
  e.kind = EventKind::kPopUpStart;
  EXPECT_EQ(ToString(e), "pop_up_start");
}

TEST(Warnings, AreCountedPerKindWithTheFirstTimeAndMessage) {
  Result r;
  r.AddWarning(WarningKind::kFrictionCapped, 0.5, "first");
  r.AddWarning(WarningKind::kZenoStop, 0.6, "zeno");
  r.AddWarning(WarningKind::kFrictionCapped, 0.7, "second");
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.WarningCount(WarningKind::kFrictionCapped), 2);
  EXPECT_EQ(r.warnings[0].first_time_s, 0.5);
  EXPECT_EQ(r.warnings[0].message, "first");
  EXPECT_EQ(r.WarningCount(WarningKind::kInconsistentImpact), 0);
  EXPECT_NE(r.BriefReport().find("friction_capped x2"), std::string::npos) << r.BriefReport();
}

TEST(Result, AFailedRunPrintsUnknownMargins) {
  Result r;
  r.Fail("budget");
  EXPECT_EQ(r.outcome, Outcome::kSolverFailure);
  EXPECT_FALSE(r.margins_known);
  const std::string brief = r.BriefReport();
  EXPECT_EQ(brief.find(" OK"), std::string::npos) << brief;
  EXPECT_EQ(brief.find("VIOLATED"), std::string::npos) << brief;
  EXPECT_NE(brief.find("unknown"), std::string::npos) << brief;
}

Result MakeResult() {
  Result r;
  r.outcome = Outcome::kFellBack;
  r.message = "rear wheel dropped back below the step";
  r.end_time_s = 1.5;
  r.margins.climb_margin_m = -0.0042;   // -4.2 mm
  r.margins.front_clearance_m = 0.003;  // 3 mm
  r.margins.rear_clearance_m = -0.0042;
  r.margins.tip_margin_rad = 0.5;       // 28.6 deg
  r.solver.steps = 1234;
  Phase both_down, rear_pivot, straddle;
  rear_pivot.front = Surface::kNone;
  straddle.front = Surface::kTop;
  r.events = {{0.25, EventKind::kLiftoff, Side::kFront, both_down, rear_pivot, 0.0, {}},
              {0.61, EventKind::kLandingTop, Side::kFront, rear_pivot, straddle, 0.0375, {}}};
  return r;
}

TEST(BriefReport, ShowsOutcomeMarginsInMmAndDegWithFlags) {
  const std::string s = MakeResult().BriefReport();
  EXPECT_NE(s.find("fell_back"), std::string::npos);
  EXPECT_NE(s.find("rear wheel dropped back"), std::string::npos);
  EXPECT_NE(s.find("-4.200 mm  VIOLATED"), std::string::npos) << s;
  EXPECT_NE(s.find("+3.000 mm  OK"), std::string::npos) << s;
  EXPECT_NE(s.find("+28.648 deg OK"), std::string::npos) << s;
  EXPECT_NE(s.find("1234 steps"), std::string::npos) << s;
  EXPECT_EQ(s.find("front_landing_top"), std::string::npos) << "events belong to FullReport";
}

TEST(FullReport, AddsTheEventTableAndPeaks) {
  const Result r = MakeResult();
  const std::string s = r.FullReport();
  EXPECT_EQ(s.rfind(r.BriefReport(), 0), 0u) << "starts with the brief report";
  EXPECT_NE(s.find("front_landing_top"), std::string::npos);
  EXPECT_NE(s.find("REAR_PIVOT -> STRADDLE"), std::string::npos);
  EXPECT_NE(s.find("0.0375"), std::string::npos);
  EXPECT_NE(s.find("friction_required_max"), std::string::npos);
}

}  // namespace
}  // namespace stepsynth
