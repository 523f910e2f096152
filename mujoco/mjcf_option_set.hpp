// The MuJoCo model's numerical features set by name, for experiments that
// switch them one at a time (docs/physics-crosscheck.md, "What makes the
// engines differ"): `stepsynth crosscheck --mujoco-option NAME=VALUE` and the
// Python module's crosscheck(mujoco_options={...}). The defaults stay those
// of MjcfOptions; a crosscheck echoes the options it ran with in its JSON.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mujoco/mjcf_export.hpp"

namespace stepsynth::mujoco {

/// The names SetMjcfOption accepts, with their units, in one line each
/// ("tyre_stiffness (N/m)").
std::vector<std::string> MjcfOptionNames();

/// Sets one option by name to a plain SI number (the names of MjcfOptions
/// without their unit suffix: tyre_stiffness, tyre_damping_ratio,
/// contact_impedance, timestep, noslip_iterations, impratio,
/// drive_time_constant, wheel_mass_fraction). Throws std::invalid_argument
/// naming the option and its allowed range for an unknown name, a value that
/// is not a number, or one MjcfOptions::IsValid refuses.
void SetMjcfOption(MjcfOptions& options, std::string_view name, double value);

/// "NAME=VALUE" as given on the command line; throws as SetMjcfOption, and
/// for a missing '='.
void SetMjcfOption(MjcfOptions& options, std::string_view assignment);

/// Every option SetMjcfOption knows, by its name, SI values.
nlohmann::json MjcfOptionsToJson(const MjcfOptions& options);

}  // namespace stepsynth::mujoco
