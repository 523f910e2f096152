#include "commands/output_units.hpp"

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "io/unit_system.hpp"

namespace stepsynth::commands {

UnitSystem OutputUnits(const std::optional<std::string>& flag, const std::vector<std::filesystem::path>& inputs) {
  if (!flag) return DetectUnitSystem(inputs);
  if (const std::optional<UnitSystem> u = ParseUnitSystem(*flag)) return *u;
  throw InputError(fmt::format("--units {}: must be si or imperial", *flag));
}

}  // namespace stepsynth::commands
