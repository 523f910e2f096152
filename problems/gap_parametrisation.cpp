#include "problems/gap_parametrisation.hpp"

#include <algorithm>
#include <cmath>

#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth::problems {

FrontLandingProbe ProbeFrontLanding(const Scenario& scenario) {
  Scenario flat = scenario;
  const double H = scenario.step.height_m, L = scenario.robot.wheelbase_m;
  flat.step.height_m = 0.0;
  flat.simulation.sample_rate_hz = std::max(flat.simulation.sample_rate_hz, 200.0);
  const Result r = Simulate(flat);
  FrontLandingProbe p;
  if (r.trajectory.empty()) return p;
  const Sample& first = r.trajectory.front();
  auto axle_x = [&](const Sample& s) { return s.x_m + L * std::cos(s.theta_rad); };
  auto rise = [&](const Sample& s) { return (s.z_m - first.z_m) + L * (std::sin(s.theta_rad) - std::sin(first.theta_rad)); };
  std::size_t top = 0;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i)
    if (rise(r.trajectory[i]) > rise(r.trajectory[top])) top = i;
  p.travel_m = axle_x(r.trajectory[top]) - axle_x(first);
  if (!(rise(r.trajectory[top]) >= H)) return p;
  for (std::size_t i = top + 1; i < r.trajectory.size(); ++i) {
    const Sample &a = r.trajectory[i - 1], &b = r.trajectory[i];
    if (rise(b) >= H) continue;
    const double w = (rise(a) - H) / std::max(rise(a) - rise(b), 1e-12);  // linear between the samples
    p.rises = true;
    p.travel_m = (1 - w) * axle_x(a) + w * axle_x(b) - axle_x(first);
    return p;
  }
  return p;  // still above H at the end of the run
}

double GapForLanding(const Scenario& scenario, double landing_m) {
  return ProbeFrontLanding(scenario).travel_m - scenario.robot.wheel_radius_m - landing_m;
}

}  // namespace stepsynth::problems
