// The unit system stepsynth prints in: that of the input files, or the one
// `--units si|imperial` names. JSON output is SI whatever the system.
//
// THE RULE (docs/usage.md "Units of the output"): a quantity written with a
// unit tells its file's system ("20 cm", "2.5 kg": SI; "6.75 in", "4 lb":
// imperial; plain numbers, angles, times and "0.7 g" say nothing). The files
// a command reads (a problem file with its base scenario, a designs file
// with every file it names) are imperial when more of their quantities are
// written in imperial units than in SI ones, SI otherwise (also when none
// says).
//
// WHAT EACH SYSTEM PRINTS: SI prints lengths in mm and masses in kg.
// Imperial prints lengths in inches and masses in pounds, as the thesis's
// files write them; stiffness (N/m), speeds (m/s), accelerations (m/s^2, g),
// angles (deg) and times (s) are printed alike in both, as the thesis writes
// them too.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "io/units.hpp"

namespace stepsynth {

/// "si" or "imperial" (the `--units` spellings).
const char* ToString(UnitSystem u);
/// Parses a `--units` value; nullopt for anything but "si" and "imperial".
std::optional<UnitSystem> ParseUnitSystem(std::string_view name);

/// How many quantities of each system a parsed file writes (every string
/// value, in tables and arrays at any depth).
struct UnitHints {
  int si = 0;
  int imperial = 0;
  UnitHints& operator+=(const UnitHints& o) { si += o.si; imperial += o.imperial; return *this; }
};
UnitHints CountUnitHints(const toml::table& file);

/// The system of these files by THE RULE above. A file that cannot be read or
/// parsed counts nothing (its loader reports what is wrong with it).
UnitSystem DetectUnitSystem(const std::vector<std::filesystem::path>& files);

/// A length as printed: "298.50 mm" or "11.752 in"; `sign`: always a sign
/// (margins, clearances: "+5.23 mm").
std::string ShowLength(double m, UnitSystem u, bool sign = false);
/// A mass as printed: "1.200 kg" or "2.646 lb".
std::string ShowMass(double kg, UnitSystem u);
/// The printed unit of lengths ("mm", "in") and masses ("kg", "lb"), and a
/// value in it, for table columns.
const char* LengthUnit(UnitSystem u);
double LengthIn(double m, UnitSystem u);
const char* MassUnit(UnitSystem u);
double MassIn(double kg, UnitSystem u);

}  // namespace stepsynth
