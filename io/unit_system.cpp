#include "io/unit_system.hpp"

#include <exception>

#include <fmt/format.h>

#include "io/toml_reader.hpp"

namespace stepsynth {

namespace {

void Count(const toml::node& node, UnitHints& hints) {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [key, value] : *t) Count(value, hints);
  } else if (const toml::array* a = node.as_array()) {
    for (const toml::node& value : *a) Count(value, hints);
  } else if (const auto* s = node.as_string()) {
    if (const std::optional<UnitSystem> u = UnitSystemOf(s->get())) ++(*u == UnitSystem::kImperial ? hints.imperial : hints.si);
  }
}

}  // namespace

const char* ToString(UnitSystem u) { return u == UnitSystem::kImperial ? "imperial" : "si"; }

std::optional<UnitSystem> ParseUnitSystem(std::string_view name) {
  if (name == "si") return UnitSystem::kSi;
  if (name == "imperial") return UnitSystem::kImperial;
  return std::nullopt;
}

UnitHints CountUnitHints(const toml::table& file) {
  UnitHints hints;
  Count(file, hints);
  return hints;
}

UnitSystem DetectUnitSystem(const std::vector<std::filesystem::path>& files) {
  UnitHints hints;
  for (const std::filesystem::path& path : files) {
    try {
      hints += CountUnitHints(ParseTomlText(ReadInputFile(path, "input file"), path.string()));
    } catch (const std::exception&) {
      // Not readable or not TOML: the loader that reads it says so.
    }
  }
  return hints.imperial > hints.si ? UnitSystem::kImperial : UnitSystem::kSi;
}

const char* LengthUnit(UnitSystem u) { return u == UnitSystem::kImperial ? "in" : "mm"; }
double LengthIn(double m, UnitSystem u) { return u == UnitSystem::kImperial ? m / kInch : m * 1e3; }
const char* MassUnit(UnitSystem u) { return u == UnitSystem::kImperial ? "lb" : "kg"; }
double MassIn(double kg, UnitSystem u) { return u == UnitSystem::kImperial ? kg / kPound : kg; }

std::string ShowLength(double m, UnitSystem u, bool sign) {
  // 0.01 mm and 0.001 in: the resolution the reports have always printed.
  const int digits = u == UnitSystem::kImperial ? 3 : 2;
  return sign ? fmt::format("{:+.{}f} {}", LengthIn(m, u), digits, LengthUnit(u))
              : fmt::format("{:.{}f} {}", LengthIn(m, u), digits, LengthUnit(u));
}

std::string ShowMass(double kg, UnitSystem u) { return fmt::format("{:.3f} {}", MassIn(kg, u), MassUnit(u)); }

}  // namespace stepsynth
