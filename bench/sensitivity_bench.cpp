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
//   Ratio/EXAMPLE_VARIANT - one simulation and then the sensitivities in every
//                            iteration, each timed on the thread's CPU clock:
//                            counters sim_ms, sens_ms and ratio = sens / sim.
//                            The two share every moment's clock speed and
//                            load, which on a virtual machine drift by tens
//                            of per cent between two separate benchmarks
//                            (docs/sensitivities.md, the 2026-12-25 10:30
//                            subsection): the ratio to quote.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <string>
#include <vector>

#include "bench/sensitivity_setup.hpp"
#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace {

using stepsynth::Scenario;
using stepsynth::SensitivityParameter;
using stepsynth::bench::FifteenKeys;
using stepsynth::bench::OptionsOf;
using stepsynth::bench::Variant;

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

void Simulate(benchmark::State& state, const std::string& example) {
  const Scenario& sc = Example(example);
  const stepsynth::Result r = stepsynth::Simulate(sc);
  for (auto _ : state) benchmark::DoNotOptimize(stepsynth::Simulate(sc));
  state.counters["rhs"] = static_cast<double>(r.solver.rhs_evals);
  state.counters["steps"] = static_cast<double>(r.solver.steps);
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

/// The calling thread's CPU time, s.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void Ratio(benchmark::State& state, const std::string& example, Variant variant) {
  const Scenario& sc = Example(example);
  const std::vector<SensitivityParameter> keys = FifteenKeys(sc);
  const stepsynth::SensitivityOptions o = OptionsOf(variant);
  double sim_s = 0.0, sens_s = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(stepsynth::Simulate(sc));
    const double t1 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(stepsynth::ComputeSensitivities(sc, keys, o));
    const double t2 = ThreadCpuSeconds();
    sim_s += t1 - t0;
    sens_s += t2 - t1;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sim_ms"] = 1e3 * sim_s / n;
  state.counters["sens_ms"] = 1e3 * sens_s / n;
  state.counters["ratio"] = sim_s > 0.0 ? sens_s / sim_s : 0.0;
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

#define RATIO_BENCHES(name, example)                                                                           \
  BENCHMARK_CAPTURE(Ratio, name##_jacobians_forward_rk4, std::string(example), Variant::kJacobiansForwardRk4)   \
      ->Unit(benchmark::kMillisecond);                                                                         \
  BENCHMARK_CAPTURE(Ratio, name##_default, std::string(example), Variant::kDefault)->Unit(benchmark::kMillisecond)

RATIO_BENCHES(climbing, "climbing");
RATIO_BENCHES(thesis_final, "thesis");
RATIO_BENCHES(optimum_seed2, "seed2");

}  // namespace
