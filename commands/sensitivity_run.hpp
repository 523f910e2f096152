// The work of `stepsynth sensitivities` after the scenario is read: which
// keys a scenario can be differentiated by (the keys a problem can free:
// problems/design_space.hpp, the template profile's levels and times, a
// phased profile's levels, thresholds and delays, and any other numeric
// scenario key), the sensitivities (core/sensitivity/), their JSON and the
// ranked table it prints, and the check against central differences of
// whole simulations (--check) that docs/sensitivities.md's figures come from.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sensitivity/difference_check.hpp"
#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::commands {

/// One key a scenario can be differentiated by.
struct SensitivityKey {
  SensitivityParameter parameter;
  const char* unit = "";   ///< its SI unit ("m", "kg", "m/s^2", ...)
  double range = 0.0;      ///< SI, > 0: the width the ranked table scales by (a problem's bounds, else 20 % of the scale)
  bool by_default = false; ///< differentiated when --wrt is not given
};

/// Every key `scenario` accepts, in a fixed order: the problem keys that
/// apply (KnownParameters; the profile keys only for a template-shaped
/// profile, the phase keys for a phased one) by default, then the other
/// numeric scenario keys (robot.*, slider.*, ...) on request.
std::vector<SensitivityKey> SensitivityKeysFor(const Scenario& scenario);

/// The keys `wrt` names (all the default ones if empty), with ranges from
/// `bounds` (key -> [lower, upper], a problem file's variables) where given.
/// Throws InputError for an unknown key, with a "did you mean" and the list.
std::vector<SensitivityKey> SelectSensitivityKeys(const Scenario& scenario, const std::vector<std::string>& wrt,
                                                  const std::map<std::string, std::pair<double, double>>& bounds);

struct SensitivityRun {
  std::vector<SensitivityKey> keys;
  SensitivityResult result;
  std::vector<DifferenceCheck> checks;  ///< with --check
  double seconds = 0.0;                 ///< wall time of the sensitivities (the run and the replay)
  SensitivityOptions options;           ///< what they were computed with (echoed in the JSON)
};

SensitivityRun RunSensitivities(const Scenario& scenario, std::vector<SensitivityKey> keys, bool check,
                                double check_step = 1e-5, const SensitivityOptions& options = {});

/// {"outputs": {NAME: {"value", "unit", "gradient": {KEY: d/dKEY}}}, "event_sequence": [...],
///  "keys": [...], "outcome", "warnings", "check", "options": every SensitivityOptions field,
///  "scenario": the echo}.
nlohmann::json SensitivityRunToJson(const SensitivityRun& run, const Scenario& scenario);

/// The ranked table: per margin, the keys that move it most per unit and per range.
std::string SensitivityRunText(const SensitivityRun& run, const std::string& source);

}  // namespace stepsynth::commands
