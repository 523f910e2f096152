// Work-precision study of thesis_final (examples/thesis_final.toml), run as a
// Google Benchmark family: wall/CPU time of one simulation against its error
// with respect to a tight CVODE reference (Adams, rtol 1e-12, atol 1e-14,
// computed once, untimed).
//
//   WP_Cvode/rtol:1e-NN     CVODE Adams, rtol 1e-4 ... 1e-11, atol = rtol * 1e-2
//   WP_CvodeBdf/rtol:1e-NN  CVODE BDF, same tolerances
//   WP_Dopri5/rtol:1e-NN    Dormand-Prince 5(4), same tolerances
//   WP_Dopri5Coulomb/rtol:1e-NN  DOPRI5 with the exact Coulomb rail friction
//                           (simulation.rail_friction_model = "coulomb"), same
//                           tolerances; its errors are against a reference of
//                           the same law (CVODE Adams, rtol 1e-12, atol 1e-14)
//   WP_Tsit5/rtol:1e-NN, WP_Tsit5Coulomb/rtol:1e-NN  the same two with Tsitouras 5(4)
//   WP_Euler/dt:X         fixed-step explicit Euler, dt 2e-3 ... 1e-5 s
//
// Counters (deterministic, identical in every repetition):
//   err_theta_max    |theta_max - theta_max_ref|, rad
//   err_first_event  |t(first event) - t_ref(first event)|, s (NaN if either has no event)
//   kind_mismatch    1 if the first event's kind differs from the reference's (the
//                    time difference is still reported), else 0
//   outcome_mismatch 1 if the outcome differs from the reference's, else 0
//   rhs_evals, steps, events, and rtol or dt_s (the setting, for scripts)
// The "first event" is the first logged event with t > 0 (an event at t = 0
// would only record the initial contact state and carries no timing error).
// No trajectory is sampled (sample_rate_hz = 0). scripts/work_precision.sh runs
// this and writes the table of docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace {

using stepsynth::CvodeMethod;
using stepsynth::Event;
using stepsynth::IntegratorKind;
using stepsynth::Result;
using stepsynth::Scenario;

Scenario ThesisFinalUnsampled() {
  static const Scenario loaded =
      stepsynth::LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/thesis_final.toml");
  Scenario s = loaded;
  s.simulation.sample_rate_hz = 0.0;
  return s;
}

Scenario CvodeScenario(double rtol, double atol, IntegratorKind kind = IntegratorKind::kCvode,
                       CvodeMethod method = CvodeMethod::kAdams,
                       stepsynth::RailFriction rail = stepsynth::RailFriction::kSmooth) {
  Scenario s = ThesisFinalUnsampled();
  s.simulation.rail_friction_model = rail;
  s.simulation.integrator = kind;
  s.simulation.method = method;
  s.simulation.rtol = rtol;
  s.simulation.atol = atol;
  return s;
}

Scenario EulerScenario(double dt_s) {
  Scenario s = ThesisFinalUnsampled();
  s.simulation.integrator = IntegratorKind::kEuler;
  s.simulation.dt_s = dt_s;
  return s;
}

const Event* FirstEvent(const Result& r) {
  for (const Event& e : r.events)
    if (e.t_s > 0.0) return &e;
  return nullptr;
}

/// The reference run of one rail-friction law, computed once (on first use,
/// outside any timing).
Result ComputeReference(stepsynth::RailFriction rail) {
  Result r = stepsynth::Simulate(CvodeScenario(1e-12, 1e-14, IntegratorKind::kCvode, CvodeMethod::kAdams, rail));
  const Event* first = FirstEvent(r);
  std::fprintf(stderr, "reference (CVODE Adams rtol 1e-12 atol 1e-14, %s rail friction): outcome %s, theta_max %.15g rad, %zu events, first %s at %.15g s\n",
               stepsynth::ToString(rail), stepsynth::ToString(r.outcome), r.peaks.theta_max_rad, r.events.size(),
               first ? stepsynth::ToString(*first).c_str() : "(none)", first ? first->t_s : std::nan(""));
  for (const Event& e : r.events) std::fprintf(stderr, "  ref event %.12f %s\n", e.t_s, stepsynth::ToString(e).c_str());
  return r;
}
const Result& Reference(stepsynth::RailFriction rail) {
  static const Result smooth = ComputeReference(stepsynth::RailFriction::kSmooth);
  if (rail == stepsynth::RailFriction::kSmooth) return smooth;
  static const Result coulomb = ComputeReference(stepsynth::RailFriction::kCoulomb);
  return coulomb;
}

void RunPoint(benchmark::State& state, const Scenario& scenario) {
  const Result& ref = Reference(scenario.simulation.rail_friction_model);
  for (auto _ : state) {
    Result r = stepsynth::Simulate(scenario);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  // Untimed: the run is deterministic, so this is every timed run's result.
  const Result r = stepsynth::Simulate(scenario);
  if (r.outcome == stepsynth::Outcome::kSolverFailure) {
    state.SkipWithError(("solver failure: " + r.message).c_str());
    return;
  }
  const Event* first = FirstEvent(r);
  const Event* ref_first = FirstEvent(ref);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  state.counters["err_theta_max"] = std::abs(r.peaks.theta_max_rad - ref.peaks.theta_max_rad);
  state.counters["err_first_event"] = (first && ref_first) ? std::abs(first->t_s - ref_first->t_s) : nan;
  state.counters["kind_mismatch"] = (first && ref_first && stepsynth::ToString(*first) == stepsynth::ToString(*ref_first)) ? 0.0 : 1.0;
  state.counters["outcome_mismatch"] = r.outcome == ref.outcome ? 0.0 : 1.0;
  state.counters["rhs_evals"] = static_cast<double>(r.solver.rhs_evals);
  state.counters["steps"] = static_cast<double>(r.solver.steps);
  state.counters["events"] = static_cast<double>(r.events.size());
  state.SetLabel(std::string(stepsynth::ToString(r.outcome)) + (first ? " first=" + stepsynth::ToString(*first) : " first=none"));
}

int RegisterAll() {
  constexpr int kRepetitions = 3;
  struct Family {
    const char* name;
    IntegratorKind kind;
    CvodeMethod method;
    stepsynth::RailFriction rail = stepsynth::RailFriction::kSmooth;
  };
  for (const Family& f : {Family{"Cvode", IntegratorKind::kCvode, CvodeMethod::kAdams},
                          Family{"CvodeBdf", IntegratorKind::kCvode, CvodeMethod::kBdf},
                          Family{"Dopri5", IntegratorKind::kDopri5, CvodeMethod::kAdams},
                          Family{"Dopri5Coulomb", IntegratorKind::kDopri5, CvodeMethod::kAdams,
                                 stepsynth::RailFriction::kCoulomb},
                          Family{"Tsit5", IntegratorKind::kTsit5, CvodeMethod::kAdams},
                          Family{"Tsit5Coulomb", IntegratorKind::kTsit5, CvodeMethod::kAdams,
                                 stepsynth::RailFriction::kCoulomb}}) {
    for (int e = 4; e <= 11; ++e) {
      const double rtol = std::pow(10.0, -e);
      char name[64];
      std::snprintf(name, sizeof name, "WP_%s/rtol:1e-%02d", f.name, e);
      benchmark::RegisterBenchmark(name, [rtol, f](benchmark::State& st) {
        RunPoint(st, CvodeScenario(rtol, rtol * 1e-2, f.kind, f.method, f.rail));
        st.counters["rtol"] = rtol;
      })->Unit(benchmark::kMicrosecond)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
    }
  }
  const std::vector<std::pair<const char*, double>> dts = {
      {"2e-3", 2e-3}, {"1e-3", 1e-3}, {"5e-4", 5e-4}, {"2e-4", 2e-4},
      {"1e-4", 1e-4}, {"5e-5", 5e-5}, {"2e-5", 2e-5}, {"1e-5", 1e-5}};
  for (const auto& [label, dt] : dts) {
    const double dt_s = dt;
    benchmark::RegisterBenchmark((std::string("WP_Euler/dt:") + label).c_str(), [dt_s](benchmark::State& st) {
      RunPoint(st, EulerScenario(dt_s));
      st.counters["dt_s"] = dt_s;
    })->Unit(benchmark::kMicrosecond)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
  }
  return 0;
}

const int kRegistered = RegisterAll();

}  // namespace
