// Importance sampling about FORM's design points (issue 24): an unbiased
// estimate of the failure probability that FORM only approximates.
//
// FORM (robust/climb_reliability.hpp) replaces the failure domain by the
// half-space behind the most probable failure point u*. On the climbing
// examples that is far off (docs/robustness.md, "First-order reliability"): the
// limit state jumps where a flip starts, and a climb fails on several sides.
// Importance sampling keeps FORM's one good piece of information, where
// failures are likely, and counts them exactly: u is drawn from the defensive
// mixture
//     h(u) = pi_0 phi(u) + sum_k pi_k phi(u - c_k)
// (phi the standard normal density in d dimensions, c_k the design points,
// pi_0 the share of plain Monte Carlo draws) and every failure is weighted by
// w(u) = phi(u) / h(u) = 1 / (pi_0 + sum_k pi_k exp(c_k . u - |c_k|^2 / 2)).
// The estimate mean(1_fail w) is unbiased whatever the centres (h covers every
// u), the weights never exceed 1 / pi_0 (so a failure region FORM missed costs
// variance, never bias), and with no centre it is plain Monte Carlo.
// (Owen and Zhou 2000, "Safe and effective importance sampling", for the
// defensive mixture; Melchers 1989 for sampling about the design point.)
//
// Deterministic: draw i depends only on (seed, i), so any thread count gives
// the same estimate.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "robust/climb_counting.hpp"
#include "robust/climb_reliability.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

struct ImportanceSamplingOptions {
  long samples = 1000;              ///< draws of the mixture, >= 1
  std::uint64_t seed = 1;           ///< the draws' seed (the uncertainty model's by default in the CLI)
  int threads = 1;                  ///< including the caller; 0: all hardware threads
  /// pi_0, the share of draws from the standard normal itself, in (0, 1]:
  /// the weights are at most 1 / pi_0. The rest is split equally between the
  /// centres. 1 is plain Monte Carlo.
  double defensive_share = 0.2;

  bool IsValid(std::string* error) const;
};

struct ImportanceSamplingEstimate {
  long samples = 0;                 ///< draws made (fewer than asked when interrupted)
  long failing_draws = 0;           ///< draws that failed (unweighted; invalid samples included)
  long invalid = 0;                 ///< draws whose scenario failed Validate (counted as failures, as Monte Carlo does)
  double probability = 0.0;         ///< mean(1_fail w)
  double standard_error = 0.0;      ///< sd(1_fail w) / sqrt(samples)
  std::pair<double, double> interval95{0.0, 1.0};  ///< probability -+ 1.96 standard_error, clipped to [0, 1]
  /// Kish's effective sample size of the failures' weights, (sum w)^2 / sum w^2
  /// (over the failing draws): how many equally weighted failures the estimate rests on.
  double effective_failures = 0.0;
  std::vector<std::vector<double>> centres;  ///< the c_k, in u
  double defensive_share = 0.0;
  std::uint64_t seed = 1;
  int threads = 1;
  bool interrupted = false;         ///< optimize::StopRequested() cut it short
  double wall_time_s = 0.0;
};

/// w(u) = phi(u) / h(u) for the mixture of `centres` (equal shares of
/// 1 - defensive_share) and the standard normal (defensive_share).
double ImportanceWeight(std::span<const double> u, const std::vector<std::vector<double>>& centres,
                        double defensive_share);

/// The estimator on any failure indicator of u: fails(u, i) for draw i.
/// Used by the climb's estimate below and by the tests' closed forms.
ImportanceSamplingEstimate EstimateByImportanceSampling(
    int dimension, const std::vector<std::vector<double>>& centres, const ImportanceSamplingOptions& options,
    const std::function<bool(std::span<const double> u, long index)>& fails);

/// The climb's failure probability under `space`, failure = a run `counting`
/// does not count (the event of EstimateFailureByMonteCarlo), sampled about
/// the design points of `form` (its first mode's when FORM ended with one,
/// and its second mode's when distinct and converged). The continuous inputs
/// are drawn from the mixture in u; a discrete input (the impact law) from
/// its own distribution, with the draws `stepsynth robustness` makes of it,
/// so it needs no weight and the event is the same as Monte Carlo's.
ImportanceSamplingEstimate EstimateFailureByImportanceSampling(const Scenario& nominal, const SampleSpace& space,
                                                               const ClimbCounting& counting,
                                                               const ClimbReliability& form,
                                                               const ImportanceSamplingOptions& options);

/// {"samples", "failing_draws", "invalid", "probability", "standard_error",
///  "interval95": [lo, hi], "effective_failures", "centres": [[u...]],
///  "defensive_share", "seed", "threads", "interrupted", "wall_time_s"}.
nlohmann::json ImportanceSamplingToJson(const ImportanceSamplingEstimate& e);

/// One line for the terminal: the estimate, its interval and what it rests on.
std::string ImportanceSamplingText(const ImportanceSamplingEstimate& e);

}  // namespace stepsynth::robust
