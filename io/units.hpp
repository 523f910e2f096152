// Quantities with units in scenario files. A quantity is either a plain number,
// already SI, or a string "<number> <unit>" ("6.75 in", "1.69 lb", "80 deg",
// "0.5 g"). The dimension of the key decides which units are allowed; every
// result is SI (m, kg, rad, N/m, N s/m, m/s, m/s^2, s, kg m^2, rad/s, N m).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stepsynth {

enum class Dimension {
  kLength,         ///< m
  kMass,           ///< kg
  kAngle,          ///< rad
  kStiffness,      ///< N/m
  kDamping,        ///< N s/m
  kSpeed,          ///< m/s
  kAcceleration,   ///< m/s^2
  kTime,           ///< s
  kInertia,        ///< kg m^2
  kAngularSpeed,   ///< rad/s
  kTorque,         ///< N m
  kDimensionless,  ///< plain number
};

/// Standard gravity, m/s^2 (the unit "g" of an acceleration).
inline constexpr double kStandardGravity = 9.80665;
/// The international inch and pound, in m and kg (the imperial units' bases).
inline constexpr double kInch = 0.0254;
inline constexpr double kPound = 0.45359237;

/// "length", "mass", ... (for messages).
const char* ToString(Dimension d);
/// The SI unit of the dimension as written in files ("m", "N s/m"; "" for dimensionless).
const char* SiUnit(Dimension d);
/// The unit spellings accepted for the dimension, in the form shown in messages.
std::vector<std::string> AllowedUnits(Dimension d);
/// "m, cm, mm, in, ft" (for messages).
std::string AllowedUnitsList(Dimension d);

/// Parses "<number> <unit>" (space optional, "N s/m" = "N*s/m" = "Ns/m") into SI.
/// A dimensionless quantity may be a bare number in a string. Throws
/// std::invalid_argument naming `key` (and listing the allowed units) if the
/// text is not a number, the unit is missing or of another dimension, or the
/// value is not finite.
double ParseQuantity(std::string_view text, Dimension dim, std::string_view key);

/// The two systems stepsynth prints in (io/unit_system.hpp says how).
enum class UnitSystem {
  kSi,        ///< m, kg, N/m, m/s, m/s^2
  kImperial,  ///< the thesis's files: lengths in inches, masses in pounds, the rest SI
};

/// The system the unit of a quantity string belongs to ("20 cm": SI, "6.75
/// in": imperial); nullopt for a plain number, a unit used alike in both
/// (deg, s, rpm, "0.7 g") or text that is no quantity.
std::optional<UnitSystem> UnitSystemOf(std::string_view quantity);

/// Returns `value` (already SI) if finite, else throws std::invalid_argument
/// naming `key`.
double CheckFinite(double value, std::string_view key);

}  // namespace stepsynth
