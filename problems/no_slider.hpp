// `--no-slider`: the same design question asked of the robot without its
// slider, for "what the slider is worth" (issue 25): the slider is welded at
// rest to the body (slider.locked = true) with a negligible mass, and every
// slider.* variable leaves the design space, so the answer is the base robot
// alone with the rest of the design (profile, start speed and gap, step
// height) free.
#pragma once

#include "problems/problem_spec.hpp"

namespace stepsynth::problems {

/// The locked slider's mass as a share of robot.mass: negligible (a 4 lb
/// robot carries 1.8 g), yet ten times the least share a scenario accepts
/// (1e-4, core/scenario/scenario.cpp), so a scattered mass stays valid.
inline constexpr double kLockedSliderMassShare = 1e-3;

/// True for a design parameter of the slider ("slider.mass", "slider.height", ...).
bool IsSliderParameter(const std::string& key);

/// Locks the slider of `spec`: base.slider.locked = true, its mass
/// kLockedSliderMassShare of robot.mass, at rest (initial.delta = delta_dot = 0),
/// every slider.* parameter removed, and " [no slider]" appended to the
/// name, so every report and JSON of the answer says so. Throws
/// std::invalid_argument (naming --no-slider) for the shortest-slider
/// question (its objective is the slider's height) and when no free variable
/// is left.
void LockSlider(ProblemSpec& spec);

}  // namespace stepsynth::problems
