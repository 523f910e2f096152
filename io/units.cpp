#include "io/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace stepsynth {
namespace {

/// The family a unit belongs to, for telling what system a file is written
/// in (UnitSystemOf): angles, times and g are written alike in both.
enum class Family { kMetric, kImperial, kEither };

struct UnitDef {
  Dimension dim;
  const char* shown;   ///< spelling in messages
  const char* packed;  ///< spelling with spaces and '*' removed, as matched
  double to_si;        ///< SI value of one unit
  Family family = Family::kEither;
};

constexpr double kFoot = 0.3048;
constexpr double kOunce = kPound / 16.0;
constexpr double kPoundForce = kPound * kStandardGravity;
constexpr double kPi = 3.14159265358979323846;

// The first unit of each dimension is its SI unit.
constexpr std::array kUnits = {
    UnitDef{Dimension::kLength, "m", "m", 1.0, Family::kMetric},
    UnitDef{Dimension::kLength, "cm", "cm", 0.01, Family::kMetric},
    UnitDef{Dimension::kLength, "mm", "mm", 0.001, Family::kMetric},
    UnitDef{Dimension::kLength, "in", "in", kInch, Family::kImperial},
    UnitDef{Dimension::kLength, "ft", "ft", kFoot, Family::kImperial},
    UnitDef{Dimension::kMass, "kg", "kg", 1.0, Family::kMetric},
    UnitDef{Dimension::kMass, "g", "g", 0.001, Family::kMetric},
    UnitDef{Dimension::kMass, "lb", "lb", kPound, Family::kImperial},
    UnitDef{Dimension::kMass, "oz", "oz", kOunce, Family::kImperial},
    UnitDef{Dimension::kAngle, "rad", "rad", 1.0},
    UnitDef{Dimension::kAngle, "deg", "deg", kPi / 180.0},
    UnitDef{Dimension::kStiffness, "N/m", "N/m", 1.0, Family::kMetric},
    UnitDef{Dimension::kStiffness, "N/mm", "N/mm", 1000.0, Family::kMetric},
    UnitDef{Dimension::kStiffness, "lbf/in", "lbf/in", kPoundForce / kInch, Family::kImperial},
    UnitDef{Dimension::kDamping, "N s/m", "Ns/m", 1.0, Family::kMetric},
    UnitDef{Dimension::kDamping, "kg/s", "kg/s", 1.0, Family::kMetric},
    UnitDef{Dimension::kSpeed, "m/s", "m/s", 1.0, Family::kMetric},
    UnitDef{Dimension::kSpeed, "cm/s", "cm/s", 0.01, Family::kMetric},
    UnitDef{Dimension::kSpeed, "mm/s", "mm/s", 0.001, Family::kMetric},
    UnitDef{Dimension::kSpeed, "in/s", "in/s", kInch, Family::kImperial},
    UnitDef{Dimension::kSpeed, "ft/s", "ft/s", kFoot, Family::kImperial},
    UnitDef{Dimension::kSpeed, "km/h", "km/h", 1000.0 / 3600.0, Family::kMetric},
    UnitDef{Dimension::kAcceleration, "m/s^2", "m/s^2", 1.0, Family::kMetric},
    UnitDef{Dimension::kAcceleration, "m/s2", "m/s2", 1.0, Family::kMetric},
    UnitDef{Dimension::kAcceleration, "cm/s^2", "cm/s^2", 0.01, Family::kMetric},
    UnitDef{Dimension::kAcceleration, "in/s^2", "in/s^2", kInch, Family::kImperial},
    UnitDef{Dimension::kAcceleration, "ft/s^2", "ft/s^2", kFoot, Family::kImperial},
    UnitDef{Dimension::kAcceleration, "g", "g", kStandardGravity},
    UnitDef{Dimension::kTime, "s", "s", 1.0},
    UnitDef{Dimension::kTime, "ms", "ms", 0.001},
    UnitDef{Dimension::kInertia, "kg m^2", "kgm^2", 1.0, Family::kMetric},
    UnitDef{Dimension::kInertia, "kg m2", "kgm2", 1.0, Family::kMetric},
    UnitDef{Dimension::kInertia, "g cm^2", "gcm^2", 1e-7, Family::kMetric},
    UnitDef{Dimension::kInertia, "lb in^2", "lbin^2", kPound * kInch * kInch, Family::kImperial},
    UnitDef{Dimension::kAngularSpeed, "rad/s", "rad/s", 1.0},
    UnitDef{Dimension::kAngularSpeed, "deg/s", "deg/s", kPi / 180.0},
    UnitDef{Dimension::kAngularSpeed, "rpm", "rpm", 2.0 * kPi / 60.0},
    UnitDef{Dimension::kTorque, "N m", "Nm", 1.0},
    UnitDef{Dimension::kTorque, "mN m", "mNm", 0.001},
    UnitDef{Dimension::kTorque, "N cm", "Ncm", 0.01},
    UnitDef{Dimension::kTorque, "oz in", "ozin", kOunce * kStandardGravity * kInch},  // ounce-force inch
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

/// The words of a unit, split at spaces and '*' ("N*s/m" -> N, s/m).
std::vector<std::string> Words(std::string_view unit) {
  std::vector<std::string> out(1);
  for (char c : unit) {
    if (IsSpace(c) || c == '*') {
      if (!out.back().empty()) out.emplace_back();
    } else {
      out.back().push_back(c);
    }
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

std::string Joined(const std::vector<std::string>& words, std::string_view separator) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : std::string(separator)) + w;
  return out;
}

/// A unit is one token: written packed ("Ns/m", "mm") or split exactly where
/// its spelling has a space or '*' ("N s/m", "kg m^2"); "m m" is not "mm".
bool Spells(const std::vector<std::string>& words, const UnitDef& u) {
  if (Joined(words, "") != u.packed) return false;
  return words.size() == 1 || Joined(words, " ") == u.shown;
}

}  // namespace

const char* ToString(Dimension d) {
  switch (d) {
    case Dimension::kLength: return "length";
    case Dimension::kMass: return "mass";
    case Dimension::kAngle: return "angle";
    case Dimension::kStiffness: return "stiffness";
    case Dimension::kDamping: return "damping";
    case Dimension::kSpeed: return "speed";
    case Dimension::kAcceleration: return "acceleration";
    case Dimension::kTime: return "time";
    case Dimension::kInertia: return "inertia";
    case Dimension::kAngularSpeed: return "angular speed";
    case Dimension::kTorque: return "torque";
    case Dimension::kDimensionless: return "dimensionless number";
  }
  return "?";
}

const char* SiUnit(Dimension d) {
  for (const UnitDef& u : kUnits) {
    if (u.dim == d) return u.shown;
  }
  return "";
}

std::vector<std::string> AllowedUnits(Dimension d) {
  std::vector<std::string> out;
  for (const UnitDef& u : kUnits) {
    if (u.dim == d) out.emplace_back(u.shown);
  }
  return out;
}

std::string AllowedUnitsList(Dimension d) {
  if (d == Dimension::kDimensionless) return "none (a plain number)";
  std::string out;
  for (const std::string& u : AllowedUnits(d)) {
    if (!out.empty()) out += ", ";
    out += u;
  }
  return out;
}

double CheckFinite(double value, std::string_view key) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("{} = {}: must be a finite number", key, value));
  }
  return value;
}

double ParseQuantity(std::string_view text, Dimension dim, std::string_view key) {
  const std::string_view s = Trim(text);
  auto fail = [&](std::string_view why) -> std::invalid_argument {
    return std::invalid_argument(fmt::format("{} = \"{}\": {}; expected a {} as \"<number> <unit>\" "
                                             "with unit one of: {} (or a plain number in {})",
                                             key, text, why, ToString(dim), AllowedUnitsList(dim),
                                             dim == Dimension::kDimensionless ? "SI" : SiUnit(dim)));
  };
  // std::from_chars takes no leading '+'.
  std::string_view number_text = s;
  if (!number_text.empty() && number_text.front() == '+') number_text.remove_prefix(1);
  double value = 0.0;
  const char* first = number_text.data();
  const char* last = number_text.data() + number_text.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) throw fail("the number is out of range");
  if (ec != std::errc() || end == first) throw fail("not a number");
  if (!std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{} = \"{}\": must be a finite number", key, text));
  }
  const std::string_view unit = Trim(std::string_view(end, static_cast<size_t>(last - end)));
  if (unit.empty()) {
    if (dim == Dimension::kDimensionless) return value;
    throw fail("missing unit");
  }
  const std::vector<std::string> words = Words(unit);
  bool known_elsewhere = false;
  bool split_wrongly = false;
  for (const UnitDef& u : kUnits) {
    if (Joined(words, "") == u.packed && !Spells(words, u)) split_wrongly = true;
    if (!Spells(words, u)) continue;
    if (u.dim == dim) return value * u.to_si;
    known_elsewhere = true;
  }
  if (known_elsewhere) {
    throw fail(fmt::format("unit \"{}\" is not a unit of {}", unit, ToString(dim)));
  }
  if (split_wrongly) throw fail(fmt::format("unit \"{}\" is split by a space (a unit is one token)", unit));
  throw fail(fmt::format("unknown unit \"{}\"", unit));
}

std::optional<UnitSystem> UnitSystemOf(std::string_view quantity) {
  std::string_view s = Trim(quantity);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data()) return std::nullopt;
  const std::vector<std::string> words = Words(Trim(std::string_view(end, static_cast<size_t>(s.data() + s.size() - end))));
  if (words.empty()) return std::nullopt;
  // A spelling of two dimensions ("g": a mass and an acceleration) counts
  // only if both are of one family; "0.7 g" is said in either system.
  std::optional<Family> family;
  for (const UnitDef& u : kUnits) {
    if (!Spells(words, u)) continue;
    if (family && *family != u.family) return std::nullopt;
    family = u.family;
  }
  if (!family || *family == Family::kEither) return std::nullopt;
  return *family == Family::kImperial ? UnitSystem::kImperial : UnitSystem::kSi;
}

}  // namespace stepsynth
