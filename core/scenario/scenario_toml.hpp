// Scenario files in TOML (the README's "Scenario reference" lists every key).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// Reads and validates a scenario file. Throws std::invalid_argument (bad
/// content: the message names the key, the value and the allowed range) or
/// std::runtime_error (the file cannot be read or is not TOML).
Scenario LoadScenarioToml(const std::filesystem::path& path);
/// Same, from text; `source` names it in messages.
Scenario ParseScenarioToml(std::string_view text, std::string_view source = "<string>");
/// Same, from a parsed document (nodes without a source region, e.g. inserted
/// by a caller, are named by `source` alone in messages).
Scenario ReadScenarioTable(const toml::table& root, std::string_view source);
/// A TOML text that ParseScenarioToml reads back to an equal scenario (SI numbers).
std::string ScenarioToToml(const Scenario& scenario);

}  // namespace stepsynth
