#include "problems/compare_robustness.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "problems/questions.hpp"

namespace stepsynth::problems {

void AddRobustness(std::span<ComparedDesign> designs, const CompareRobustnessSpec& spec,
                   const robust::OutcomeEngine& engine, const std::string& engine_name) {
  if (!spec.enabled()) return;
  robust::RobustMarginOptions options;
  options.threads = 0;
  options.counting = spec.counting;
  for (ComparedDesign& d : designs) {
    // One set per design (the profile's knot count shapes the space), the same
    // seed for all: sample i of every design draws the same uniforms.
    const robust::RobustSampleSet set(robust::SampleSpace(d.scenario, spec.uncertainty), spec.samples, spec.seed);
    d.robust = robust::RobustClimbMargin(d.scenario, set, options);
    if (engine && spec.engine_samples > 0) {
      robust::EvaluationOptions eo;
      eo.seed = spec.seed;
      eo.end = std::min(spec.engine_samples, spec.samples);
      eo.threads = 0;
      const robust::Evaluation rigid = robust::EvaluateSamples(set.space(), d.scenario, eo);
      d.robust_engine = robust::CompareWithEngine(set.space(), d.scenario, spec.seed, rigid.records, eo.end, engine_name,
                                                  engine, {}, /*threads=*/0);
    }
  }
}

std::string ProbabilityText(const robust::RobustMargin& m) {
  return fmt::format("{:.3f} [{:.3f}, {:.3f}]", m.probability, m.wilson95.first, m.wilson95.second);
}

}  // namespace stepsynth::problems
