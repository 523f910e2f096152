// Peaks and the running minima behind the margins, written once for every
// model: theta and delta extremes (with times), the least clearance of each
// wheel to the step before the riser line, the least rail travel left.
#pragma once

#include <algorithm>
#include <limits>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

struct RunTracker {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  Peaks peaks{-kInf, 0.0, kInf, 0.0, -kInf, kInf, 0.0};
  double clearance_min[2] = {kInf, kInf};  ///< [0] rear, [1] front (m)
  double travel_min = kInf;                ///< m (negative after an end-stop impact)

  /// theta (rad) and delta (m) at time t.
  void Pose(double t, double theta, double delta) {
    if (theta > peaks.theta_max_rad) peaks.theta_max_rad = theta, peaks.theta_max_time_s = t;
    if (theta < peaks.theta_min_rad) peaks.theta_min_rad = theta, peaks.theta_min_time_s = t;
    peaks.delta_max_m = std::max(peaks.delta_max_m, delta);
    peaks.delta_min_m = std::min(peaks.delta_min_m, delta);
  }
  void Clearance(int wheel, double clearance_m) {
    clearance_min[wheel] = std::min(clearance_min[wheel], clearance_m);
  }
  void Travel(double left_m) { travel_min = std::min(travel_min, left_m); }

  /// The margins of MODEL.md from the tracked extremes (traction is the model's).
  void WriteMargins(const SimulationOptions& o, Margins& m) const {
    m.front_clearance_m = clearance_min[1];
    m.rear_clearance_m = clearance_min[0];
    m.climb_margin_m = std::min(m.front_clearance_m, m.rear_clearance_m);
    m.tip_margin_rad = o.tip_limit_rad - peaks.theta_max_rad;
    m.nose_margin_rad = o.nose_limit_rad + peaks.theta_min_rad;
    m.travel_margin_m = travel_min;
  }
};

}  // namespace stepsynth
