#include "commands/reliability_run.hpp"

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "commands/output_units.hpp"
#include "commands/robustness_run.hpp"
#include "robust/climb_counting.hpp"

namespace stepsynth::commands {

FormRule ParseFormRule(const std::string& text) {
  if (text == "clear") return FormRule::kClear;
  if (text == "counted") return FormRule::kCounted;
  throw InputError(fmt::format("--form-rule {}: must be 'clear' (climb_margin >= 0, both wheels clear the corner) or "
                               "'counted' (the design questions' rule: front_clearance >= -2 mm)",
                               text.substr(0, 40)));
}

ReliabilityRun RunReliability(const ReliabilityRequest& r) {
  if (r.threads < 0 || r.threads > 256) throw InputError(fmt::format("--threads {}: must be in [0, 256]", r.threads));
  if (r.max_iterations < 1 || r.max_iterations > 10000)
    throw InputError(fmt::format("--form-max-iterations {}: must be in [1, 10000]", r.max_iterations));
  if (r.check_samples < 0 || r.check_samples > 100000000)
    throw InputError(fmt::format("--samples {}: must be in [1, 100000000] with --form", r.check_samples));
  if (r.importance_samples < 0 || r.importance_samples > 100000000)
    throw InputError(fmt::format("--importance-samples {}: must be in [1, 100000000]", r.importance_samples));
  bool defaulted = false;
  // Named values, not a structured binding: clang (Debian's) refuses to
  // capture a binding in the lambda below.
  const auto loaded = LoadScenarioAndUncertainty(r.scenario_path, defaulted);
  const Scenario& scenario = loaded.first;
  const robust::UncertaintyModel& model = loaded.second;
  const robust::SampleSpace space = [&] {
    try {
      return robust::SampleSpace(scenario, model);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: {}", r.scenario_path, e.what()));
    }
  }();
  robust::ClimbReliabilityOptions options;
  options.counting = r.rule == FormRule::kClear ? robust::ClearClimbCounting() : robust::DefaultClimbCounting();
  options.form.max_iterations = r.max_iterations;
  ReliabilityRun run;
  try {
    run.reliability = robust::AnalyseClimbReliability(scenario, space, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", r.scenario_path, e.what()));
  }
  if (r.check_samples > 0) {
    run.monte_carlo = robust::EstimateFailureByMonteCarlo(scenario, space, options.counting, r.check_samples,
                                                          r.seed ? *r.seed : model.seed, r.threads);
  }
  if (r.importance_samples > 0) {
    robust::ImportanceSamplingOptions io;
    io.samples = r.importance_samples;
    io.seed = r.seed ? *r.seed : model.seed;
    io.threads = r.threads;
    run.importance_sampling =
        robust::EstimateFailureByImportanceSampling(scenario, space, options.counting, run.reliability, io);
  }
  run.json = robust::ClimbReliabilityToJson(run.reliability);
  run.json["scenario"] = scenario.name;
  run.json["uncertainty"] = defaulted ? "default" : "[uncertainty]";
  if (run.monte_carlo) run.json["monte_carlo"] = robust::MonteCarloFailureToJson(*run.monte_carlo);
  if (run.importance_sampling)
    run.json["importance_sampling"] = robust::ImportanceSamplingToJson(*run.importance_sampling);
  run.text = fmt::format("{}: {} uncertain inputs ({})\n", r.scenario_path, space.parameters().size(),
                         defaulted ? "the default set: the scenario has no [uncertainty]" : "[uncertainty]") +
             robust::ClimbReliabilityText(run.reliability, OutputUnits(r.units, {r.scenario_path}), run.monte_carlo) +
             (run.importance_sampling ? robust::ImportanceSamplingText(*run.importance_sampling) : std::string());
  return run;
}

}  // namespace stepsynth::commands
