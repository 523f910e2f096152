// Helpers of the sensitivity tests: parameters on Scenario members, the
// outputs of a result by name.
#pragma once

#include <cmath>
#include <string>

#include "core/sensitivity/trajectory_sensitivity.hpp"

namespace stepsynth::testing {

/// A parameter on a Scenario member, e.g. Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }).
inline SensitivityParameter Key(std::string name, const Scenario& sc, double* (*member)(Scenario&)) {
  Scenario copy = sc;
  const double v = *member(copy);
  return {std::move(name), v, std::abs(v) > 0 ? std::abs(v) : 1e-2, [member](Scenario& s, double x) { *member(s) = x; }};
}

/// The output `name` of a result (margins, events, end state), or null.
inline const OutputSensitivity* Output(const SensitivityResult& r, const std::string& name) {
  for (const auto* list : {&r.margins, &r.events, &r.end_state})
    for (const OutputSensitivity& o : *list)
      if (o.name == name) return &o;
  return nullptr;
}

/// The first event output whose name ends with `suffix` ("front_liftoff"), or null.
inline const OutputSensitivity* FirstEvent(const SensitivityResult& r, const std::string& suffix) {
  for (const OutputSensitivity& o : r.events)
    if (o.name.size() >= suffix.size() && o.name.compare(o.name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return &o;
  return nullptr;
}

}  // namespace stepsynth::testing
