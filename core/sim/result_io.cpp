// JSON and CSV forms of a Result (layout documented in result_io.hpp).
#include "core/sim/result_io.hpp"

#include <cmath>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/version.hpp"
#include "core/sim/step_touch.hpp"
#include "io/json_number.hpp"

namespace stepsynth {

namespace {

using nlohmann::json;

/// A number, or null when it is not finite (JSON has no NaN or infinity).

json EventsToJson(const std::vector<Event>& events) {
  json out = json::array();
  for (const Event& e : events) {
    out.push_back({{"t", FiniteOrNull(e.t_s)},
                   {"kind", ToString(e)},
                   {"from", e.from.Name()},
                   {"to", e.to.Name()},
                   {"energy_loss", FiniteOrNull(e.energy_loss_j)}});
    if (!e.detail.empty()) out.back()["detail"] = e.detail;
  }
  return out;
}

json WarningsToJson(const std::vector<Warning>& warnings) {
  json out = json::array();
  for (const Warning& w : warnings) {
    out.push_back({{"kind", ToString(w.kind)},
                   {"count", w.count},
                   {"first_time", FiniteOrNull(w.first_time_s)},
                   {"message", w.message}});
  }
  return out;
}

json SolverToJson(const SolverStats& s) {
  return {
      {"steps", s.steps},
      {"rhs_evals", s.rhs_evals},
      {"root_evals", s.root_evals},
      {"restarts", s.restarts},
      {"error_test_failures", s.error_test_failures},
      {"nonlinear_failures", s.nonlinear_failures},
  };
}

/// The numeric columns of a sample, in kTrajectoryColumns order; phase
/// (index kPhaseColumn) is the one string column and is handled apart.
constexpr std::size_t kPhaseColumn = 9;
using NumericField = double Sample::*;
constexpr std::array<NumericField, kTrajectoryColumns.size()> kFields = {
    &Sample::t_s,           &Sample::x_m,
    &Sample::z_m,           &Sample::theta_rad,
    &Sample::theta_dot_radps, &Sample::delta_m,
    &Sample::delta_dot_mps, &Sample::speed_mps,
    &Sample::drive_accel_mps2, nullptr,  // phase
    &Sample::rear_load_n,   &Sample::front_load_n,
    &Sample::traction_n,    &Sample::friction_required,
    &Sample::front_clearance_m, &Sample::rear_clearance_m,
    &Sample::energy_j,      &Sample::drive_work_j,
    &Sample::dissipated_j,  &Sample::front_torque_nm,
    &Sample::rear_torque_nm, &Sample::front_wheel_speed_radps,
    &Sample::rear_wheel_speed_radps,
};
static_assert(kTrajectoryColumns[kPhaseColumn] == "phase");

json TrajectoryToJson(const std::vector<Sample>& samples) {
  json out = json::object();
  for (std::size_t c = 0; c < kTrajectoryColumns.size(); ++c) {
    json column = json::array();
    for (const Sample& s : samples) {
      column.push_back(c == kPhaseColumn ? json(s.phase.Name()) : FiniteOrNull(s.*kFields[c]));
    }
    out[std::string(kTrajectoryColumns[c])] = std::move(column);
  }
  return out;
}

/// A CSV field: quoted (RFC 4180) only if it holds a comma, quote or newline.
void AppendCsvText(fmt::memory_buffer& out, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(text);
    return;
  }
  out.push_back('"');
  for (char ch : text) {
    if (ch == '"') out.push_back('"');
    out.push_back(ch);
  }
  out.push_back('"');
}

}  // namespace

json MarginsToJson(const Margins& m, bool known) {
  if (!known) {
    json out = json::object();
    for (const char* key : {"climb_margin", "front_clearance", "rear_clearance", "tip_margin",
                            "nose_margin", "travel_margin", "traction_margin"})
      out[key] = nullptr;
    if (m.torque_margin_nm) out["torque_margin"] = nullptr;
    return out;
  }
  json out = {
      {"climb_margin", FiniteOrNull(m.climb_margin_m)},
      {"front_clearance", FiniteOrNull(m.front_clearance_m)},
      {"rear_clearance", FiniteOrNull(m.rear_clearance_m)},
      {"tip_margin", FiniteOrNull(m.tip_margin_rad)},
      {"nose_margin", FiniteOrNull(m.nose_margin_rad)},
      {"travel_margin", FiniteOrNull(m.travel_margin_m)},
      {"traction_margin", FiniteOrNull(m.traction_margin)},
  };
  // Only with a drivetrain torque limit: without one there is no limit to keep a margin to.
  if (m.torque_margin_nm) out["torque_margin"] = FiniteOrNull(*m.torque_margin_nm);
  return out;
}

json PeaksToJson(const Peaks& p) {
  return {
      {"theta_max", FiniteOrNull(p.theta_max_rad)},
      {"theta_max_time", FiniteOrNull(p.theta_max_time_s)},
      {"theta_min", FiniteOrNull(p.theta_min_rad)},
      {"theta_min_time", FiniteOrNull(p.theta_min_time_s)},
      {"delta_max", FiniteOrNull(p.delta_max_m)},
      {"delta_min", FiniteOrNull(p.delta_min_m)},
      {"friction_required_max", FiniteOrNull(p.friction_required_max)},
      {"rear_torque_max", FiniteOrNull(p.rear_torque_max_nm)},
      {"front_torque_max", FiniteOrNull(p.front_torque_max_nm)},
      {"rear_wheel_speed_max", FiniteOrNull(p.rear_wheel_speed_max_radps)},
      {"front_wheel_speed_max", FiniteOrNull(p.front_wheel_speed_max_radps)},
      {"drive_power_max", FiniteOrNull(p.drive_power_max_w)},
  };
}

nlohmann::json ResultToJson(const Result& result, const Scenario& scenario) {
  json j;
  j["stepsynth_version"] = kVersion;
  j["outcome"] = ToString(result.outcome);
  j["message"] = result.message;
  j["end_time"] = FiniteOrNull(result.end_time_s);
  if (result.rest_time_s) j["rest_time"] = FiniteOrNull(*result.rest_time_s);
  j["margins"] = MarginsToJson(result.margins, result.margins_known);
  const StepTouches touches = ClassifyStepTouches(result.events);
  j["step_touches"] = {{"front", ToString(touches.front)}, {"rear", ToString(touches.rear)}};
  j["peaks"] = PeaksToJson(result.peaks);
  j["events"] = EventsToJson(result.events);
  j["solver"] = SolverToJson(result.solver);
  j["warnings"] = WarningsToJson(result.warnings);
  j["scenario"] = ScenarioToJson(scenario);
  j["trajectory"] = TrajectoryToJson(result.trajectory);
  return j;
}

std::string ResultJsonText(const Result& result, const Scenario& scenario) {
  // dump() would also print a non-finite double as null; FiniteOrNull() already made them null.
  return ResultToJson(result, scenario).dump(2) + "\n";
}

std::string TrajectoryCsv(const Result& result) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  for (std::size_t c = 0; c < kTrajectoryColumns.size(); ++c) {
    if (c > 0) out.push_back(',');
    out.append(kTrajectoryColumns[c]);
  }
  out.push_back('\n');
  for (const Sample& s : result.trajectory) {
    for (std::size_t c = 0; c < kTrajectoryColumns.size(); ++c) {
      if (c > 0) out.push_back(',');
      if (c == kPhaseColumn) {
        AppendCsvText(out, s.phase.Name());
      } else {
        // fmt's "{}" is the shortest text that reads back to the same double.
        fmt::format_to(it, "{}", s.*kFields[c]);
      }
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

void WriteResultJson(const std::filesystem::path& path, const Result& result,
                     const Scenario& scenario) {
  WriteFileAtomically(path, ResultJsonText(result, scenario));
}

void WriteTrajectoryCsv(const std::filesystem::path& path, const Result& result) {
  WriteFileAtomically(path, TrajectoryCsv(result));
}

}  // namespace stepsynth
