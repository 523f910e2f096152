#include "problems/compare_robustness.hpp"

#include <fmt/format.h>

#include "problems/questions.hpp"

namespace stepsynth::problems {

void AddRobustness(std::vector<ComparedDesign>& designs, const CompareRobustnessSpec& spec) {
  if (!spec.enabled()) return;
  robust::RobustMarginOptions options;
  options.threads = 0;
  for (ComparedDesign& d : designs) {
    // One set per design (the profile's knot count shapes the space), the same
    // seed for all: sample i of every design draws the same uniforms.
    const robust::RobustSampleSet set(robust::SampleSpace(d.scenario, spec.uncertainty), spec.samples, spec.seed);
    d.robust = robust::RobustClimbMargin(d.scenario, set, options);
  }
}

std::string ProbabilityText(const robust::RobustMargin& m) {
  return fmt::format("{:.3f} [{:.3f}, {:.3f}]", m.probability, m.wilson95.first, m.wilson95.second);
}

}  // namespace stepsynth::problems
