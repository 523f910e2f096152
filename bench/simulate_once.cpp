// simulate_once: one Simulate() of an example in one of simulate_bench's
// cases, printing the outcome, margins, peaks, events and solver counters
// with 12 digits. For instruction counts (docs/performance.md):
//   valgrind --tool=callgrind --toggle-collect='stepsynth::Simulate(*'
//            build/bench/simulate_once examples/thesis_final.toml dopri5
// and for checking that an optimisation leaves the results unchanged (diff
// the output of two builds).
//   simulate_once SCENARIO.toml CASE [RTOL]
// CASE: cvode (CVODE Adams), dopri5, tsit5,
// euler (dt 1 ms), asis (the file's own simulation settings: what `stepsynth
// simulate` runs), or dopri5_coulomb, tsit5_coulomb and cvode_coulomb
// (simulation.rail_friction_model = "coulomb"; the other cases set "smooth"). Except for
// asis: no sampling, rtol RTOL (default 1e-8) and atol RTOL / 100, as in
// bench/simulate_bench.cpp.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace {

using namespace stepsynth;

void Print(const Result& r) {
  std::printf("outcome %s end %.12g\n", ToString(r.outcome), r.end_time_s);
  const Margins& m = r.margins;
  std::printf("margins climb %.12g front %.12g rear %.12g tip %.12g nose %.12g travel %.12g traction %.12g\n",
              m.climb_margin_m, m.front_clearance_m, m.rear_clearance_m, m.tip_margin_rad, m.nose_margin_rad,
              m.travel_margin_m, m.traction_margin);
  const Peaks& p = r.peaks;
  std::printf("peaks theta_max %.12g at %.12g theta_min %.12g delta_max %.12g delta_min %.12g friction %.12g\n",
              p.theta_max_rad, p.theta_max_time_s, p.theta_min_rad, p.delta_max_m, p.delta_min_m,
              p.friction_required_max);
  for (const Event& e : r.events) std::printf("event %.12g %s\n", e.t_s, ToString(e).c_str());
  for (const Warning& w : r.warnings) std::printf("warning %s x%ld\n", ToString(w.kind), w.count);
  std::printf("stats steps %ld rhs %ld root %ld restarts %ld\n", r.solver.steps, r.solver.rhs_evals,
              r.solver.root_evals, r.solver.restarts);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: simulate_once SCENARIO.toml cvode|dopri5|tsit5|euler|asis|dopri5_coulomb|tsit5_coulomb|cvode_coulomb [RTOL]\n");
    return 2;
  }
  try {
    Scenario s = LoadScenarioToml(argv[1]);
    const std::string kind = argv[2];
    if (kind != "asis") {
      s.simulation.sample_rate_hz = 0.0;
      s.simulation.rtol = argc > 3 ? std::atof(argv[3]) : 1e-8;
      s.simulation.atol = s.simulation.rtol * 1e-2;
      s.simulation.dt_s = 1e-3;
      s.simulation.method = CvodeMethod::kAdams;
      const bool coulomb = kind == "dopri5_coulomb" || kind == "tsit5_coulomb" || kind == "cvode_coulomb";
      s.simulation.rail_friction_model = coulomb ? RailFriction::kCoulomb : RailFriction::kSmooth;
      if (kind == "dopri5" || kind == "dopri5_coulomb") s.simulation.integrator = IntegratorKind::kDopri5;
      else if (kind == "tsit5" || kind == "tsit5_coulomb") s.simulation.integrator = IntegratorKind::kTsit5;
      else if (kind == "euler") s.simulation.integrator = IntegratorKind::kEuler;
      else if (kind == "cvode" || kind == "cvode_coulomb") s.simulation.integrator = IntegratorKind::kCvode;
      else
        throw std::invalid_argument("CASE must be cvode, dopri5, tsit5, euler, asis, dopri5_coulomb, tsit5_coulomb or cvode_coulomb, not '" +
                                    kind + "'");
    }
    Print(Simulate(s));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate_once: %s\n", e.what());
    return 1;
  }
  return 0;
}
