// Scenarios built in code for the simulator's specification tests.
#pragma once

#include "core/scenario.hpp"

namespace stepsynth::testing {

/// The thesis's final robot (the Scenario defaults) with its Appendix B profile.
inline Scenario ThesisFinal() {
  Scenario sc;
  sc.name = "thesis_final";
  sc.profile = AccelerationProfile({{0.0, 3.65}, {0.63, 3.65}, {0.631, -4.8}, {0.94, -4.8}, {0.941, 0.0}});
  sc.step.gap_m = 1.313;
  sc.simulation.sample_rate_hz = 0.0;
  return sc;
}

/// Level ground, no step, constant speed: only the slider moves.
inline Scenario LevelCruise(double start_speed = 0.3) {
  Scenario sc;
  sc.name = "level_cruise";
  sc.step.height_m = 0.0;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.start_speed_mps = start_speed;
  sc.slider.damping_nspm = 0.0;
  sc.slider.rail_friction = 0.0;
  sc.simulation.sample_rate_hz = 0.0;
  return sc;
}

/// Lossless variant: no damper, no rail friction.
inline Scenario Lossless(Scenario sc) {
  sc.slider.damping_nspm = 0.0;
  sc.slider.rail_friction = 0.0;
  return sc;
}

}  // namespace stepsynth::testing
