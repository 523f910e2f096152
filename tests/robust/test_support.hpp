// Shared inputs of the robust/ tests.
#pragma once

#include <string>

#include "core/scenario/scenario_toml.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust::testing {

inline Scenario ClimbingExample() {
  return LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
}

/// One uniform input.
inline UncertainInput Uniform(Target t, double lower, double upper, Mode mode = Mode::kOffset) {
  UncertainInput in;
  in.target = t;
  in.distribution.kind = Distribution::Kind::kUniform;
  in.distribution.lower = lower;
  in.distribution.upper = upper;
  in.mode = mode;
  return in;
}

}  // namespace stepsynth::robust::testing
