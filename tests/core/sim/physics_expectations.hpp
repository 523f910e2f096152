// Closed-form physics the simulator tests compare against, shared by
// tests/core/sim/hybrid_simulator_test.cpp and the per-integrator
// tests/core/integrator_physics_test.cpp.
#pragma once

#include <vector>

#include "core/sim/result.hpp"
#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::testing {

/// The mean period between upward zero crossings of delta (interpolated
/// linearly between samples), s; 0 with fewer than 2 crossings. `crossings`
/// (optional) receives their count.
inline double SliderPeriodFromZeroCrossings(const Result& r, std::size_t* crossings = nullptr) {
  std::vector<double> up;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const Sample &a = r.trajectory[i - 1], &b = r.trajectory[i];
    if (a.delta_m < 0.0 && b.delta_m >= 0.0) up.push_back(a.t_s + (b.t_s - a.t_s) * (-a.delta_m) / (b.delta_m - a.delta_m));
  }
  if (crossings) *crossings = up.size();
  return up.size() < 2 ? 0.0 : (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

/// The classic wheelie threshold of a rigid robot with the slider locked at
/// rest: a >= g x_cg / (z_cg + r), measured from the rear contact point, m/s^2.
inline double ClassicWheelieThreshold(const Scenario& sc) {
  const double M = sc.robot.mass_kg, m = sc.slider.mass_kg;
  const double x_cg = (M * sc.robot.cog_x_m + m * sc.slider.rest_m) / (M + m);
  const double z_cg = (M * sc.robot.cog_y_m + m * sc.slider.height_m) / (M + m);
  return kGravity * x_cg / (z_cg + sc.robot.wheel_radius_m);
}

}  // namespace stepsynth::testing
