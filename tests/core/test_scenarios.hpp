// Scenarios built in code for the simulator's specification tests.
#pragma once

#include "core/scenario/scenario.hpp"
#include "io/units.hpp"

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

/// The climbing design of examples/climbing.toml (docs/climbing-search.md), with
/// the braking time as a parameter (0.2075 s climbs and comes to rest on the
/// top; at 0.20 s the rear wheels are blocked, from 0.2175 s it flips forward).
inline Scenario Climber(double brake_time = 0.2075, double reaccel = 5.0, double reaccel_time = 0.2) {
  Scenario sc;
  sc.name = "climber";
  sc.robot.drive = DriveLayout::kAll;
  sc.robot.tire_friction = 1.0;
  sc.slider.mass_kg = 2.68 * kPound;
  sc.slider.stiffness_npm = 149.12;
  sc.slider.damping_nspm = 1.763;
  sc.slider.rest_m = 9.01 * kInch;
  sc.slider.height_m = 9.743 * kInch;
  sc.slider.rail_min_m = -6 * kInch;
  sc.slider.rail_max_m = 12 * kInch;
  sc.slider.inertia_kgm2 = 0.0;
  sc.step.gap_m = 0.3825;
  sc.start_speed_mps = 0.098;
  const double a = 6.864655, t1 = 0.274, t2 = t1 + 1e-3 + brake_time, t3 = t2 + 1e-3 + reaccel_time;
  sc.profile = AccelerationProfile(
      {{0.0, a}, {t1, a}, {t1 + 1e-3, -a}, {t2, -a}, {t2 + 1e-3, reaccel}, {t3, reaccel}, {t3 + 1e-3, 0.0}});
  sc.simulation.sample_rate_hz = 0.0;
  return sc;
}

/// The first climbing design (before issue 9): it reaches the top, and the
/// long third level then pitches it up until it tips over.
inline Scenario FirstClimber() {
  Scenario sc = Climber(0.23, 5.8, 0.5);
  sc.step.gap_m = 0.3855;
  // Its knots as they were: third level from 0.504 s to 1.004 s.
  const double a = 6.864655;
  sc.profile = AccelerationProfile(
      {{0.0, a}, {0.274, a}, {0.275, -a}, {0.504, -a}, {0.505, 5.8}, {1.004, 5.8}, {1.005, 0.0}});
  return sc;
}

/// A design of the random search (all-wheel drive, four-level profile at
/// +/- accel): slider in lb / N/m / N s/m / in, gap m, speed m/s, times s.
inline Scenario SearchedDesign(double mass_lb, double k, double b, double rest_in, double height_in, double gap,
                               double v0, double accel, double t1, double t2, double reaccel, double t3) {
  Scenario sc;
  sc.name = "searched";
  sc.robot.drive = DriveLayout::kAll;
  sc.slider.mass_kg = mass_lb * kPound;
  sc.slider.stiffness_npm = k;
  sc.slider.damping_nspm = b;
  sc.slider.rest_m = rest_in * kInch;
  sc.slider.height_m = height_in * kInch;
  sc.slider.rail_min_m = -6 * kInch;
  sc.slider.rail_max_m = 12 * kInch;
  sc.slider.inertia_kgm2 = 0.0;
  sc.step.gap_m = gap;
  sc.start_speed_mps = v0;
  const double e1 = t1, e2 = e1 + t2, e3 = e2 + t3;
  sc.profile = AccelerationProfile(
      {{0.0, accel}, {e1, accel}, {e1 + 1e-3, -accel}, {e2, -accel}, {e2 + 1e-3, reaccel}, {e3, reaccel}, {e3 + 1e-3, 0.0}});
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
