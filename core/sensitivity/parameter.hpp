// A numeric scenario key the sensitivities are taken with respect to: its
// name, its value in the base scenario and how a value is written into a
// scenario. The core knows no key names; commands/sensitivity_run.cpp builds
// these from the keys a problem can free (problems/design_space.hpp).
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "core/scenario/scenario.hpp"

namespace stepsynth {

struct SensitivityParameter {
  std::string key;     ///< the name the outputs' gradients use, e.g. "slider.mass"
  double value = 0.0;  ///< SI, its value in the base scenario
  /// SI, > 0: the magnitude the difference steps are relative to (|value|,
  /// or a typical size when the value is 0, e.g. a gap of 0 m).
  double scale = 1.0;
  /// Writes `value` (SI) into a copy of the base scenario; must be smooth in
  /// the value (the derivative is taken through it).
  std::function<void(Scenario&, double)> set;
  /// SI: the least value the key may take (a delay >= 0); a value within one
  /// difference step of it is differenced forward only (RunFamily).
  double lower = -std::numeric_limits<double>::infinity();
};

}  // namespace stepsynth
