// `stepsynth export-profile` through the binary (commands/drive_export.hpp):
// the exported acceleration integrates back to the exported speed and to the
// scenario's own speed, the per-axle columns follow from it and from the
// simulated traction, the C header compiles and reads back, a triggered
// profile writes its phases beside the CSV, and bad input is exit 2.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/scenario/scenario_toml.hpp"
#include "tests/cli/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using stepsynth::testing::CliRun;
using stepsynth::testing::ReadFile;

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table ReadCsv(const fs::path& path) {
  Table t;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string v; std::getline(row, v, ',');) values.push_back(std::stod(v));
    EXPECT_EQ(values.size(), t.columns.size()) << line;
    t.rows.push_back(values);
  }
  return t;
}

/// start_speed + the integral of the scenario's knots up to t, by hand.
double KnotSpeed(const stepsynth::Scenario& s, double t) {
  const auto& k = s.profile.knots();
  double v = s.start_speed_mps + k.front().accel_mps2 * std::min(t, k.front().time_s);
  for (std::size_t i = 1; i < k.size() && k[i - 1].time_s < t; ++i) {
    const double t1 = std::min(t, k[i].time_s), dt = t1 - k[i - 1].time_s;
    const double a1 = k[i - 1].accel_mps2 + (k[i].accel_mps2 - k[i - 1].accel_mps2) * dt / (k[i].time_s - k[i - 1].time_s);
    v += 0.5 * (k[i - 1].accel_mps2 + a1) * dt;
  }
  if (t > k.back().time_s) v += k.back().accel_mps2 * (t - k.back().time_s);
  return v;
}

class ExportProfileTest : public stepsynth::testing::CliTest {
 protected:
  ExportProfileTest() : CliTest("stepsynth_export_profile") {}
};

/// Trapezoids of column accel from the first speed: each row's speed, to round-off.
void ExpectAccelIntegratesToSpeed(const Table& t) {
  const int ti = t.Column("t"), ai = t.Column("accel"), vi = t.Column("speed");
  double v = t.rows.front()[vi];
  for (std::size_t i = 1; i < t.rows.size(); ++i) {
    v += 0.5 * (t.rows[i - 1][ai] + t.rows[i][ai]) * (t.rows[i][ti] - t.rows[i - 1][ti]);
    ASSERT_NEAR(t.rows[i][vi], v, 1e-9) << "row " << i << " t = " << t.rows[i][ti];
  }
}

TEST_F(ExportProfileTest, TheAccelerationIntegratesBackToTheScenariosSpeed) {
  const std::string scenario_path = Example("climbing.toml");
  const stepsynth::Scenario s = stepsynth::LoadScenarioToml(scenario_path);
  const fs::path csv = dir_ / "drive.csv";
  const CliRun r = Run("export-profile '" + scenario_path + "' -o '" + csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + csv.string()), std::string::npos) << r.out;
  const Table t = ReadCsv(csv);
  const std::vector<std::string> expected = {"t", "accel", "speed", "rear_wheel_speed_radps", "rear_wheel_speed_rpm",
                                             "rear_torque_nm", "front_wheel_speed_radps", "front_wheel_speed_rpm",
                                             "front_torque_nm"};  // drive = "all"
  EXPECT_EQ(t.columns, expected);
  ASSERT_GT(t.rows.size(), 1000u);
  EXPECT_EQ(t.rows.front()[0], 0.0);
  EXPECT_DOUBLE_EQ(t.rows.front()[2], s.start_speed_mps);
  ExpectAccelIntegratesToSpeed(t);
  const double r_wheel = s.robot.wheel_radius_m;
  for (const auto& row : t.rows) {
    ASSERT_NEAR(row[2], KnotSpeed(s, row[0]), 1e-9) << row[0];  // the scenario's own speed
    ASSERT_NEAR(row[3], row[2] / r_wheel, 1e-12);
    ASSERT_NEAR(row[4], row[3] * 60.0 / (2.0 * std::numbers::pi), 1e-9);
    ASSERT_EQ(row[6], row[3]);  // both axles are commanded the same speed
  }
  // Every knot is a row: linear interpolation between rows is the profile.
  for (const auto& k : s.profile.knots()) {
    if (k.time_s > t.rows.back()[0]) continue;
    bool found = false;
    for (const auto& row : t.rows) found = found || row[0] == k.time_s;
    EXPECT_TRUE(found) << "knot at " << k.time_s;
  }

  // The torques are the simulated traction times r: at rest on the top the
  // drive coasts (a = 0) and no torque is needed; while accelerating on the
  // flat the two axles together push the robot and the slider forward.
  const CliRun sim = Run("simulate '" + scenario_path + "' --no-mujoco --rate 1000 --json -");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json j = nlohmann::json::parse(sim.out);
  const auto& times = j["trajectory"]["t"];
  const auto& traction = j["trajectory"]["traction"];
  const auto& speed = j["trajectory"]["speed"];
  std::size_t checked = 0;
  for (const auto& row : t.rows) {
    if (row[0] > 0.1) break;  // before the first event: rolling on the flat
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i].get<double>() != row[0]) continue;
      EXPECT_NEAR(row[5] + row[8], traction[i].get<double>() * r_wheel, 1e-9) << row[0];
      EXPECT_NEAR(row[2], speed[i].get<double>(), 1e-6) << "the rear axle follows the command, t = " << row[0];
      ++checked;
    }
  }
  EXPECT_GT(checked, 50u);
  EXPECT_GT(t.rows[50][5] + t.rows[50][8], 0.0);
}

TEST_F(ExportProfileTest, TheCHeaderCompilesAndHoldsTheSameNumbers) {
  const std::string scenario_path = Example("thesis_final.toml");
  const fs::path header = dir_ / "drive.h", csv = dir_ / "drive.csv";
  ASSERT_EQ(Run("export-profile '" + scenario_path + "' -o '" + csv.string() + "'").exit_code, 0);
  const CliRun r = Run("export-profile '" + scenario_path + "' --format c-header --double --name robot_drive -o '" +
                       header.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(csv);
  const fs::path program = dir_ / "read_header.c";
  std::ofstream(program) << "#include <stdio.h>\n#include \"drive.h\"\n"
                            "int main(void) {\n"
                            "  printf(\"%d %.17g %.17g\\n\", ROBOT_DRIVE_ROWS, robot_drive_speed[ROBOT_DRIVE_ROWS - 1],\n"
                            "         robot_drive_rear_torque_nm[ROBOT_DRIVE_ROWS / 2]);\n"
                            "  return 0;\n}\n";
  const std::string exe = (dir_ / "read_header").string();
  const std::string compile = "cc -std=c99 -Wall -Wextra -Werror -pedantic -o '" + exe + "' '" + program.string() +
                              "' > '" + (dir_ / "cc.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << ReadFile(dir_ / "cc.log");
  const std::string run = "'" + exe + "' > '" + (dir_ / "out.txt").string() + "'";
  ASSERT_EQ(std::system(run.c_str()), 0);
  std::istringstream out(ReadFile(dir_ / "out.txt"));
  std::size_t rows = 0;
  double last_speed = 0.0, torque = 0.0;
  out >> rows >> last_speed >> torque;
  ASSERT_EQ(rows, t.rows.size());
  EXPECT_EQ(last_speed, t.rows.back()[t.Column("speed")]);
  EXPECT_EQ(torque, t.rows[rows / 2][t.Column("rear_torque_nm")]);
  // The default float arrays compile too, whatever the scenario's name holds.
  const fs::path named = dir_ / "named.toml";
  std::string text = ReadFile(scenario_path);
  text.replace(text.find("name = \"thesis_final\""), 21, "name = \"a */ name \\\" with */ a quote\"");
  std::ofstream(named) << text;
  ASSERT_EQ(Run("export-profile '" + named.string() + "' --format c-header -o '" + header.string() + "'").exit_code, 0);
  std::ofstream(program) << "#include \"drive.h\"\nint main(void) { return stepsynth_drive_t[0] != 0.0f; }\n";
  ASSERT_EQ(std::system(compile.c_str()), 0) << ReadFile(dir_ / "cc.log");
}

TEST_F(ExportProfileTest, ATriggeredProfileWritesItsPhasesBesideTheCsv) {
  const std::string scenario_path = Example("climbing_triggered.toml");
  const fs::path csv = dir_ / "drive.csv";
  const CliRun r = Run("export-profile '" + scenario_path + "' -o '" + csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path phases = dir_ / "drive.phases.json";
  ASSERT_TRUE(fs::exists(phases)) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(phases));
  ASSERT_EQ(j["phases"].size(), 5u);
  EXPECT_EQ(j["phases"][0]["name"], "approach");
  ASSERT_EQ(j["switches"].size(), 4u);
  EXPECT_NE(j["switches"][0]["detail"].get<std::string>().find("approach -> accelerate"), std::string::npos);
  const Table t = ReadCsv(csv);
  ExpectAccelIntegratesToSpeed(t);
  // The accelerate phase holds 0.7 g from its switch, for 0.274 s.
  const double t_switch = j["switches"][0]["t"].get<double>();
  for (const auto& row : t.rows) {
    if (row[0] > t_switch + 0.01 && row[0] < t_switch + 0.26) {
      ASSERT_NEAR(row[1], 6.864655, 1e-9) << row[0];
    }
    if (row[0] < t_switch) {
      ASSERT_EQ(row[1], 0.0) << row[0];
    }
  }
}

TEST_F(ExportProfileTest, BadInputIsExit2AndWritesNothing) {
  const std::string clock = Example("climbing.toml"), triggered = Example("climbing_triggered.toml");
  const std::string out = (dir_ / "x.csv").string();
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"'" + triggered + "' -o -", "give --phases FILE.json"},
      {"'" + clock + "' -o '" + out + "' --phases '" + (dir_ / "p.json").string() + "'", "no triggers to write"},
      {"'" + clock + "' -o '" + out + "' --rate 1kHz", "--rate: parse error: '1kHz' is not a number"},
      {"'" + clock + "' -o '" + out + "' --format xml", "--format"},
      {"'" + clock + "' -o '" + out + "' --format c-header --name 9lives", "must be a C identifier"},
      {"'" + clock + "' -o '" + clock + "'", "the scenario file"},
  };
  for (const Case& c : cases) {
    const CliRun r = Run("export-profile " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // robot.traction = "slip": the drive does not follow the profile.
  const fs::path slip = dir_ / "slip.toml";
  std::string text = ReadFile(clock);
  text.replace(text.find("drive = \"all\""), 13, "drive = \"all\"\ntraction = \"slip\"");
  std::ofstream(slip) << text;
  const CliRun r = Run("export-profile '" + slip.string() + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("robot.traction = \"slip\""), std::string::npos) << r.err;
}

}  // namespace
