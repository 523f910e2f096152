#include "commands/scenario_overrides.hpp"

#include <array>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "io/toml_reader.hpp"

namespace stepsynth::commands {

namespace {

/// The CLI's `simulate` options and the keys they override (README table).
constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kOptionKeys = {{
    {"rate", "simulation.sample_rate"},
    {"model", "simulation.model"},
    {"integrator", "simulation.integrator"},
    {"dt", "simulation.dt"},
    {"rtol", "simulation.rtol"},
    {"atol", "simulation.atol"},
    {"duration", "simulation.duration"},
}};

}  // namespace

std::string OverrideKey(std::string_view name) {
  if (name == "name" || name.find('.') != std::string_view::npos) return std::string(name);
  for (const auto& [option, key] : kOptionKeys) {
    if (name == option) return std::string(key);
  }
  std::string list;
  for (const auto& [option, key] : kOptionKeys) list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", option, key);
  throw InputError(fmt::format("override {}: unknown; give a scenario key such as slider.mass, or one of {}",
                               ShownText(name), list));
}

void ApplyOverrides(toml::table& root, const toml::table& overrides) {
  for (auto&& [name, value] : overrides) {
    const std::string key = OverrideKey(name.str());
    toml::table* table = &root;
    std::string_view rest = key;
    for (std::size_t dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      const std::string part(rest.substr(0, dot));
      rest.remove_prefix(dot + 1);
      toml::node* existing = table->get(part);
      if (existing == nullptr) {
        table->insert_or_assign(part, toml::table{});
        table = table->get_as<toml::table>(part);
      } else if (existing->is_table()) {
        table = existing->as_table();
      } else {
        throw InputError(fmt::format("override {}: {} is not a table in the scenario", key, part));
      }
    }
    const std::string leaf(rest);
    value.visit([&](const auto& v) { table->insert_or_assign(leaf, v); });
  }
}

Scenario LoadScenarioWithOverrides(const std::string& path, const toml::table& overrides) {
  auto named = [&](const char* what) {
    const std::string m = what;
    return m.find(path) == std::string::npos ? fmt::format("{}: {}", path, m) : m;
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(fmt::format("cannot read scenario file '{}': no such file", path));
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(fmt::format("cannot read scenario file '{}': it is a directory", path));
  }
  toml::table root;
  try {
    root = ParseTomlText(ReadInputFile(path, "scenario file"), path);
  } catch (const std::runtime_error& e) {
    throw InputError(named(e.what()));
  }
  if (overrides.empty()) {
    try {
      return ReadScenarioTable(root, path);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(named(e.what()));
    }
  }
  return ScenarioFromDocument(std::move(root), path, overrides);
}

Scenario ScenarioFromDocument(toml::table root, std::string_view source, const toml::table& overrides) {
  ApplyOverrides(root, overrides);
  return ReadScenarioTable(root, source);
}

}  // namespace stepsynth::commands
