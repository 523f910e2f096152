#include "problems/robust_requirement.hpp"

#include <algorithm>
#include <functional>

#include <fmt/format.h>

#include "robust/statistics.hpp"

namespace stepsynth::problems {

std::shared_ptr<const robust::RobustSampleSet> MakeSearchSamples(const RobustRequirement& req,
                                                                 const DesignSpace& space) {
  if (!req.enabled()) return nullptr;
  // About a design the space makes, not the base scenario: the samples carry
  // one switch time and level per knot of the profile they were drawn from,
  // and the designs' profile (the template's seven knots) need not have the
  // base's knots (min_accel_thesis_final's base has five: every sampled run
  // threw, and the search ran on no samples at all).
  const Scenario designs = space.Apply(space.InitialPoint());
  return std::make_shared<const robust::RobustSampleSet>(robust::SampleSpace(designs, req.uncertainty),
                                                         req.search_samples, req.seed);
}

robust::RobustMargin VerifyRobust(const RobustRequirement& req, const Scenario& design) {
  const robust::RobustSampleSet fresh(robust::SampleSpace(design, req.uncertainty), req.verification_samples,
                                      req.seed + 1);
  robust::RobustMarginOptions options;
  options.success_probability = req.success_probability;
  options.counting = req.counting;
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

std::string RigidShortfall(const RobustRequirement& req, const robust::RobustMargin& m) {
  if (m.probability >= req.success_probability) return "";
  // The count and two decimals: 0.9495 would read "95.0 %, below the required 95.0 %".
  return fmt::format(
      "it climbs in {} of {} fresh samples ({:.2f} %, 95 % interval {:.1f} to {:.1f} %), below the required {:.1f} %",
      m.climbed, m.samples, 100 * m.probability, 100 * m.wilson95.first, 100 * m.wilson95.second,
      100 * req.success_probability);
}

std::string EngineShortfall(const RobustRequirement& req, const robust::EngineAgreement& e) {
  const auto [low, high] = e.engine_wilson95();
  const double p = req.success_probability, floor = p - req.engine_allowance;
  if (low >= floor) return "";
  return fmt::format("{} climbs in {} of {} fresh samples ({:.1f} %, 95 % interval {:.1f} to {:.1f} %): the lower bound "
                     "is below {:.1f} % (the required {:.1f} % less the allowance of {:.0f} points)",
                     e.engine, e.engine_climbed(), e.samples, 100 * e.engine_probability(), 100 * low, 100 * high,
                     100 * floor, 100 * p, 100 * req.engine_allowance);
}

long MaxEngineFailures(const RobustRequirement& req, long samples) {
  long failures = -1;
  while (failures + 1 <= samples &&
         robust::WilsonInterval(samples - (failures + 1), samples).first >= req.success_probability - req.engine_allowance)
    ++failures;
  return failures;
}

}  // namespace stepsynth::problems
