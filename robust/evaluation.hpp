// Evaluating the samples of a SampleSpace: each sample's scenario is
// simulated (without trajectory samples) and reduced to a SampleRecord. The
// records depend only on (scenario, model, seed, index), so any slice of the
// indices, on any number of threads, gives the same records.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// What one sample did.
struct SampleRecord {
  long index = 0;
  std::vector<double> values;   ///< applied value of each parameter (SI; impact law: index)
  bool valid = true;            ///< false: the sampled scenario failed Validate (see message)
  std::string outcome;          ///< ToString(Outcome), or "invalid_sample"
  bool climbed = false;         ///< Result::Climbed()
  Margins margins;              ///< zeros for an invalid sample
  std::string message;          ///< Validate's message for an invalid sample, else empty
};

inline constexpr const char* kInvalidSample = "invalid_sample";

struct EvaluationOptions {
  std::uint64_t seed = 1;
  long first = 0;               ///< first sample index evaluated
  long end = 0;                 ///< one past the last
  int threads = 1;              ///< including the caller; 0 = all hardware threads
  /// Called on the caller's thread after each batch with (done, total).
  std::function<void(long, long)> progress;
};

struct Evaluation {
  std::vector<SampleRecord> records;  ///< by index; a prefix of [first, end) when interrupted
  bool interrupted = false;           ///< optimize::StopRequested() cut the run short
  double wall_time_s = 0.0;
};

/// The scenario of sample `index` (trajectory sampling as in `nominal`).
Scenario SampleScenario(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                        long index);

/// Simulates the sample with these `draws` (SampleSpace::Draw) on `nominal`:
/// `scratch` is reused storage for the sample's scenario. The one evaluation
/// of a sample, shared by EvaluateSample and RobustClimbMargin.
SampleRecord EvaluateDraws(const SampleSpace& space, const Scenario& nominal, const std::vector<double>& draws,
                           long index, Scenario& scratch);

/// Simulates one sample: `scratch` is reused storage for the sample's scenario.
SampleRecord EvaluateSample(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                            long index, Scenario& scratch);

/// Evaluates samples [first, end) in batches on a thread pool, stopping
/// between batches when optimize::StopRequested().
Evaluation EvaluateSamples(const SampleSpace& space, const Scenario& nominal,
                           const EvaluationOptions& options);

/// A per-sample score for smooth surrogates and the worst-sample ranking, m,
/// positive exactly for the samples that climbed. With c = `failure_offset_m`
/// and m the climb margin: a clear climb (m >= 0) scores c + m; a climb over
/// the corner (a touch, m < 0) scores c exp(m / c), in (0, c), continuous and
/// with the same slope at m = 0; any other end scores -c.
/// So every climb, however deep its touch, scores above every failure, and a
/// quantile of the scores is >= 0 about when that fraction of samples climbed.
/// An invalid sample scores -inf.
double SampleScore(const SampleRecord& r, double failure_offset_m = 0.001);

}  // namespace stepsynth::robust
