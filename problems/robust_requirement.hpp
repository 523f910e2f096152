// "Climbs with probability >= P": the robust form of the climb requirement
// (requirements.success_probability with an [uncertainty] table), built on
// robust/robust_margin.hpp. The optimiser sees a smooth surrogate, the
// (1 - P) quantile of the climb margin over one fixed sample set (common
// random numbers: the objective stays a deterministic function of the design);
// the answer is re-checked on a fresh, larger sample set.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "problems/design_space.hpp"
#include "robust/engine_agreement.hpp"
#include "robust/robust_margin.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::problems {

/// Problem-file settings of the robust requirement. On by default: a design
/// question means "what should I build so that it climbs", so the answer must
/// climb with probability >= 0.95 under the default scatter unless the
/// problem asks otherwise (requirements.success_probability = 0: the nominal
/// design only).
struct RobustRequirement {
  double success_probability = 0.95; ///< P in [0, 1); 0 = the nominal requirement only
  /// Samples per design during the search (requirements.robust_samples); with
  /// `race`, only the designs that stay near P run them all.
  long search_samples = 256;
  /// The search's racing checkpoints {n, slack} (robust::RobustMarginOptions::race):
  /// after 16 samples a design more than 25 points below P stops there, after
  /// 64 one below P; the others run all search_samples.
  std::vector<std::pair<long, double>> race = {{16, 0.25}, {64, 0.0}};
  /// The search requires P + this on its samples, so that the answer keeps
  /// P on fresh ones (the best design of a search sits at its constraint's edge).
  double search_margin = 0.01;
  /// Which sampled climbs count (requirements.robust_front_clearance, default
  /// -2 mm, and requirements.robust_climb_margin, default off): those whose
  /// front wheel clears the corner or grazes it, on which the rigid model and
  /// MuJoCo agree, not a deep front landing on the corner, which MuJoCo
  /// refuses (robust/climb_counting.hpp).
  robust::ClimbCounting counting = robust::DefaultClimbCounting();
  long verification_samples = 2000;  ///< fresh samples of the final check (requirements.verification_samples)
  /// The first this many fresh samples also run in the second engine (MuJoCo,
  /// when the answer is confirmed with it): requirements.mujoco_samples.
  long engine_samples = 200;
  /// The second engine's 95 % Wilson lower bound may sit this far below P
  /// (its sample is ten times smaller): requirements.mujoco_allowance.
  double engine_allowance = 0.05;
  std::uint64_t seed = 1;            ///< seed of the search set; the verification set uses seed + 1
  /// The scatter: the problem file's [uncertainty], else its base scenario's,
  /// else robust::DefaultUncertainty().
  robust::UncertaintyModel uncertainty = robust::DefaultUncertainty();
  bool uncertainty_from_file = false;  ///< the scatter came from an [uncertainty] table (else the default set)

  bool enabled() const { return success_probability > 0.0; }
  /// The probability the search requires on its samples.
  double search_probability() const { return std::min(0.999, success_probability + search_margin); }
};

/// The sample set of the search, made once per problem (null when disabled),
/// drawn about the design `space` makes at its initial point (a profile with
/// the designs' knots, which need not be the base scenario's).
std::shared_ptr<const robust::RobustSampleSet> MakeSearchSamples(const RobustRequirement& req,
                                                                 const DesignSpace& space);

/// The probability of climbing of `design` on a fresh set of
/// verification_samples samples (seed + 1).
robust::RobustMargin VerifyRobust(const RobustRequirement& req, const Scenario& design);

/// The second engine's verdicts on the first engine_samples of those fresh
/// samples, beside the rigid model's (robust/engine_agreement.hpp).
/// Runs on all hardware threads: `engine` must be safe to call from several
/// threads at once (the cli's MuJoCo engine is: one model and data per run).
/// With max_engine_failures >= 0 the run ends once the engine has failed on
/// more samples than that (the requirement cannot hold any more).
robust::EngineAgreement CheckRobustWithEngine(const RobustRequirement& req, const Scenario& design,
                                              const std::string& engine_name, const robust::OutcomeEngine& engine,
                                              long max_engine_failures = -1);

/// Why `rigid` (VerifyRobust) misses the requirement, in words; empty when P(climbed) >= P.
std::string RigidShortfall(const RobustRequirement& req, const robust::RobustMargin& rigid);
/// Why `engine` (CheckRobustWithEngine) misses it: its 95 % Wilson lower bound
/// below P - engine_allowance; empty when it meets it.
std::string EngineShortfall(const RobustRequirement& req, const robust::EngineAgreement& engine);

/// The most samples of `samples` the second engine may fail on while the 95 %
/// Wilson lower bound of its P(climbed) still reaches P - engine_allowance (-1: none).
long MaxEngineFailures(const RobustRequirement& req, long samples);

}  // namespace stepsynth::problems
