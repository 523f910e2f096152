// A number in a JSON output: its value, or null where it is not finite (JSON
// has no inf or NaN).
#pragma once

#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

namespace stepsynth {

/// `v` as JSON, null if it is infinite or NaN.
inline nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The same for a value that may be absent (null then too).
inline nlohmann::json FiniteOrNull(const std::optional<double>& v) { return v ? FiniteOrNull(*v) : nlohmann::json(nullptr); }

}  // namespace stepsynth
