// "Climbs with probability >= P": the robust form of the climb requirement
// (requirements.success_probability with an [uncertainty] table), built on
// robust/robust_margin.hpp. The optimiser sees a smooth surrogate, the
// (1 - P) quantile of the climb margin over one fixed sample set (common
// random numbers: the objective stays a deterministic function of the design);
// the answer is re-checked on a fresh, larger sample set.
#pragma once

#include <memory>
#include <optional>

#include "robust/engine_agreement.hpp"
#include "robust/robust_margin.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::problems {

/// Problem-file settings of the robust requirement (all off by default).
struct RobustRequirement {
  double success_probability = 0.0;  ///< P in (0, 1); 0 = the nominal requirement only
  long search_samples = 64;          ///< samples per design during the search (requirements.robust_samples)
  long verification_samples = 2000;  ///< fresh samples of the final check (requirements.verification_samples)
  /// The first this many fresh samples also run in the second engine (MuJoCo,
  /// when the answer is confirmed with it): requirements.mujoco_samples.
  long engine_samples = 100;
  std::uint64_t seed = 1;            ///< seed of the search set; the verification set uses seed + 1
  /// The scatter: the problem file's [uncertainty], else its base scenario's,
  /// else robust::DefaultUncertainty().
  robust::UncertaintyModel uncertainty = robust::DefaultUncertainty();

  bool enabled() const { return success_probability > 0.0; }
};

/// The sample set of the search, made once per problem (null when disabled).
std::shared_ptr<const robust::RobustSampleSet> MakeSearchSamples(const RobustRequirement& req, const Scenario& base);

/// The probability of climbing of `design` on a fresh set of
/// verification_samples samples (seed + 1).
robust::RobustMargin VerifyRobust(const RobustRequirement& req, const Scenario& design);

/// The second engine's verdicts on the first engine_samples of those fresh
/// samples, beside the rigid model's (robust/engine_agreement.hpp).
robust::EngineAgreement CheckRobustWithEngine(const RobustRequirement& req, const Scenario& design,
                                              const std::string& engine_name, const robust::OutcomeEngine& engine);

}  // namespace stepsynth::problems
