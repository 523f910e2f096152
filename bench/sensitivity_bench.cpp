// The cost of the sensitivities of a run (core/sensitivity/) against the run
// itself, measured in the same process: examples/climbing.toml and
// examples/thesis_final.toml (TSIT5) and examples/optimum_0.5g_seed2.toml
// (CVODE), as read (rtol 1e-8), no trajectory sampling:
//   Simulate               - one simulation (Simulate),
//   Sensitivities/default  - all seven margins', every event time's and the end
//                            state's gradients with respect to 15 keys with
//                            the default SensitivityOptions,
//   Sensitivities/stages_central - the exact run's own steps, a central
//                            directional difference per key at every
//                            Runge-Kutta stage (VariationalRoute::kStageDifferences),
//   Sensitivities/jacobians_central, jacobians_forward - the exact run's own
//                            steps, the Jacobians once per step point,
//                            interpolated in time (VariationalRoute::kStepJacobians),
//   Sensitivities/jacobians_forward_per_key - the same forward, every key's
//                            column of f_p its own difference (accel_chain_rule
//                            off: the route before the chain rule),
//   Sensitivities/jacobians_central_rk4, jacobians_forward_rk4 - step
//                            Jacobians with S integrated by the classic RK4
//                            (SegmentScheme::kRungeKutta4),
//   Sensitivities/grid1e5_central, grid1e6_central - the replay on a second
//                            (TSIT5) run's steps at replay_rtol 1e-5 / 1e-6,
//   Sensitivities/grid1e5_forward - the same at 1e-5 with forward differences
//                            (wrong for profile knot times: docs/sensitivities.md),
//   Sensitivities/exact_forward - the exact run's own steps, forward differences.
// Counters (of one untimed call): rhs (right-hand-side calls: the run's, the
// replay grid's run's and the replay's), rhs_x (rhs over the simulation's),
// steps (of the run whose grid the replay took). The target is at
// most 5x one simulation; docs/sensitivities.md quotes the measured ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace {

using stepsynth::Scenario;
using stepsynth::SensitivityParameter;

const Scenario& Example(const std::string& name) {
  static const Scenario thesis =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml");
  static const Scenario climbing =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  static const Scenario seed2 =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/optimum_0.5g_seed2.toml");
  Scenario& s = const_cast<Scenario&>(name == "climbing" ? climbing : name == "seed2" ? seed2 : thesis);
  s.simulation.sample_rate_hz = 0.0;
  return s;
}

SensitivityParameter Key(const char* name, const Scenario& sc, double* (*member)(Scenario&)) {
  Scenario copy = sc;
  const double v = *member(copy);
  return {name, v, std::abs(v) > 0 ? std::abs(v) : 1e-2, [member](Scenario& s, double x) { *member(s) = x; }};
}

/// 15 keys: the slider's six, the step's two, the start speed, five of the
/// robot's, and the first level of the profile (its first two knots).
std::vector<SensitivityParameter> FifteenKeys(const Scenario& sc) {
  std::vector<SensitivityParameter> k = {
      Key("slider.mass", sc, [](Scenario& s) { return &s.slider.mass_kg; }),
      Key("slider.stiffness", sc, [](Scenario& s) { return &s.slider.stiffness_npm; }),
      Key("slider.damping", sc, [](Scenario& s) { return &s.slider.damping_nspm; }),
      Key("slider.rest", sc, [](Scenario& s) { return &s.slider.rest_m; }),
      Key("slider.height", sc, [](Scenario& s) { return &s.slider.height_m; }),
      Key("slider.rail_friction", sc, [](Scenario& s) { return &s.slider.rail_friction; }),
      Key("step.gap", sc, [](Scenario& s) { return &s.step.gap_m; }),
      Key("step.height", sc, [](Scenario& s) { return &s.step.height_m; }),
      Key("profile.start_speed", sc, [](Scenario& s) { return &s.start_speed_mps; }),
      Key("robot.mass", sc, [](Scenario& s) { return &s.robot.mass_kg; }),
      Key("robot.cog_x", sc, [](Scenario& s) { return &s.robot.cog_x_m; }),
      Key("robot.cog_y", sc, [](Scenario& s) { return &s.robot.cog_y_m; }),
      Key("robot.wheelbase", sc, [](Scenario& s) { return &s.robot.wheelbase_m; }),
      Key("robot.tire_friction", sc, [](Scenario& s) { return &s.robot.tire_friction; }),
  };
  const double a = sc.profile.knots().front().accel_mps2;
  k.push_back({"profile.accel", a, std::abs(a), [](Scenario& s, double v) {
                 auto knots = s.profile.knots();
                 knots[0].accel_mps2 = knots[1].accel_mps2 = v;
                 s.profile = stepsynth::AccelerationProfile(knots);
               }});
  return k;
}

void Simulate(benchmark::State& state, const std::string& example) {
  const Scenario& sc = Example(example);
  const stepsynth::Result r = stepsynth::Simulate(sc);
  for (auto _ : state) benchmark::DoNotOptimize(stepsynth::Simulate(sc));
  state.counters["rhs"] = static_cast<double>(r.solver.rhs_evals);
  state.counters["steps"] = static_cast<double>(r.solver.steps);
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

stepsynth::SensitivityOptions OptionsOf(Variant v) {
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

void Sensitivities(benchmark::State& state, const std::string& example, Variant variant) {
  const Scenario& sc = Example(example);
  const std::vector<SensitivityParameter> keys = FifteenKeys(sc);
  const stepsynth::SensitivityOptions o = OptionsOf(variant);
  const stepsynth::SensitivityResult r = stepsynth::ComputeSensitivities(sc, keys, o);
  for (auto _ : state) benchmark::DoNotOptimize(stepsynth::ComputeSensitivities(sc, keys, o));
  const double rhs = static_cast<double>(r.rhs_evaluations + r.grid_rhs_evaluations + r.run.solver.rhs_evals);
  state.counters["rhs"] = rhs;
  state.counters["rhs_x"] = rhs / static_cast<double>(stepsynth::Simulate(sc).solver.rhs_evals);
  long steps = 0;
  if (r.replay_rtol != sc.simulation.rtol) {
    Scenario loose = sc;
    loose.simulation.atol *= r.replay_rtol / sc.simulation.rtol;
    loose.simulation.rtol = r.replay_rtol;
    loose.simulation.integrator = stepsynth::IntegratorKind::kTsit5;
    steps = stepsynth::Simulate(loose).solver.steps;
  } else {
    steps = r.run.solver.steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  if (!r.warnings.empty()) state.SetLabel(std::to_string(r.warnings.size()) + " warnings: " + r.warnings.front());
}

#define SENSITIVITY_BENCHES(name, example)                                                                     \
  BENCHMARK_CAPTURE(Simulate, name, std::string(example))->Unit(benchmark::kMillisecond);                     \
  BENCHMARK_CAPTURE(Sensitivities, name##_default, std::string(example), Variant::kDefault)                   \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_stages_central, std::string(example), Variant::kStagesCentral)      \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_jacobians_central, std::string(example), Variant::kJacobiansCentral) \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_jacobians_forward, std::string(example), Variant::kJacobiansForward) \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_jacobians_forward_per_key, std::string(example),                    \
                    Variant::kJacobiansForwardPerKey)                                                          \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_jacobians_central_rk4, std::string(example),                        \
                    Variant::kJacobiansCentralRk4)                                                             \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_jacobians_forward_rk4, std::string(example),                        \
                    Variant::kJacobiansForwardRk4)                                                             \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_grid1e5_central, std::string(example), Variant::kGrid5Central)      \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_grid1e6_central, std::string(example), Variant::kGrid6Central)      \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_grid1e5_forward, std::string(example), Variant::kGrid5Forward)      \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Sensitivities, name##_exact_forward, std::string(example), Variant::kExactForward)        \
      ->Unit(benchmark::kMillisecond)

SENSITIVITY_BENCHES(climbing, "climbing");
SENSITIVITY_BENCHES(thesis_final, "thesis");
SENSITIVITY_BENCHES(optimum_seed2, "seed2");

}  // namespace
