// Results on disk: JSON (with the scenario echoed) and the trajectory as CSV.
// Files are written atomically (temp file + rename): never a half file.
//
// JSON layout (SI units, angles in radians):
//   outcome, message, end_time,
//   margins{climb_margin, front_clearance, rear_clearance, tip_margin,
//           nose_margin, travel_margin, traction_margin},
//   peaks{theta_max, theta_max_time, theta_min, theta_min_time, delta_max,
//         delta_min, friction_required_max},
//   (margins are all null when the run failed: Result::margins_known false),
//   step_touches{front, rear}: how each wheel crossed the step, "clear",
//     "corner", "face" or "foot" (core/sim/step_touch.hpp),
//   events[]{t, kind, from, to, energy_loss},
//   warnings[]{kind, count, first_time, message} (WarningKind names),
//   solver{steps, rhs_evals, root_evals, restarts, error_test_failures,
//          nonlinear_failures},
//   scenario (ScenarioToJson: the full echo), trajectory (an object of
//   equal-length column arrays, see kTrajectoryColumns), stepsynth_version.
// A non-finite number (NaN, +-inf) is written as JSON null, everywhere
// (JSON has no literal for it); readers must treat null as "not a number".
//
// CSV: a header line naming kTrajectoryColumns, then one row per sample.
// Numbers are written in the shortest form that reads back to the same double
// (round-trip exact); non-finite numbers are written nan, inf, -inf.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// The trajectory columns, in CSV order and as JSON trajectory keys.
inline constexpr std::array<std::string_view, 23> kTrajectoryColumns = {
    "t",        "x",         "z",          "theta",      "thetadot",
    "delta",    "deltadot",  "speed",      "accel",      "phase",
    "rear_load", "front_load", "traction", "friction_required", "front_clearance",
    "rear_clearance", "energy", "drive_work", "dissipated", "front_torque",
    "rear_torque", "front_wheel_speed", "rear_wheel_speed"};

nlohmann::json ResultToJson(const Result& result, const Scenario& scenario);
/// The "margins" object of ResultToJson (SI; non-finite numbers null; every
/// value null when !known), for other writers of margins (MuJoCo's, answers').
nlohmann::json MarginsToJson(const Margins& margins, bool known = true);
/// The "peaks" object of ResultToJson (SI; non-finite numbers null).
nlohmann::json PeaksToJson(const Peaks& peaks);
/// ResultToJson as the text WriteResultJson writes (indented, trailing newline).
std::string ResultJsonText(const Result& result, const Scenario& scenario);
std::string TrajectoryCsv(const Result& result);
void WriteResultJson(const std::filesystem::path& path, const Result& result, const Scenario& scenario);
void WriteTrajectoryCsv(const std::filesystem::path& path, const Result& result);

}  // namespace stepsynth
