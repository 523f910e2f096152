// Time of one full simulation, per simulated second, of examples/thesis_final.toml
// and examples/climbing.toml at the default tolerances (rtol 1e-8, atol 1e-10),
// events only (no trajectory sampling):
//   Cvode      - CVODE Adams,
//   CvodeBdf   - CVODE BDF,
//   Dopri5     - Dormand-Prince 5(4) with dense-output root finding,
//   Tsit5      - Tsitouras 5(4), the same integrator with other coefficients,
//   Euler1ms   - the thesis's method: fixed-step explicit Euler, 1 ms,
//   *Coulomb   - the same with the exact Coulomb rail friction,
//   Default    - exactly what `stepsynth simulate EXAMPLE` runs: the example as
//                read (the schema's defaults: TSIT5, exact Coulomb rail friction,
//                rtol 1e-8, sampled at 200 Hz), no MuJoCo second opinion,
// plus thesis_final with CVODE sampled at 200 Hz, DOPRI5 at rtol 1e-6 (the
// thesis-program comparison), and SimulateBatch throughput on 2 threads.
//
// Counters: sim_s (simulated seconds of one run: the end time), steps, rhs and
// root evaluations of one (deterministic) untimed run. Divide the CPU time by
// sim_s for the time per simulated second; docs/performance.md gives the
// commands and the measured numbers. The pre-issue-13 baseline is an older
// build (docs/performance.md "The baseline: a pinned build"), not a case here.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "core/sim/batch_simulator.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace {

using stepsynth::CvodeMethod;
using stepsynth::IntegratorKind;
using stepsynth::Result;
using stepsynth::Scenario;

/// The examples are read once per process, outside every timed loop.
const Scenario& Example(const std::string& name) {
  static const Scenario thesis =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml");
  static const Scenario climbing =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  return name == "climbing" ? climbing : thesis;
}

/// The example at the default tolerances (rtol 1e-8, atol 1e-10), no sampling,
/// with the smoothed rail friction (the *Coulomb cases set the exact law).
Scenario Base(const std::string& example, IntegratorKind kind, CvodeMethod method = CvodeMethod::kAdams) {
  Scenario s = Example(example);
  s.simulation.rail_friction_model = stepsynth::RailFriction::kSmooth;
  s.simulation.sample_rate_hz = 0.0;
  s.simulation.rtol = 1e-8;
  s.simulation.atol = 1e-10;
  s.simulation.integrator = kind;
  s.simulation.method = method;
  s.simulation.dt_s = 1e-3;
  return s;
}

/// Times Simulate(scenario).
void RunSimulation(benchmark::State& state, const Scenario& scenario) {
  for (auto _ : state) {
    Result r = stepsynth::Simulate(scenario);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  // One more run after the timed loop (untimed) for the counters: the run is
  // deterministic, so its statistics are those of every timed run.
  const Result last = stepsynth::Simulate(scenario);
  if (last.outcome == stepsynth::Outcome::kSolverFailure) {
    state.SkipWithError(("solver failure: " + last.message).c_str());
    return;
  }
  state.counters["sim_s"] = last.end_time_s;
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs_evals"] = static_cast<double>(last.solver.rhs_evals);
  state.counters["root_evals"] = static_cast<double>(last.solver.root_evals);
  state.counters["events"] = static_cast<double>(last.events.size());
  state.counters["samples"] = static_cast<double>(last.trajectory.size());
  state.SetLabel(stepsynth::ToString(last.outcome));
}

#define STEPSYNTH_EXAMPLE_CASES(Example, example)                                                      \
  void BM_##Example##_Cvode(benchmark::State& st) { RunSimulation(st, Base(example, IntegratorKind::kCvode)); } \
  void BM_##Example##_CvodeBdf(benchmark::State& st) {                                                \
    RunSimulation(st, Base(example, IntegratorKind::kCvode, CvodeMethod::kBdf));                      \
  }                                                                                                   \
  void BM_##Example##_Dopri5(benchmark::State& st) { RunSimulation(st, Base(example, IntegratorKind::kDopri5)); } \
  void BM_##Example##_Euler1ms(benchmark::State& st) { RunSimulation(st, Base(example, IntegratorKind::kEuler)); } \
  /* DOPRI5 with the exact Coulomb rail friction (simulation.rail_friction_model). */               \
  void BM_##Example##_Dopri5Coulomb(benchmark::State& st) {                                         \
    Scenario s = Base(example, IntegratorKind::kDopri5);                                              \
    s.simulation.rail_friction_model = stepsynth::RailFriction::kCoulomb;                              \
    RunSimulation(st, s);                                                                             \
  }                                                                                                   \
  void BM_##Example##_Tsit5(benchmark::State& st) { RunSimulation(st, Base(example, IntegratorKind::kTsit5)); } \
  void BM_##Example##_Tsit5Coulomb(benchmark::State& st) {                                          \
    Scenario s = Base(example, IntegratorKind::kTsit5);                                               \
    s.simulation.rail_friction_model = stepsynth::RailFriction::kCoulomb;                              \
    RunSimulation(st, s);                                                                             \
  }

STEPSYNTH_EXAMPLE_CASES(ThesisFinal, "thesis_final")
STEPSYNTH_EXAMPLE_CASES(Climbing, "climbing")

/// What `stepsynth simulate examples/thesis_final.toml --no-mujoco` simulates.
void BM_ThesisFinal_Default(benchmark::State& st) { RunSimulation(st, Example("thesis_final")); }
/// What `stepsynth simulate examples/climbing.toml --no-mujoco` simulates.
void BM_Climbing_Default(benchmark::State& st) { RunSimulation(st, Example("climbing")); }

void BM_ThesisFinal_Cvode_Sampled200Hz(benchmark::State& st) {
  Scenario s = Base("thesis_final", IntegratorKind::kCvode);
  s.simulation.sample_rate_hz = 200.0;
  RunSimulation(st, s);
}

/// DOPRI5 at rtol 1e-6, atol 1e-8: the accuracy class of the thesis-program comparison.
void BM_ThesisFinal_Dopri5_Rtol1e6(benchmark::State& st) {
  Scenario s = Base("thesis_final", IntegratorKind::kDopri5);
  s.simulation.rtol = 1e-6;
  s.simulation.atol = 1e-8;
  RunSimulation(st, s);
}

/// TSIT5 + exact Coulomb rail friction at rtol 1e-4, atol 1e-6: the fastest
/// configuration that stays within 1e-6 of the converged theta_max and event
/// times (docs/performance.md, work precision), against the thesis program.
void BM_ThesisFinal_Tsit5Coulomb_Rtol1e4(benchmark::State& st) {
  Scenario s = Base("thesis_final", IntegratorKind::kTsit5);
  s.simulation.rail_friction_model = stepsynth::RailFriction::kCoulomb;
  s.simulation.rtol = 1e-4;
  s.simulation.atol = 1e-6;
  RunSimulation(st, s);
}

/// SimulateBatch throughput: 64 variants of thesis_final and climbing (slider
/// mass +-10 %), on range(0) threads, with range(1) = the integrator (0 CVODE,
/// 1 DOPRI5, 2 TSIT5, all with the smoothed rail friction, unsampled; 3 the
/// examples as read: the default configuration, sampled at 200 Hz).
/// items/s = simulations per second (wall clock: threads).
void BM_Batch(benchmark::State& st) {
  std::vector<Scenario> batch;
  const IntegratorKind kind = st.range(1) == 0   ? IntegratorKind::kCvode
                              : st.range(1) == 1 ? IntegratorKind::kDopri5
                                                 : IntegratorKind::kTsit5;
  for (int i = 0; i < 64; ++i) {
    const char* name = i % 2 ? "climbing" : "thesis_final";
    Scenario s = st.range(1) == 3 ? Example(name) : Base(name, kind);
    s.slider.mass_kg *= 0.9 + 0.2 * (i / 2) / 31.0;
    batch.push_back(s);
  }
  for (auto _ : st) {
    std::vector<Result> r = stepsynth::SimulateBatch(batch, stepsynth::BatchOptions{static_cast<int>(st.range(0))});
    benchmark::DoNotOptimize(r);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(batch.size()));
}

#define STEPSYNTH_SIM_BENCH(fn) \
  BENCHMARK(fn)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true)

STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Default);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Cvode);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Dopri5);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Euler1ms);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_CvodeBdf);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Cvode_Sampled200Hz);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Dopri5_Rtol1e6);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Dopri5Coulomb);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Tsit5);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Tsit5Coulomb);
STEPSYNTH_SIM_BENCH(BM_ThesisFinal_Tsit5Coulomb_Rtol1e4);
STEPSYNTH_SIM_BENCH(BM_Climbing_Default);
STEPSYNTH_SIM_BENCH(BM_Climbing_Cvode);
STEPSYNTH_SIM_BENCH(BM_Climbing_Dopri5);
STEPSYNTH_SIM_BENCH(BM_Climbing_Euler1ms);
STEPSYNTH_SIM_BENCH(BM_Climbing_CvodeBdf);
STEPSYNTH_SIM_BENCH(BM_Climbing_Dopri5Coulomb);
STEPSYNTH_SIM_BENCH(BM_Climbing_Tsit5);
STEPSYNTH_SIM_BENCH(BM_Climbing_Tsit5Coulomb);
BENCHMARK(BM_Batch)
    ->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->Args({1, 2})->Args({2, 2})->Args({1, 3})->Args({2, 3})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
