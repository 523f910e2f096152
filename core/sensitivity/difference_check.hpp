// The check of a sensitivity result against central differences of whole
// simulations (Ceres's GradientChecker for the hybrid run): at two relative
// steps, only where both sides of both steps keep the nominal event sequence
// (a sequence change is reported, never differenced). `stepsynth
// sensitivities --check` and the sensitivity tests use it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/sensitivity/trajectory_sensitivity.hpp"

namespace stepsynth {

/// SI per SI: derivatives below this are judged absolutely (the difference of
/// two whole runs at the default tolerances is not more precise; e.g. 1e-6 m
/// of clearance per m of gap).
inline constexpr double kAbsoluteFloor = 1e-6;

struct DifferenceCheck {
  std::string output, key;
  double gradient = 0.0;             ///< the replay's
  std::optional<double> difference;  ///< central difference at rel_step / 2; none: the sequence changed
  double spread = 0.0;               ///< |difference at rel_step - at rel_step / 2|
  /// Both steps keep the sequence and agree to 1e-3 relative (or
  /// kAbsoluteFloor): the difference is converged enough to judge the gradient by.
  bool stable = false;
  /// |gradient - difference| / |difference| where |difference| >= 100
  /// kAbsoluteFloor (a relative error means something there), else NaN.
  double RelativeError() const;
  /// |gradient - difference| <= rel_tol |difference| + abs_tol + 10 spread:
  /// relative where the derivative is large, absolute near 0 and within the
  /// difference's own noise.
  bool Agrees(double rel_tol, double abs_tol = kAbsoluteFloor) const;
};

/// The value of a named output ("climb_margin", "event.3.front_liftoff",
/// "end.theta", "end_time") in `result`, or none if the run has no such
/// output (the end state's z_dot and dissipated energy are not sampled).
std::optional<double> OutputValue(const Result& result, const std::string& name);

/// Every known output of `sensitivities` against central differences, per
/// parameter, at relative steps rel_step and rel_step / 2 of parameter.scale.
std::vector<DifferenceCheck> CheckAgainstDifferences(const Scenario& scenario,
                                                     const std::vector<SensitivityParameter>& parameters,
                                                     const SensitivityResult& sensitivities, double rel_step);

}  // namespace stepsynth
