// sensitivities_once: one Simulate() and one ComputeSensitivities() of an
// example with sensitivity_bench's 15 keys and one of its variants, printing
// every gradient with 17 digits. For instruction counts, load-independent
// where the bench's CPU times are not (docs/sensitivities.md, "Cost"):
//   valgrind --tool=callgrind --toggle-collect='stepsynth::Simulate(*'
//            --toggle-collect='stepsynth::ComputeSensitivities(*'
//            build/bench/sensitivities_once examples/climbing.toml jacobians_forward_rk4
// (callgrind_annotate --inclusive=yes: the two functions' inclusive counts
// are the cost ratio), and for checking that an optimisation leaves the
// gradients unchanged (diff the output of two builds).
//   sensitivities_once SCENARIO.toml VARIANT [REPEAT]
// VARIANT: a case suffix of sensitivity_bench (default, stages_central,
// jacobians_forward_rk4, ...). The scenario is read as the bench reads it
// (no trajectory sampling). REPEAT (default 1) runs each REPEAT times.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "bench/sensitivity_setup.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

int main(int argc, char** argv) {
  using namespace stepsynth;
  bench::Variant variant{};
  if (argc < 3 || !bench::VariantNamed(argv[2], &variant)) {
    std::fprintf(stderr, "usage: sensitivities_once SCENARIO.toml VARIANT [REPEAT]\n"
                         "VARIANT: a case suffix of sensitivity_bench (default, jacobians_forward_rk4, ...)\n");
    return 2;
  }
  try {
    Scenario sc = LoadScenarioToml(argv[1]);
    sc.simulation.sample_rate_hz = 0.0;
    const int repeat = argc > 3 ? std::atoi(argv[3]) : 1;
    const std::vector<SensitivityParameter> keys = bench::FifteenKeys(sc);
    const SensitivityOptions o = bench::OptionsOf(variant);
    Result run;
    for (int i = 0; i < repeat; ++i) run = Simulate(sc);
    SensitivityResult r;
    for (int i = 0; i < repeat; ++i) r = ComputeSensitivities(sc, keys, o);
    std::printf("outcome %s steps %ld rhs %ld; replay rhs %ld\n", ToString(run.outcome), run.solver.steps,
                run.solver.rhs_evals, r.rhs_evaluations);
    for (const auto* group : {&r.margins, &r.events, &r.end_state})
      for (const OutputSensitivity& out : *group) {
        std::printf("%s %.17g%s", out.name.c_str(), out.value, out.known ? "" : " (unknown)");
        for (double g : out.gradient) std::printf(" %.17g", g);
        std::printf("\n");
      }
    for (const std::string& w : r.warnings) std::printf("warning %s\n", w.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sensitivities_once: %s\n", e.what());
    return 1;
  }
  return 0;
}
