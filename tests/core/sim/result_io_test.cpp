// ResultToJson / TrajectoryCsv on a hand-made Result: keys, types, columns,
// non-finite numbers, precision.
#include "core/sim/result_io.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/version.hpp"

namespace stepsynth {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Result MakeResult() {
  Result r;
  r.outcome = Outcome::kFrontBlocked;
  r.message = "front wheel met the riser";
  r.end_time_s = 1.25;
  Phase both_down, rear_pivot, straddle;
  rear_pivot.front = Surface::kNone;
  straddle.front = Surface::kTop;
  r.events = {{0.1, EventKind::kLiftoff, Side::kFront, both_down, rear_pivot, 0.0, {}},
              {0.7, EventKind::kLandingTop, Side::kFront, rear_pivot, straddle, 0.0125, {}}};
  r.margins = {-0.002, -0.002, 0.01, 0.5, 1.2, 0.03, 0.4};
  r.peaks = {0.6, 0.4, -0.1, 0.9, 0.05, -0.02, 0.3};
  r.solver = {120, 300, 450, 4, 2, 1};
  for (int i = 0; i < 7; ++i) {
    Sample s;
    s.t_s = 0.1 * i;
    s.x_m = 0.01 * i + 1.0 / 3.0;
    s.theta_rad = 0.001 * i;
    Phase rear_stop;
    rear_stop.front = Surface::kNone;
    rear_stop.slider = SliderState::kAtRearStop;
    s.phase = i < 3 ? Phase{} : rear_stop;  // "BOTH_DOWN", "REAR_PIVOT+REAR_STOP"
    s.energy_j = 2.0 + i;
    r.trajectory.push_back(s);
  }
  return r;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  return out;
}

TEST(ResultToJson, HasEveryKeyWithItsType) {
  const Result r = MakeResult();
  const json j = ResultToJson(r, Scenario{});

  EXPECT_EQ(j.at("outcome"), "front_blocked");
  EXPECT_EQ(j.at("message"), r.message);
  EXPECT_TRUE(j.at("end_time").is_number_float());
  EXPECT_DOUBLE_EQ(j.at("end_time").get<double>(), 1.25);
  EXPECT_EQ(j.at("stepsynth_version"), kVersion);

  for (const char* key : {"climb_margin", "front_clearance", "rear_clearance", "tip_margin",
                          "nose_margin", "travel_margin", "traction_margin"}) {
    EXPECT_TRUE(j.at("margins").at(key).is_number()) << key;
  }
  EXPECT_DOUBLE_EQ(j["margins"]["climb_margin"].get<double>(), -0.002);
  EXPECT_DOUBLE_EQ(j["margins"]["traction_margin"].get<double>(), 0.4);
  EXPECT_EQ(j.at("margins").size(), 7u);

  for (const char* key : {"theta_max", "theta_max_time", "theta_min", "theta_min_time",
                          "delta_max", "delta_min", "friction_required_max"}) {
    EXPECT_TRUE(j.at("peaks").at(key).is_number()) << key;
  }
  EXPECT_DOUBLE_EQ(j["peaks"]["theta_min_time"].get<double>(), 0.9);
  EXPECT_EQ(j.at("peaks").size(), 12u);  // and the motors': rear/front torque and wheel speed, drive power

  ASSERT_TRUE(j.at("events").is_array());
  ASSERT_EQ(j["events"].size(), 2u);
  const json& e = j["events"][1];
  EXPECT_DOUBLE_EQ(e.at("t").get<double>(), 0.7);
  EXPECT_EQ(e.at("kind"), "front_landing_top");
  EXPECT_EQ(e.at("from"), "REAR_PIVOT");
  EXPECT_EQ(e.at("to"), "STRADDLE");
  EXPECT_DOUBLE_EQ(e.at("energy_loss").get<double>(), 0.0125);

  const json& s = j.at("solver");
  for (const char* key : {"steps", "rhs_evals", "root_evals", "restarts", "error_test_failures",
                          "nonlinear_failures"}) {
    EXPECT_TRUE(s.at(key).is_number_integer()) << key;
  }
  EXPECT_EQ(s["steps"], 120);
  EXPECT_EQ(s["nonlinear_failures"], 1);

  EXPECT_TRUE(j.at("scenario").is_object());
  EXPECT_FALSE(j["scenario"].empty());
}

TEST(ResultToJson, TrajectoryIsAnObjectOfEqualLengthColumns) {
  const Result r = MakeResult();
  const json t = ResultToJson(r, Scenario{}).at("trajectory");
  ASSERT_TRUE(t.is_object());
  const std::vector<std::string> columns = {
      "t",          "x",          "z",          "theta",          "thetadot",
      "delta",      "deltadot",   "speed",      "accel",          "phase",
      "rear_load",  "front_load", "traction",   "friction_required", "front_clearance",
      "rear_clearance", "energy", "drive_work", "dissipated", "front_torque",
      "rear_torque", "front_wheel_speed", "rear_wheel_speed"};
  EXPECT_EQ(t.size(), columns.size());
  for (const std::string& c : columns) {
    ASSERT_TRUE(t.contains(c)) << c;
    ASSERT_TRUE(t[c].is_array()) << c;
    EXPECT_EQ(t[c].size(), r.trajectory.size()) << c;
    for (const json& v : t[c]) {
      if (c == "phase") {
        EXPECT_TRUE(v.is_string());
      } else {
        EXPECT_TRUE(v.is_number()) << c;
      }
    }
  }
  EXPECT_EQ(t["phase"][5], "REAR_PIVOT+REAR_STOP");
  EXPECT_DOUBLE_EQ(t["x"][2].get<double>(), r.trajectory[2].x_m);
  EXPECT_DOUBLE_EQ(t["energy"][6].get<double>(), 8.0);
}

TEST(ResultToJson, NonFiniteNumbersBecomeNullAndTheTextParses) {
  Result r = MakeResult();
  r.end_time_s = kNaN;
  r.margins.travel_margin_m = kInf;
  r.margins.traction_margin = -kInf;
  r.peaks.friction_required_max = kNaN;
  r.events[0].energy_loss_j = kNaN;
  r.trajectory[3].friction_required = kInf;
  r.trajectory[4].theta_rad = kNaN;

  const json j = ResultToJson(r, Scenario{});
  EXPECT_TRUE(j["end_time"].is_null());
  EXPECT_TRUE(j["margins"]["travel_margin"].is_null());
  EXPECT_TRUE(j["margins"]["traction_margin"].is_null());
  EXPECT_TRUE(j["peaks"]["friction_required_max"].is_null());
  EXPECT_TRUE(j["events"][0]["energy_loss"].is_null());
  EXPECT_TRUE(j["trajectory"]["friction_required"][3].is_null());
  EXPECT_TRUE(j["trajectory"]["theta"][4].is_null());
  EXPECT_TRUE(j["trajectory"]["theta"][3].is_number());

  const std::string text = ResultJsonText(r, Scenario{});
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("Infinity"), std::string::npos);
  const json back = json::parse(text);  // throws on invalid JSON
  EXPECT_EQ(back, j);
}

TEST(ResultToJson, NumbersRoundTripExactly) {
  const Result r = MakeResult();
  const json back = json::parse(ResultJsonText(r, Scenario{}));
  EXPECT_EQ(back["trajectory"]["x"][0].get<double>(), 1.0 / 3.0);
}

TEST(TrajectoryCsv, HeaderThenOneRowPerSample) {
  const Result r = MakeResult();
  const std::vector<std::string> lines = Lines(TrajectoryCsv(r));
  ASSERT_EQ(lines.size(), r.trajectory.size() + 1);
  EXPECT_EQ(lines[0],
            "t,x,z,theta,thetadot,delta,deltadot,speed,accel,phase,rear_load,front_load,traction,"
            "friction_required,front_clearance,rear_clearance,energy,drive_work,dissipated,"
            "front_torque,rear_torque,front_wheel_speed,rear_wheel_speed");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Fields(lines[i]);
    ASSERT_EQ(f.size(), 23u) << lines[i];
    EXPECT_EQ(f[9], r.trajectory[i - 1].phase.Name());
    EXPECT_EQ(std::stod(f[0]), r.trajectory[i - 1].t_s);
    EXPECT_EQ(std::stod(f[1]), r.trajectory[i - 1].x_m);  // full precision
  }
}

TEST(TrajectoryCsv, EmptyTrajectoryIsJustTheHeader) {
  Result r;
  EXPECT_EQ(Lines(TrajectoryCsv(r)).size(), 1u);
}

TEST(TrajectoryCsv, NonFiniteNumbersAreWrittenAsNanAndInf) {
  Result r = MakeResult();
  r.trajectory[0].theta_rad = kNaN;
  r.trajectory[0].speed_mps = -kInf;
  const std::vector<std::string> f = Fields(Lines(TrajectoryCsv(r))[1]);
  EXPECT_EQ(f[3], "nan");
  EXPECT_EQ(f[7], "-inf");
}

}  // namespace
}  // namespace stepsynth
