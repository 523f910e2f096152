#include "problems/corner_margin.hpp"

#include <algorithm>
#include <cmath>

namespace stepsynth::problems {
namespace {

/// The wheel's score (see the header): `front` selects the front wheel
/// (centre at x + L cos theta), else the rear one (x).
double WheelScore(const Result& r, const Scenario& sc, bool front) {
  const double L = sc.robot.wheelbase_m;
  auto clearance = [&](const Sample& s) { return front ? s.front_clearance_m : s.rear_clearance_m; };
  auto centre_x = [&](const Sample& s) { return front ? s.x_m + L * std::cos(s.theta_rad) : s.x_m; };
  bool touched = false;
  double travel = 0.0;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    if (!(clearance(r.trajectory[i]) <= kCornerTouch_m)) continue;
    touched = true;
    if (i > 0 && clearance(r.trajectory[i - 1]) <= kCornerTouch_m)
      travel += std::abs(centre_x(r.trajectory[i]) - centre_x(r.trajectory[i - 1]));
  }
  if (touched) return -kCornerTravelWeight * travel;
  return front ? r.margins.front_clearance_m : r.margins.rear_clearance_m;
}

}  // namespace

double CornerAwareClimbMargin(const Result& r, const Scenario& sc) {
  if (r.trajectory.empty()) return r.margins.climb_margin_m;
  return std::min(WheelScore(r, sc, true), WheelScore(r, sc, false));
}

}  // namespace stepsynth::problems
