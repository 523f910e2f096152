// The bench's sensitivity set-up, shared by bench/sensitivity_bench.cpp and
// bench/sensitivities_once.cpp: the 15 keys the target counts, and
// the variants (routes and options) measured.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::bench {

inline stepsynth::SensitivityParameter Key(const char* name, const stepsynth::Scenario& sc, double* (*member)(stepsynth::Scenario&)) {
  stepsynth::Scenario copy = sc;
  const double v = *member(copy);
  return {name, v, std::abs(v) > 0 ? std::abs(v) : 1e-2, [member](stepsynth::Scenario& s, double x) { *member(s) = x; }};
}

/// 15 keys: the slider's six, the step's two, the start speed, five of the
/// robot's, and the first level of the profile (its first two knots; not
/// for a phased profile, which has none: 14 keys).
inline std::vector<stepsynth::SensitivityParameter> FifteenKeys(const stepsynth::Scenario& sc) {
  std::vector<stepsynth::SensitivityParameter> k = {
      Key("slider.mass", sc, [](stepsynth::Scenario& s) { return &s.slider.mass_kg; }),
      Key("slider.stiffness", sc, [](stepsynth::Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.damping", sc, [](stepsynth::Scenario& s) { return &s.slider.damping_nspm; }),
      Key("slider.rest", sc, [](stepsynth::Scenario& s) { return &s.slider.rest_m; }),
      Key("slider.height", sc, [](stepsynth::Scenario& s) { return &s.slider.height_m; }),
      Key("slider.rail_friction", sc, [](stepsynth::Scenario& s) { return &s.slider.rail_friction; }),
      Key("step.gap", sc, [](stepsynth::Scenario& s) { return &s.step.gap_m; }),
      Key("step.height", sc, [](stepsynth::Scenario& s) { return &s.step.height_m; }),
      Key("profile.start_speed", sc, [](stepsynth::Scenario& s) { return &s.start_speed_mps; }),
      Key("robot.mass", sc, [](stepsynth::Scenario& s) { return &s.robot.mass_kg; }),
      Key("robot.cog_x", sc, [](stepsynth::Scenario& s) { return &s.robot.cog_x_m; }),
      Key("robot.cog_y", sc, [](stepsynth::Scenario& s) { return &s.robot.cog_y_m; }),
      Key("robot.wheelbase", sc, [](stepsynth::Scenario& s) { return &s.robot.wheelbase_m; }),
      Key("robot.tire_friction", sc, [](stepsynth::Scenario& s) { return &s.robot.tire_friction; }),
  };
  // A phased (triggered) profile has no clock-timed knots: 14 keys there.
  if (sc.profile.knots().size() < 2) return k;
  const double a = sc.profile.knots().front().accel_mps2;
  k.push_back({"profile.accel", a, std::abs(a), [](stepsynth::Scenario& s, double v) {
                 auto knots = s.profile.knots();
                 knots[0].accel_mps2 = knots[1].accel_mps2 = v;
                 s.profile = stepsynth::AccelerationProfile(knots);
               }});
  return k;
}

enum class Variant {
  kDefault,
  kStagesCentral,
  kJacobiansCentral,
  kJacobiansForward,
  kJacobiansForwardPerKey,
  kJacobiansCentralRk4,
  kJacobiansForwardRk4,
  kGrid5Central,
  kGrid6Central,
  kGrid5Forward,
  kExactForward
};

inline stepsynth::SensitivityOptions OptionsOf(Variant v) {
  stepsynth::SensitivityOptions o;
  // The grid variants and exact_forward are the stage route's (as measured before kStepJacobians).
  o.route = stepsynth::VariationalRoute::kStageDifferences;
  if (v == Variant::kDefault) o = stepsynth::SensitivityOptions{};
  switch (v) {
    case Variant::kDefault: break;
    case Variant::kStagesCentral: o.route = stepsynth::VariationalRoute::kStageDifferences, o.central = true; break;
    case Variant::kJacobiansCentral: o.route = stepsynth::VariationalRoute::kStepJacobians, o.central = true; break;
    case Variant::kJacobiansForward: o.route = stepsynth::VariationalRoute::kStepJacobians, o.central = false; break;
    case Variant::kJacobiansForwardPerKey:
      o.route = stepsynth::VariationalRoute::kStepJacobians, o.central = false, o.accel_chain_rule = false;
      break;
    case Variant::kJacobiansCentralRk4:
      o.route = stepsynth::VariationalRoute::kStepJacobians, o.central = true;
      o.segment_scheme = stepsynth::SegmentScheme::kRungeKutta4;
      break;
    case Variant::kJacobiansForwardRk4:
      o.route = stepsynth::VariationalRoute::kStepJacobians, o.central = false;
      o.segment_scheme = stepsynth::SegmentScheme::kRungeKutta4;
      break;
    case Variant::kGrid5Central: o.central = true, o.replay_rtol = 1e-5; break;
    case Variant::kGrid6Central: o.central = true, o.replay_rtol = 1e-6; break;
    case Variant::kGrid5Forward: o.central = false, o.replay_rtol = 1e-5; break;
    case Variant::kExactForward: o.central = false, o.replay_rtol = 0.0; break;
  }
  return o;
}

/// The variant of a name: the bench's case suffix ("default", "stages_central",
/// "jacobians_forward_rk4", ...); false for any other.
inline bool VariantNamed(const std::string& name, Variant* v) {
  static const std::pair<const char*, Variant> kNames[] = {
      {"default", Variant::kDefault},
      {"stages_central", Variant::kStagesCentral},
      {"jacobians_central", Variant::kJacobiansCentral},
      {"jacobians_forward", Variant::kJacobiansForward},
      {"jacobians_forward_per_key", Variant::kJacobiansForwardPerKey},
      {"jacobians_central_rk4", Variant::kJacobiansCentralRk4},
      {"jacobians_forward_rk4", Variant::kJacobiansForwardRk4},
      {"grid1e5_central", Variant::kGrid5Central},
      {"grid1e6_central", Variant::kGrid6Central},
      {"grid1e5_forward", Variant::kGrid5Forward},
      {"exact_forward", Variant::kExactForward},
  };
  for (const auto& [n, value] : kNames)
    if (name == n) {
      *v = value;
      return true;
    }
  return false;
}

}  // namespace stepsynth::bench
