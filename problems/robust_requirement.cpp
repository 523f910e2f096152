#include "problems/robust_requirement.hpp"

#include <algorithm>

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

robust::EngineAgreement CheckRobustWithEngine(const RobustRequirement& req, const Scenario& design,
                                              const std::string& engine_name, const robust::OutcomeEngine& engine) {
  const robust::SampleSpace space(design, req.uncertainty);
  robust::EvaluationOptions options;
  options.seed = req.seed + 1;  // the verification set's draws
  options.end = std::min(req.engine_samples, req.verification_samples);
  options.threads = 0;
  const robust::Evaluation rigid = robust::EvaluateSamples(space, design, options);
  return robust::CompareWithEngine(space, design, options.seed, rigid.records, options.end, engine_name, engine);
}

}  // namespace stepsynth::problems
