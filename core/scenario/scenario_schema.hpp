// The one table of scenario-file keys: for every key its member of Scenario
// (accessor functions, resolved once; no string search when a value is read
// or written), its dimension and SI unit, its default, its allowed range and a
// doc line. The TOML reader and writer (scenario_toml.cpp), Validate()
// (scenario.cpp), the problem files' design variables (problems/design_space),
// the report's unit table and the README's scenario reference are built from
// it or checked against it by tests (tests/core/scenario/scenario_schema_test.cpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "io/units.hpp"

namespace stepsynth {

enum class FieldKind {
  kString,            ///< `name`
  kQuantity,          ///< a double with a dimension
  kOptionalQuantity,  ///< std::optional<double>: unset = a derived default
  kPair,              ///< [quantity, quantity], e.g. robot.cog; errors name key[0] / key[1]
  kBool,
  kInteger,           ///< int or long member, read without wrapping
  kEnum,              ///< written as its ToString() name
  kKnots,             ///< profile.knots
  kTemplate,          ///< a profile template key (read into the knots; not stored)
  kPhases,            ///< profile.phases (core/scenario/drive_phases_toml.hpp)
};

/// Allowed values of a number: [min, max] with open or closed ends. `text`,
/// when set, is the whole requirement as printed (e.g. "(0, pi/2] rad").
struct FieldRange {
  double min = -1e300, max = 1e300;
  bool min_open = false, max_open = false;
  const char* text = nullptr;
  bool Contains(double v) const {
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
};

struct FieldSpec {
  std::string_view key;        ///< "slider.height"
  FieldKind kind = FieldKind::kQuantity;
  Dimension dimension = Dimension::kDimensionless;
  const char* default_text = "";  ///< as the README shows it ("required" if there is none)
  const char* doc = "";        ///< one line
  FieldRange range;            ///< numbers only (each element of a pair)
  bool required = false;
  const char* unit = nullptr;  ///< display unit when the dimension has none that fits ("Hz")

  // Member access: the ones matching `kind` are set, each to write the
  // member and (read_*) to read it from a const Scenario.
  double* (*number)(Scenario&) = nullptr;                 ///< kQuantity; kPair element 0
  double* (*second)(Scenario&) = nullptr;                 ///< kPair element 1
  std::optional<double>* (*optional)(Scenario&) = nullptr;
  bool* (*flag)(Scenario&) = nullptr;
  std::string* (*text)(Scenario&) = nullptr;
  const double* (*read_number)(const Scenario&) = nullptr;
  const double* (*read_second)(const Scenario&) = nullptr;
  const std::optional<double>* (*read_optional)(const Scenario&) = nullptr;
  const bool* (*read_flag)(const Scenario&) = nullptr;
  const std::string* (*read_text)(const Scenario&) = nullptr;
  long long (*get_integer)(const Scenario&) = nullptr;
  void (*set_integer)(Scenario&, long long) = nullptr;
  int (*get_enum)(const Scenario&) = nullptr;             ///< index into enum_names
  void (*set_enum)(Scenario&, int) = nullptr;
  std::vector<std::string> enum_names;                    ///< ToString of each value, in order

  std::string_view Section() const;  ///< "slider" ("" for `name`)
  std::string_view Name() const;     ///< "height"
  double Number(const Scenario& s) const { return *read_number(s); }
};

/// Every key, in file order (the README's order).
const std::vector<FieldSpec>& ScenarioFields();
/// The entry for "slider.height", or null. A linear search: resolve once.
const FieldSpec* FindField(std::string_view key);
/// The tables of a scenario file, in order.
const std::vector<std::string_view>& ScenarioSections();
/// The profile template's keys in [profile] ("accel", "accel_time", ...,
/// "ramp_time"), in table order: the one list of them (the entries of kind
/// kTemplate). Problem files' design variables "profile.KEY" are the same
/// keys but ramp_time (problems/design_space.hpp).
const std::vector<std::string_view>& ProfileTemplateKeys();

/// The unit the report shows for the key (report/web/format.js SCENARIO_UNITS):
/// the SI unit of its dimension, "1" for a plain number, "" for text, booleans,
/// enums and integers.
std::string DisplayUnit(const FieldSpec& field);

/// "must be > 0", "must be in [0, 1]": the requirement a value outside the range breaks.
std::string RangeRequirement(const FieldRange& range, double value, std::string_view unit);

}  // namespace stepsynth
