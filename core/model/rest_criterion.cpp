#include "core/model/rest_criterion.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/model/rigid_model.hpp"

namespace stepsynth {
bool DriveFinished(const AccelerationProfile& profile, double t) {
  if (profile.Acceleration(t) != 0.0) return false;
  for (const auto& k : profile.knots())
    if (k.time_s > t && k.accel_mps2 != 0.0) return false;
  return true;
}

double SliderSwing(const Slider& slider, double theta, double delta, double delta_dot) {
  if (slider.locked || slider.stiffness_npm <= 0.0) return 0.0;
  // Gravity along a rail pitched by theta + phi (phi = slider.inclination).
  const double delta_eq = slider.mass_kg * kGravity * std::sin(theta + slider.inclination_rad) / slider.stiffness_npm;
  const double offset = delta - delta_eq;
  return std::sqrt(offset * offset + delta_dot * delta_dot * slider.mass_kg / slider.stiffness_npm);
}

bool WedgedAtRest(const Scenario& sc, bool drive_finished, double theta, double theta_dot, double delta,
                  double delta_dot) {
  const SimulationOptions& o = sc.simulation;
  return drive_finished && std::abs(theta_dot) <= o.rest_pitch_rate_radps &&
         std::abs(delta_dot) <= o.rest_slider_speed_mps &&
         SliderSwing(sc.slider, theta, delta, delta_dot) <= o.rest_slider_swing_m;
}

RestCheck CheckAtRest(const Scenario& sc, const Phase& phase, bool drive_finished, double theta, double theta_dot,
                      double delta, double delta_dot) {
  return CheckAtRest(sc, RestQuery{phase, drive_finished, theta, theta_dot, delta, delta_dot});
}

RestCheck CheckAtRest(const Scenario& sc, const RestQuery& q, bool describe) {
  const SimulationOptions& o = sc.simulation;
  RestCheck out;
  auto unmet = [&](const char* words, auto... values) {
    if (describe) out.unmet = fmt::format(fmt::runtime(words), values...);
  };
  if (q.phase.rear != Surface::kTop || q.phase.front != Surface::kTop) {
    unmet("not both wheels on the step top");
  } else if (!q.drive_finished) {
    unmet("the drive profile still accelerates");
  } else if (std::abs(q.theta) > o.rest_pitch_rad) {
    unmet("|pitch| = {:.3g} rad > {:.3g} rad", std::abs(q.theta), o.rest_pitch_rad);
  } else if (std::abs(q.theta_dot) > o.rest_pitch_rate_radps) {
    unmet("|pitch rate| = {:.3g} rad/s > {:.3g} rad/s", std::abs(q.theta_dot), o.rest_pitch_rate_radps);
  } else if (std::abs(q.delta_dot) > o.rest_slider_speed_mps) {
    unmet("|slider speed| = {:.3g} m/s > {:.3g} m/s", std::abs(q.delta_dot), o.rest_slider_speed_mps);
  } else if (const double swing = SliderSwing(sc.slider, q.theta, q.delta, q.delta_dot);
             swing > o.rest_slider_swing_m) {
    unmet("slider swing = {:.3g} m > {:.3g} m", swing, o.rest_slider_swing_m);
  } else {
    out.at_rest = true;
  }
  return out;
}

}  // namespace stepsynth
