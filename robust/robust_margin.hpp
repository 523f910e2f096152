// Robust synthesis support: the climb margin of a design over a fixed sample
// set (common random numbers: every design sees the same draws, so the
// objective is a deterministic function of the design), reduced to smooth
// surrogates an optimiser can use for "climbs with probability >= P".
//
// Wiring into problems/ (requirements.success_probability = P with an
// [uncertainty] table): one RobustSampleSet is built from the base scenario at
// problem load; each candidate design whose nominal run climbs is run on it,
// and the `success_probability` constraint is built from quantile_score_m
// (problems/climb_problem.hpp, RobustProbabilityConstraint). The answer is
// re-checked on a fresh, larger set (another seed).
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "robust/climb_counting.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// The draws of `samples` samples of a space, made once.
class RobustSampleSet {
 public:
  RobustSampleSet(SampleSpace space, long samples, std::uint64_t seed);
  const SampleSpace& space() const { return space_; }
  long size() const { return static_cast<long>(draws_.size()); }
  std::uint64_t seed() const { return seed_; }
  const std::vector<double>& draws(long i) const { return draws_[static_cast<std::size_t>(i)]; }

 private:
  SampleSpace space_;
  std::uint64_t seed_;
  std::vector<std::vector<double>> draws_;
};

struct RobustMarginOptions {
  double success_probability = 0.95;  ///< P in (0, 1): the surrogate is the (1 - P) quantile
  double softmin_temperature_m = 0.002;  ///< tau of the soft minimum, m
  double failure_offset_m = 0.001;    ///< SampleScore's c: a failure scores -c, a climb > 0, m
  int threads = 1;                    ///< including the caller; 0 = all hardware threads
  /// Racing (sequential sampling): each entry {n, slack} is a checkpoint.
  /// Once the first n samples of the set have run, the rest are skipped when
  /// the fraction climbed among them is below success_probability - slack:
  /// such a design cannot plausibly reach P, and its estimate on n samples
  /// is enough to rank it below the designs that can. Checkpoints in
  /// increasing n; an n >= the set's size is never a checkpoint. Empty (the
  /// default): every sample runs. The samples run are always a prefix of the
  /// set, so a raced result is still a deterministic function of the design.
  std::vector<std::pair<long, double>> race;
  /// Which climbs count as climbed (climb_counting.hpp; default: every
  /// climb). A climb it does not count scores as a failure.
  ClimbCounting counting;
};

struct RobustMargin {
  /// Harrell-Davis (1 - P) quantile of the sample scores (SampleScore), m:
  /// continuous in every sample's margin; >= 0 roughly means P(climbed) >= P.
  double quantile_score_m = 0.0;
  /// -tau log(mean exp(-score / tau)), m: a smooth lower bound on the mean score.
  double soft_min_score_m = 0.0;
  double probability = 0.0;           ///< fraction of samples that climbed (as `counting` counts)
  std::pair<double, double> wilson95{0.0, 1.0};
  long samples = 0;                   ///< samples run (the whole set, or the prefix a race stopped at)
  long climbed = 0;
  bool raced = false;                 ///< a racing checkpoint stopped the run before the end of the set
  long invalid = 0;                   ///< sampled scenarios Validate rejected (scored as failures)
};

/// Simulates `design` under every sample of `set` and reduces the scores.
/// `design` must have the profile structure (knot count) the set's space was
/// built for; offsets and fractions apply to the design's own values.
RobustMargin RobustClimbMargin(const Scenario& design, const RobustSampleSet& set,
                               const RobustMarginOptions& options = {});

}  // namespace stepsynth::robust
