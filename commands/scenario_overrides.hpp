// A scenario read from a file or a ready TOML document (the Python module's
// dict) with overrides by key: `slider.mass = "300 g"`, or the CLI's option
// names for `simulate` (rate, model, integrator, dt, rtol, atol, duration,
// each meaning its simulation.* key, README "stepsynth simulate").
// Overrides are written into the document before it is read, so they are
// read, unit-converted and validated exactly as the file's own keys, and a
// bad one is reported like a bad key of the file (without a line number).
#pragma once

#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/scenario/scenario.hpp"

namespace stepsynth::commands {

/// The scenario key an override name stands for: "rate" -> "simulation.sample_rate",
/// ..., a dotted key ("slider.mass") or "name" itself. Throws InputError for
/// any other name, listing the accepted ones.
std::string OverrideKey(std::string_view name);

/// Writes every entry of `overrides` (name -> value; names as OverrideKey
/// takes them) into `root`, creating tables as needed. Throws InputError
/// when a key's table is not a table in `root`.
void ApplyOverrides(toml::table& root, const toml::table& overrides);

/// The scenario of `path` (read as LoadScenarioToml reads it) with the
/// overrides applied, read and validated. Throws InputError (unreadable file,
/// not TOML, a bad override name) or std::invalid_argument (a bad value; the
/// message names the file and the key).
Scenario LoadScenarioWithOverrides(const std::string& path, const toml::table& overrides);

/// The same from a document: `source` names it in messages ("<dict>").
Scenario ScenarioFromDocument(toml::table root, std::string_view source, const toml::table& overrides);

}  // namespace stepsynth::commands
