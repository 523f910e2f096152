// Reading the scenario file a command was given: every failure is the user's
// input (exit 2), named by the file.
#pragma once

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "cli/command.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::cli {

/// LoadScenarioToml, with a bad or unreadable file as an InputError that
/// names the file once.
inline Scenario LoadScenarioInput(const std::string& path) {
  auto named = [&](const char* what) {
    const std::string message = what;
    return message.find(path) == std::string::npos ? fmt::format("{}: {}", path, message) : message;
  };
  try {
    return LoadScenarioToml(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(named(e.what()));
  } catch (const std::runtime_error& e) {
    throw InputError(named(e.what()));
  }
}

}  // namespace stepsynth::cli
