#include "robust/robust_margin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/sim/hybrid_simulator.hpp"
#include "optimize/thread_pool.hpp"
#include "robust/evaluation.hpp"
#include "robust/statistics.hpp"

namespace stepsynth::robust {

RobustSampleSet::RobustSampleSet(SampleSpace space, long samples, std::uint64_t seed)
    : space_(std::move(space)), seed_(seed) {
  if (samples < 1) throw std::invalid_argument("RobustSampleSet: samples must be >= 1");
  draws_.resize(static_cast<std::size_t>(samples));
  for (long i = 0; i < samples; ++i) space_.Draw(seed, static_cast<std::uint64_t>(i), draws_[i]);
}

RobustMargin RobustClimbMargin(const Scenario& design, const RobustSampleSet& set,
                               const RobustMarginOptions& options) {
  if (!(options.success_probability > 0.0 && options.success_probability < 1.0)) {
    throw std::invalid_argument("success_probability must be in (0, 1)");
  }
  if (!(options.softmin_temperature_m > 0.0)) throw std::invalid_argument("softmin_temperature_m must be > 0");
  const long n = set.size();
  std::vector<SampleRecord> records(static_cast<std::size_t>(n));
  const int threads = options.threads <= 0 ? optimize::ThreadPool::HardwareThreads() : options.threads;
  optimize::ThreadPool pool(threads - 1);
  auto counts = [&options](const SampleRecord& r) {
    return options.counting.Counts(r.climbed, r.margins);
  };
  // Run the set in the race's prefixes (the whole set when there is none).
  long done = 0, climbed = 0;
  bool raced = false;
  auto run_to = [&](long end) {
    pool.ParallelFor(static_cast<int>(end - done), [&](int k) {
      thread_local Scenario scratch;
      const long i = done + k;
      records[static_cast<std::size_t>(i)] = EvaluateDraws(set.space(), design, set.draws(i), i, scratch);
    });
    for (long i = done; i < end; ++i) climbed += counts(records[static_cast<std::size_t>(i)]) ? 1 : 0;
    done = end;
  };
  for (const auto& [checkpoint, slack] : options.race) {
    if (checkpoint <= done || checkpoint >= n) continue;
    run_to(checkpoint);
    if (static_cast<double>(climbed) / static_cast<double>(done) < options.success_probability - slack) {
      raced = true;
      break;
    }
  }
  if (!raced) run_to(n);
  records.resize(static_cast<std::size_t>(done));
  RobustMargin out;
  out.samples = done;
  out.raced = raced;
  std::vector<double> scores;
  for (const SampleRecord& r : records) {
    const bool success = counts(r);
    out.climbed += success ? 1 : 0;
    out.invalid += r.valid ? 0 : 1;
    scores.push_back(success || !r.climbed ? SampleScore(r, options.failure_offset_m) : -options.failure_offset_m);
  }
  out.probability = static_cast<double>(out.climbed) / static_cast<double>(done);
  out.wilson95 = WilsonInterval(out.climbed, done);
  std::sort(scores.begin(), scores.end());
  // An invalid sample (-inf) did not climb: it scores as a failure, so both
  // surrogates stay finite and a design climbing in no sample stays the floor.
  for (double& s : scores) s = std::max(s, -options.failure_offset_m);
  out.quantile_score_m = HarrellDavisQuantile(scores, 1.0 - options.success_probability);
  // Log-mean-exp, shifted by the minimum for stability.
  const double tau = options.softmin_temperature_m;
  const double lowest = scores.front();
  double sum = 0.0;
  for (double s : scores) sum += std::exp(-(s - lowest) / tau);
  out.soft_min_score_m = lowest - tau * std::log(sum / static_cast<double>(done));
  return out;
}

}  // namespace stepsynth::robust
