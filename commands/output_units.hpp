// Which unit system a command prints in: the one `--units si|imperial` names,
// else that of the files it reads (io/unit_system.hpp, THE RULE).
// The CLI and the Python module (units= keyword) both decide through this.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/units.hpp"

namespace stepsynth::commands {

/// `flag` ("si" or "imperial"; unset: detect from `inputs`). Throws
/// InputError for any other value.
UnitSystem OutputUnits(const std::optional<std::string>& flag, const std::vector<std::filesystem::path>& inputs);

}  // namespace stepsynth::commands
