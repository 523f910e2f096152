#include "problems/robust_requirement.hpp"

#include <algorithm>
#include <functional>

#include "robust/statistics.hpp"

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
  options.min_climb_margin_m = req.sample_climb_margin_m;
  options.threads = 0;
  return robust::RobustClimbMargin(design, fresh, options);
}

robust::EngineAgreement CheckRobustWithEngine(const RobustRequirement& req, const Scenario& design,
                                              const std::string& engine_name, const robust::OutcomeEngine& engine,
                                              long max_engine_failures) {
  const robust::SampleSpace space(design, req.uncertainty);
  robust::EvaluationOptions options;
  options.seed = req.seed + 1;  // the verification set's draws
  options.end = std::min(req.engine_samples, req.verification_samples);
  options.threads = 0;
  const robust::Evaluation rigid = robust::EvaluateSamples(space, design, options);
  std::function<bool(const robust::EngineAgreement&)> give_up;
  if (max_engine_failures >= 0)
    give_up = [max_engine_failures](const robust::EngineAgreement& a) {
      return a.samples - a.engine_climbed() > max_engine_failures;
    };
  return robust::CompareWithEngine(space, design, options.seed, rigid.records, options.end, engine_name, engine, {},
                                   /*threads=*/0, give_up);
}

long MaxEngineFailures(const RobustRequirement& req, long samples) {
  long failures = -1;
  while (failures + 1 <= samples &&
         robust::WilsonInterval(samples - (failures + 1), samples).first >= req.success_probability - req.engine_allowance)
    ++failures;
  return failures;
}

}  // namespace stepsynth::problems
