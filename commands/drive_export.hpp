// `stepsynth export-profile`: the drive command of a scenario as a motor
// controller can play it, from one simulated run with today's ideal drive
// (robot.traction = "rolling": the driven axles follow the profile).
//
// Rows are at the run's trajectory samples (every 1 / rate s from 0 to the
// run's end) and at every knot of the executed profile (the scenario's, or for
// a triggered profile the clock-timed one the run executed,
// core/sim/phase_replay.hpp), so that linear interpolation between rows is the
// profile exactly and the acceleration column integrates (trapezoids) to the
// speed column. Columns, SI:
//   t [s]; accel [m/s^2] = a(t); speed [m/s] = start_speed + integral of a
//   (the commanded ground speed of the driven axles);
//   per driven axle (rear, front): wheel speed [rad/s] = speed / wheel_radius,
//   the same in rpm, and torque [N m] = that axle's traction x wheel_radius,
//   the traction linearly interpolated from the run's samples. With both
//   axles driven the run's traction is split between them by the rigid
//   model's rule, equal friction utilisation (traction in proportion to the
//   normal loads; core/model/phase_dynamics.cpp). No wheel or motor inertia:
//   the torque is what the ground must receive (issue "A real drivetrain"
//   will add the motor model).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/profile.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/result.hpp"

namespace stepsynth::commands {

struct DriveCommand {
  std::string scenario_name;
  double wheel_radius_m = 0.0;
  bool rear_driven = false, front_driven = false;
  std::vector<std::string> columns;          ///< the CSV header, in order
  std::vector<std::vector<double>> rows;     ///< each of columns.size() values
  AccelerationProfile profile;               ///< the executed profile (clock-timed)
  nlohmann::json phases;                     ///< triggered profiles: phases, triggers and switch times; else null
  std::string outcome;                       ///< the run's outcome (the command is the same whatever it is)
  double end_time_s = 0.0;
};

/// Simulates `scenario` with trajectory samples at `rate_hz` (> 0) and builds
/// the command. Throws std::invalid_argument for robot.traction = "slip"
/// (the drive then does not follow the profile) or a rate out of (0, 1e6].
DriveCommand ExportDriveCommand(const Scenario& scenario, double rate_hz);

/// The rows as CSV: a header line, then numbers in the shortest form that reads back exactly.
std::string DriveCommandCsv(const DriveCommand& command);

/// The rows as a C99 header for firmware: `static const float NAME_<column>[N]`
/// arrays (or double with `use_double`), `NAME_ROWS`, and the column units in
/// comments; `name` must be a C identifier (checked: std::invalid_argument).
std::string DriveCommandCHeader(const DriveCommand& command, const std::string& name, bool use_double);

}  // namespace stepsynth::commands
