// When a climb is over: `climbed` means at rest on the step top (MODEL.md
// "TOP"), not merely "both wheels reached it". A robot that reaches
// the top while its slider still swings, or while the profile still drives,
// can pitch up again and tip over; the run goes on until the robot is at rest
// or the run's duration ends.
#pragma once

#include <string>

#include "core/model/phase.hpp"
#include "core/scenario/profile.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// True if the profile commands no acceleration at t or at any time after it.
bool DriveFinished(const AccelerationProfile& profile, double t);

/// The slider's remaining swing about its static equilibrium on a rail
/// pitched by theta: sqrt((delta - delta_eq)^2 + delta_dot^2 m / k), with
/// delta_eq = m g sin(theta + phi) / k (m), phi = slider.inclination. Without a spring (k = 0) there is no
/// equilibrium to swing about: the swing is 0 and only |delta_dot| counts.
double SliderSwing(const Slider& slider, double theta, double delta, double delta_dot);

struct RestCheck {
  bool at_rest = false;
  std::string unmet;  ///< the first condition not met, in words ("" when at rest)
};

/// The rest conditions, in order: both wheels on the top, the drive finished
/// (`drive_finished`: DriveFinished(), or a brake holding the robot with no
/// forward drive left), |theta|, |theta_dot|, |delta_dot| and the slider's
/// swing below the thresholds of SimulationOptions (rest_*). Angles in rad.
RestCheck CheckAtRest(const Scenario& scenario, const Phase& phase, bool drive_finished, double theta,
                      double theta_dot, double delta, double delta_dot);

/// A wheel wedged in the step's foot (core/model/foot_contact.hpp) at rest:
/// the drive finished (as for CheckAtRest), |theta_dot|, |delta_dot| and the
/// slider's swing within the rest_* thresholds; the pitch is the wedge's, so
/// |theta| is not a condition.
bool WedgedAtRest(const Scenario& scenario, bool drive_finished, double theta, double theta_dot, double delta,
                  double delta_dot);

/// The arguments of one CheckAtRest, kept so that the words of an unmet
/// condition are written only when a result needs them, not at every step.
struct RestQuery {
  Phase phase;
  bool drive_finished = false;
  double theta = 0.0, theta_dot = 0.0, delta = 0.0, delta_dot = 0.0;  ///< rad, rad/s, m, m/s
};
/// CheckAtRest of the query; `describe` false leaves `unmet` empty (same `at_rest`).
RestCheck CheckAtRest(const Scenario& scenario, const RestQuery& query, bool describe = true);

}  // namespace stepsynth
