#include "robust/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"

namespace stepsynth::robust {

namespace {

void SampleValues(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed, long index,
                  std::vector<double>& draws, std::vector<double>& applied) {
  space.Draw(seed, static_cast<std::uint64_t>(index), draws);
  space.AppliedValues(nominal, draws, applied);
}

}  // namespace

Scenario SampleScenario(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                        long index) {
  std::vector<double> draws, applied;
  SampleValues(space, nominal, seed, index, draws, applied);
  Scenario out;
  space.Apply(nominal, applied, out);
  out.name = fmt::format("{} (robustness sample {}, seed {})", nominal.name, index, seed);
  return out;
}

SampleRecord EvaluateDraws(const SampleSpace& space, const Scenario& nominal, const std::vector<double>& draws,
                           long index, Scenario& scratch) {
  SampleRecord r;
  r.index = index;
  space.AppliedValues(nominal, draws, r.values);
  space.Apply(nominal, r.values, scratch);
  // Trajectory samples change nothing in the run (they interpolate the
  // integrator's state): leave them out.
  scratch.simulation.sample_rate_hz = 0.0;
  try {
    Validate(scratch);
  } catch (const std::invalid_argument& e) {
    r.valid = false;
    r.outcome = kInvalidSample;
    r.message = e.what();
    return r;
  }
  const Result result = Simulate(scratch);
  r.outcome = ToString(result.outcome);
  r.climbed = result.Climbed();
  r.margins = result.margins;
  return r;
}

SampleRecord EvaluateSample(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                            long index, Scenario& scratch) {
  thread_local std::vector<double> draws;
  space.Draw(seed, static_cast<std::uint64_t>(index), draws);
  return EvaluateDraws(space, nominal, draws, index, scratch);
}

Evaluation EvaluateSamples(const SampleSpace& space, const Scenario& nominal,
                           const EvaluationOptions& options) {
  if (options.first < 0 || options.end < options.first) {
    throw std::invalid_argument("EvaluateSamples: need 0 <= first <= end");
  }
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads <= 0 ? optimize::ThreadPool::HardwareThreads() : options.threads;
  optimize::ThreadPool pool(threads - 1);
  const long total = options.end - options.first;
  Evaluation ev;
  // Records grow batch by batch (never all allocated up front): memory
  // follows the samples done, and an interrupted run holds only those.
  // Batches bound the latency of Ctrl-C and of the progress line.
  const long batch = std::max<long>(16, 4L * threads);
  long done = 0;
  while (done < total) {
    if (optimize::StopRequested()) {
      ev.interrupted = true;
      break;
    }
    const long n = std::min(batch, total - done);
    ev.records.resize(static_cast<std::size_t>(done + n));
    pool.ParallelFor(static_cast<int>(n), [&](int k) {
      // Per-thread storage reused across samples: the scenario's knot vector
      // and name keep their capacity.
      thread_local Scenario scratch;
      const long i = done + k;
      ev.records[static_cast<std::size_t>(i)] =
          EvaluateSample(space, nominal, options.seed, options.first + i, scratch);
    });
    done += n;
    if (options.progress) options.progress(done, total);
  }
  ev.records.resize(static_cast<std::size_t>(done));
  ev.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ev;
}

double SampleScore(const SampleRecord& r, double failure_offset_m) {
  if (!r.valid) return -std::numeric_limits<double>::infinity();
  const double m = r.margins.climb_margin_m;
  const double c = failure_offset_m;
  if (r.climbed) {
    // A climb over the corner has a negative touch margin (docs/model.md,
    // section 5) but is still a climb: map it into (0, c) with c exp(m / c),
    // which meets c + m (a clear climb) at m = 0 with the same slope, so the
    // score is continuous and increasing in the margin across that border.
    if (std::isnan(m)) return c;
    return m >= 0.0 ? c + m : c * std::exp(m / c);
  }
  // Every failure alike: a failure's climb margin says nothing of how near
  // it came to climbing (a wheel blocked by the riser records -41 mm, a
  // flip after clearing the corner +5 mm), and a floor at -c keeps a design
  // climbing in no sample the worst a robust constraint can see.
  return -c;
}

}  // namespace stepsynth::robust
