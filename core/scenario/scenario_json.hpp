#pragma once

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// The full scenario, SI numbers, same key names as the TOML file (the echo
/// written into every result).
nlohmann::json ScenarioToJson(const Scenario& scenario);

}  // namespace stepsynth
