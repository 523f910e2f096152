// The work of `stepsynth robustness SCENARIO.toml --form`, without flags or
// files: the scenario and its [uncertainty] table (or the default set) read,
// FORM run on it (robust/climb_reliability.hpp) and, when asked, the Monte
// Carlo estimate of the same failure event on the samples `stepsynth
// robustness` would draw. cli/robustness_command.cpp prints and writes it; the
// Python module (python/) returns it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "robust/climb_reliability.hpp"
#include "robust/importance_sampling.hpp"

namespace stepsynth::commands {

/// The failure rules a user can name (`--form-rule`).
enum class FormRule {
  kClear,    ///< climb_margin >= 0: both wheels clear the corner (robust::ClearClimbCounting)
  kCounted,  ///< the design questions' rule, front_clearance >= -2 mm (robust::DefaultClimbCounting)
};
/// "clear" or "counted"; throws InputError naming --form-rule for anything else.
FormRule ParseFormRule(const std::string& text);

struct ReliabilityRequest {
  std::string scenario_path;
  FormRule rule = FormRule::kClear;
  int max_iterations = robust::FormOptions{}.max_iterations;  ///< --form-max-iterations, >= 1
  long check_samples = 0;                ///< > 0: also this many Monte Carlo samples scored by the same rule
  /// > 0: also this many draws of importance sampling about FORM's design
  /// points (robust/importance_sampling.hpp), scored by the same rule.
  long importance_samples = 0;
  std::optional<std::uint64_t> seed;     ///< the Monte Carlo's seed; unset: uncertainty.seed (default 1)
  int threads = 0;                       ///< the Monte Carlo's threads, 0: all cores
  std::optional<std::string> units;      ///< --units of the printed text; unset: the scenario file's system
};

struct ReliabilityRun {
  robust::ClimbReliability reliability;
  std::optional<robust::MonteCarloFailure> monte_carlo;
  std::optional<robust::ImportanceSamplingEstimate> importance_sampling;
  nlohmann::json json;   ///< ClimbReliabilityToJson plus "scenario" (its name), "uncertainty" ("default" or
                         ///< "[uncertainty]"), "monte_carlo" and "importance_sampling" when run
  std::string text;      ///< what the command prints
};

/// Runs the request. Throws InputError or std::invalid_argument (bad input:
/// the message names the file or the option as the CLI spells it).
ReliabilityRun RunReliability(const ReliabilityRequest& request);

}  // namespace stepsynth::commands
