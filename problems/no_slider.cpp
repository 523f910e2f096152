#include "problems/no_slider.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace stepsynth::problems {

bool IsSliderParameter(const std::string& key) { return key.starts_with("slider."); }

void LockSlider(ProblemSpec& spec) {
  if (spec.question == Question::kShortestSlider || spec.objective == Objective::kSliderHeight)
    throw std::invalid_argument(
        "--no-slider: shortest-slider minimises slider.height, which a locked slider does not have; ask min-accel "
        "or tallest-step of the robot without a slider");
  std::erase_if(spec.parameters, [](const DesignParameter& p) { return IsSliderParameter(p.key); });
  if (std::none_of(spec.parameters.begin(), spec.parameters.end(), [](const DesignParameter& p) { return p.free(); }))
    throw std::invalid_argument(fmt::format(
        "--no-slider: problem \"{}\" has no free variable but the slider's; free the profile, the start speed or gap, "
        "or the step height",
        spec.name));
  Slider& slider = spec.base.slider;
  slider.locked = true;
  slider.mass_kg = kLockedSliderMassShare * spec.base.robot.mass_kg;
  spec.base.initial.delta_m = 0.0;
  spec.base.initial.delta_dot_mps = 0.0;
  spec.name += " [no slider]";
}

}  // namespace stepsynth::problems
