// The cost of the sensitivities of a run (core/sensitivity/) against the run
// itself, measured in the same process: examples/climbing.toml and
// examples/thesis_final.toml as read (TSIT5, rtol 1e-8, exact Coulomb rail
// friction), no trajectory sampling:
//   Simulate           - one simulation (Simulate),
//   Sensitivities15    - all seven margins', every event time's and the end
//                        state's gradients with respect to 15 keys, central
//                        directional differences (the default),
//   Sensitivities15Fwd - the same with forward differences (SensitivityOptions::central = false).
// Counters: rhs (right-hand-side calls of one untimed run or replay), steps.
// The target is at most 5x one simulation; docs/sensitivities.md
// quotes the measured ratio and what would cut it.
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
  Scenario& s = const_cast<Scenario&>(name == "climbing" ? climbing : thesis);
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

void Sensitivities(benchmark::State& state, const std::string& example, bool central) {
  const Scenario& sc = Example(example);
  const std::vector<SensitivityParameter> keys = FifteenKeys(sc);
  stepsynth::SensitivityOptions o;
  o.central = central;
  const stepsynth::SensitivityResult r = stepsynth::ComputeSensitivities(sc, keys, o);
  for (auto _ : state) benchmark::DoNotOptimize(stepsynth::ComputeSensitivities(sc, keys, o));
  state.counters["rhs"] = static_cast<double>(r.rhs_evaluations + r.run.solver.rhs_evals);
  state.counters["steps"] = static_cast<double>(r.run.solver.steps);
}

BENCHMARK_CAPTURE(Simulate, climbing, std::string("climbing"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Sensitivities, climbing15, std::string("climbing"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Sensitivities, climbing15Fwd, std::string("climbing"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Simulate, thesis_final, std::string("thesis"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Sensitivities, thesis_final15, std::string("thesis"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Sensitivities, thesis_final15Fwd, std::string("thesis"), false)->Unit(benchmark::kMillisecond);

}  // namespace
