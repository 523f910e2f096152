// Wall time of one full thesis_final simulation (examples/thesis_final.toml)
// with CVODE Adams (the default), CVODE BDF and the thesis-style fixed-step
// explicit Euler at 1 ms, without trajectory sampling, plus CVODE with the
// trajectory sampled at 200 Hz to show what sampling costs.
//
// Each case reports the median (and mean, stddev, cv) over 5 repetitions and
// the solver statistics of one (deterministic) run as counters. docs/performance.md
// gives the commands and the measured numbers.
#include <benchmark/benchmark.h>

#include <string>

#include "core/hybrid_simulator.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"
#include "core/scenario_toml.hpp"

namespace {

using stepsynth::CvodeMethod;
using stepsynth::IntegratorKind;
using stepsynth::Result;
using stepsynth::Scenario;

/// The example is read once per process, outside every timed loop.
const Scenario& ThesisFinal() {
  static const Scenario scenario =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml");
  return scenario;
}

/// thesis_final with its default tolerances (rtol 1e-8, atol 1e-10) and no sampling.
Scenario BaseScenario() {
  Scenario s = ThesisFinal();
  s.simulation.sample_rate_hz = 0.0;
  s.simulation.rtol = 1e-8;
  s.simulation.atol = 1e-10;
  return s;
}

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
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs_evals"] = static_cast<double>(last.solver.rhs_evals);
  state.counters["root_evals"] = static_cast<double>(last.solver.root_evals);
  state.counters["events"] = static_cast<double>(last.events.size());
  state.counters["samples"] = static_cast<double>(last.trajectory.size());
  state.SetLabel(stepsynth::ToString(last.outcome));
}

void BM_SimulateThesisFinal_Cvode(benchmark::State& state) {
  Scenario s = BaseScenario();
  s.simulation.integrator = IntegratorKind::kCvode;
  s.simulation.method = CvodeMethod::kAdams;
  RunSimulation(state, s);
}

void BM_SimulateThesisFinal_CvodeBdf(benchmark::State& state) {
  Scenario s = BaseScenario();
  s.simulation.integrator = IntegratorKind::kCvode;
  s.simulation.method = CvodeMethod::kBdf;
  RunSimulation(state, s);
}

void BM_SimulateThesisFinal_Euler1ms(benchmark::State& state) {
  Scenario s = BaseScenario();
  s.simulation.integrator = IntegratorKind::kEuler;
  s.simulation.dt_s = 1e-3;
  RunSimulation(state, s);
}

void BM_SimulateThesisFinal_Cvode_Sampled200Hz(benchmark::State& state) {
  Scenario s = BaseScenario();
  s.simulation.integrator = IntegratorKind::kCvode;
  s.simulation.method = CvodeMethod::kAdams;
  s.simulation.sample_rate_hz = 200.0;
  RunSimulation(state, s);
}

#define STEPSYNTH_SIM_BENCH(fn) \
  BENCHMARK(fn)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true)

STEPSYNTH_SIM_BENCH(BM_SimulateThesisFinal_Cvode);
STEPSYNTH_SIM_BENCH(BM_SimulateThesisFinal_Euler1ms);
STEPSYNTH_SIM_BENCH(BM_SimulateThesisFinal_CvodeBdf);
STEPSYNTH_SIM_BENCH(BM_SimulateThesisFinal_Cvode_Sampled200Hz);

}  // namespace
