#include "problems/robust_requirement.hpp"

namespace stepsynth::problems {

std::shared_ptr<const robust::RobustSampleSet> MakeSearchSamples(const RobustRequirement& req, const Scenario& base) {
  if (!req.enabled()) return nullptr;
  return std::make_shared<const robust::RobustSampleSet>(robust::SampleSpace(base, req.uncertainty), req.search_samples,
                                                         req.seed);
}

robust::RobustMargin VerifyRobust(const RobustRequirement& req, const Scenario& design) {
  const robust::RobustSampleSet fresh(robust::SampleSpace(design, req.uncertainty), req.verification_samples,
                                      req.seed + 1);
  robust::RobustMarginOptions options;
  options.success_probability = req.success_probability;
  options.threads = 0;
  return robust::RobustClimbMargin(design, fresh, options);
}

}  // namespace stepsynth::problems
