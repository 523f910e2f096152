// profile.phases in scenario files (README "Scenario reference"): an array of
// tables, `[[profile.phases]]` or inline `phases = [{...}, ...]`, each
//   name = "brake", accel = "-0.7 g" (or knots = [[t, a], ...] from the phase start),
//   until = { pitch_above = "10 deg", delay = "5 ms", noise = "0.5 deg" }, timeout = "0.6 s"
// `until` holds exactly one trigger key: elapsed (time), pitch_above,
// pitch_below (angle), pitch_rate_above, pitch_rate_below (angular speed),
// range_below, encoder_distance (length) or contact = "front_touchdown" |
// "rear_touchdown" | "front_liftoff" | "rear_liftoff"; delay (time, 0) and
// noise (the trigger's unit, contact: time; 0) are optional.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/drive_phases.hpp"
#include "io/toml_reader.hpp"

namespace stepsynth {

/// Reads the node of profile.phases; errors name profile.phases[i].<key> at its line.
std::vector<DrivePhase> ReadDrivePhases(const Locator& loc, const toml::node& phases);
/// The TOML value text of profile.phases (an inline array of inline tables) that
/// reads back to exactly `phases`; "" if there are none.
std::string DrivePhasesToToml(const std::vector<DrivePhase>& phases);
/// The same as JSON (the result's scenario echo).
nlohmann::json DrivePhasesToJson(const std::vector<DrivePhase>& phases);

}  // namespace stepsynth
