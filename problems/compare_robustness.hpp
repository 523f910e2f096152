// The probability of climbing of every design of a `compare` run, on the same
// samples (common random numbers), so that a designs file can set a robust
// optimum (requirements.success_probability) beside the nominal one: slider
// height against P(climbed) with its Wilson interval. Turned on by the
// designs file's [common] robustness_samples (README: Designs files).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "robust/engine_agreement.hpp"
#include "robust/robust_margin.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::problems {

struct ComparedDesign;

/// [common] settings of a designs file for the robustness column.
struct CompareRobustnessSpec {
  long samples = 0;            ///< robustness_samples; 0 = no robustness column
  std::uint64_t seed = 2;      ///< robustness_seed (2: the verification seed of a problem with solver.seed = 1)
  /// uncertainty = "FILE.toml": that file's [uncertainty]; else robust::DefaultUncertainty().
  robust::UncertaintyModel uncertainty = robust::DefaultUncertainty();
  /// mujoco_samples: the first this many of the samples also run in MuJoCo
  /// (when an engine is attached), as an optimise answer's are.
  long engine_samples = 200;
  /// Which sampled climbs count: RobustRequirement's default.
  robust::ClimbCounting counting = robust::DefaultClimbCounting();
  bool enabled() const { return samples > 0; }
};

/// Fills each design's `robust` with its probability of climbing over
/// spec.samples draws of spec.uncertainty (seed spec.seed; the draws are the
/// same for every design, offsets and fractions apply to each design's own
/// values). Threads: all cores.
/// With an `engine`, each design's `robust_engine` gets its P(climbed) on the
/// first spec.engine_samples of the same samples (in parallel).
void AddRobustness(std::span<ComparedDesign> designs, const CompareRobustnessSpec& spec,
                   const robust::OutcomeEngine& engine = {}, const std::string& engine_name = "");

/// "0.953 [0.943, 0.962]": a probability with its 95 % Wilson interval.
std::string ProbabilityText(const robust::RobustMargin& m);

}  // namespace stepsynth::problems
