#include "commands/drive_export.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "core/scenario/scenario_json.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/phase_replay.hpp"
#include "core/sim/result_io.hpp"

namespace stepsynth::commands {

namespace {

/// Linear interpolation of `value(sample)` at t over samples sorted by time.
/// At a time two samples share (an event), the later one is taken.
template <class Value>
double Interpolate(const std::vector<Sample>& samples, double t, Value value) {
  if (samples.empty()) return 0.0;
  const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                      [](double x, const Sample& s) { return x < s.t_s; });
  if (after == samples.begin()) return value(samples.front());
  if (after == samples.end()) return value(samples.back());
  const Sample& b = *after;
  const Sample& a = *(after - 1);
  if (b.t_s <= a.t_s) return value(a);
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  return (1.0 - w) * value(a) + w * value(b);
}

/// Equal friction utilisation: the rear axle's share of the driven wheels' traction.
double RearShare(const Sample& s, bool rear_driven, bool front_driven) {
  if (rear_driven && !front_driven) return 1.0;
  if (front_driven && !rear_driven) return 0.0;
  const double n = s.rear_load_n + s.front_load_n;
  return n > 0.0 ? s.rear_load_n / n : 0.5;
}

std::string Shortest(double v) { return fmt::format("{}", v); }

/// A C floating literal: always with a '.' or an exponent ("0.0f", not "0f").
/// Nine significant digits read back to the same float, seventeen to the same double.
std::string CLiteral(double v, bool use_double) {
  if (!std::isfinite(v)) throw std::runtime_error(fmt::format("export-profile: a non-finite value ({}) has no C literal", v));
  std::string s = use_double ? fmt::format("{:.17g}", v) : fmt::format("{:.9g}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return use_double ? s : s + "f";
}

}  // namespace

DriveCommand ExportDriveCommand(const Scenario& scenario, double rate_hz) {
  if (!(rate_hz > 0.0 && rate_hz <= 1e6)) {
    throw std::invalid_argument(fmt::format("--rate {}: must be in (0, 1e6] Hz", rate_hz));
  }
  if (scenario.robot.traction == Traction::kSlip) {
    throw std::invalid_argument(
        "robot.traction = \"slip\": the driven tyres do not follow the profile; export-profile needs the ideal "
        "drive, robot.traction = \"rolling\"");
  }
  Scenario run_scenario = scenario;
  run_scenario.simulation.sample_rate_hz = rate_hz;
  Validate(run_scenario);
  const Result result = Simulate(run_scenario);

  DriveCommand c;
  c.scenario_name = scenario.name;
  c.wheel_radius_m = scenario.robot.wheel_radius_m;
  c.rear_driven = scenario.robot.drive != DriveLayout::kFront;
  c.front_driven = scenario.robot.drive != DriveLayout::kRear;
  c.outcome = ToString(result.outcome);
  c.end_time_s = result.end_time_s;
  c.profile = scenario.drive_phases.empty() ? scenario.profile : ReplayedProfile(scenario.drive_phases, result.events);
  if (!scenario.drive_phases.empty()) {
    nlohmann::json switches = nlohmann::json::array();
    for (const Event& e : result.events) {
      if (e.kind == EventKind::kTrigger) switches.push_back({{"t", e.t_s}, {"detail", e.detail}});
    }
    c.phases = {{"scenario", scenario.name},
                {"phases", ScenarioToJson(scenario)["profile"]["phases"]},
                {"switches", switches},
                {"outcome", c.outcome},
                {"note", "phases and their triggers as in the scenario; switches: when this run's triggers "
                         "switched them (t in s), which the CSV's clock-timed command reproduces"}};
  }

  c.columns = {"t", "accel", "speed"};
  for (const char* axle : {"rear", "front"}) {
    if ((axle[0] == 'r' && !c.rear_driven) || (axle[0] == 'f' && !c.front_driven)) continue;
    for (const char* what : {"wheel_speed_radps", "wheel_speed_rpm", "torque_nm"}) {
      c.columns.push_back(fmt::format("{}_{}", axle, what));
    }
  }

  // The rows' times: the run's sample grid and the profile's knots, to the run's end.
  std::vector<double> times;
  const double end = result.end_time_s;
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    if (t > end) break;
    times.push_back(t);
  }
  if (times.empty() || times.back() < end) times.push_back(end);
  for (const AccelerationProfile::Knot& k : c.profile.knots()) {
    if (k.time_s >= 0.0 && k.time_s <= end) times.push_back(k.time_s);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  const double r = c.wheel_radius_m;
  const double v0 = scenario.start_speed_mps;
  for (double t : times) {
    const double speed = v0 + c.profile.VelocityChange(t);
    std::vector<double> row = {t, c.profile.Acceleration(t), speed};
    const double rear_traction = Interpolate(result.trajectory, t, [&](const Sample& s) {
      return s.traction_n * RearShare(s, c.rear_driven, c.front_driven);
    });
    const double front_traction = Interpolate(result.trajectory, t, [&](const Sample& s) {
      return s.traction_n * (1.0 - RearShare(s, c.rear_driven, c.front_driven));
    });
    for (const bool rear : {true, false}) {
      if ((rear && !c.rear_driven) || (!rear && !c.front_driven)) continue;
      const double omega = speed / r;
      row.push_back(omega);
      row.push_back(omega * 60.0 / (2.0 * std::numbers::pi));
      row.push_back((rear ? rear_traction : front_traction) * r);
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

std::string DriveCommandCsv(const DriveCommand& c) {
  std::string out;
  for (std::size_t i = 0; i < c.columns.size(); ++i) {
    if (i > 0) out += ',';
    out += c.columns[i];
  }
  out += '\n';
  for (const auto& row : c.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) out += ',';
      out += Shortest(row[i]);
    }
    out += '\n';
  }
  return out;
}

std::string DriveCommandCHeader(const DriveCommand& c, const std::string& name, bool use_double) {
  const bool identifier = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
                          std::all_of(name.begin(), name.end(), [](char ch) {
                            return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
                          });
  if (!identifier) throw std::invalid_argument(fmt::format("--name {}: must be a C identifier ([A-Za-z_][A-Za-z0-9_]*)", name));
  std::string upper = name;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const char* type = use_double ? "double" : "float";
  // The scenario's name goes into a comment: it must not end it.
  std::string title = c.scenario_name;
  for (std::size_t at = title.find("*/"); at != std::string::npos; at = title.find("*/", at)) title.replace(at, 2, "* /");
  std::string out = fmt::format(
      "/* Drive command of scenario \"{}\", written by stepsynth export-profile.\n"
      " * {} rows; SI units: t s, accel m/s^2, speed m/s, wheel speed rad/s and rpm, torque N m per axle.\n"
      " * Linear interpolation between rows reproduces the profile exactly. Wheel radius {} m.\n"
      " * The simulated run this command comes from ended {} at t = {} s. */\n"
      "#ifndef {}_H\n#define {}_H\n\n#define {}_ROWS {}\n\n",
      title, c.rows.size(), Shortest(c.wheel_radius_m), c.outcome, Shortest(c.end_time_s), upper, upper,
      upper, c.rows.size());
  for (std::size_t col = 0; col < c.columns.size(); ++col) {
    out += fmt::format("static const {} {}_{}[{}_ROWS] = {{\n", type, name, c.columns[col], upper);
    for (std::size_t i = 0; i < c.rows.size(); ++i) {
      const std::string v = CLiteral(c.rows[i][col], use_double);
      out += (i % 6 == 0 ? "  " : " ") + v + (i + 1 < c.rows.size() ? "," : "") + (i % 6 == 5 || i + 1 == c.rows.size() ? "\n" : "");
    }
    out += "};\n";
  }
  out += fmt::format("\n#endif /* {}_H */\n", upper);
  return out;
}

}  // namespace stepsynth::commands
