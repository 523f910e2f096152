#include "robust/importance_sampling.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"
#include "robust/evaluation.hpp"
#include "robust/sampling.hpp"
#include "robust/standard_space.hpp"

namespace stepsynth::robust {
namespace {

/// What one draw did: 0 safe, 1 failed, 2 an invalid scenario (a failure, as in Monte Carlo).
enum DrawOutcome : int { kSafe = 0, kFailed = 1, kInvalid = 2 };

/// The draw ids: distinct from every parameter name's (ParameterId of a
/// name the uncertainty table cannot declare), so the mixture's draws are
/// independent of the plain samples' of the same seed.
std::uint64_t ComponentId() { return ParameterId("importance_sampling:component"); }
std::uint64_t CoordinateId(int j) { return ParameterId(fmt::format("importance_sampling:u[{}]", j)); }

/// Draw `index` of the mixture: the component by one uniform, then
/// u = c_k + z with z standard normal by the inverse CDF, coordinate by coordinate.
void MixtureDraw(const std::vector<std::vector<double>>& centres, double defensive_share, std::uint64_t seed,
                 long index, std::vector<double>& u) {
  const auto i = static_cast<std::uint64_t>(index);
  const double pick = UniformDraw(seed, i, ComponentId());
  const std::vector<double>* centre = nullptr;
  if (!centres.empty() && pick >= defensive_share) {
    const double share = (1.0 - defensive_share) / static_cast<double>(centres.size());
    const auto k = std::min(centres.size() - 1, static_cast<std::size_t>((pick - defensive_share) / share));
    centre = &centres[k];
  }
  for (std::size_t j = 0; j < u.size(); ++j) {
    u[j] = NormalQuantile(UniformDraw(seed, i, CoordinateId(static_cast<int>(j))));
    if (centre) u[j] += (*centre)[j];
  }
}

}  // namespace

bool ImportanceSamplingOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string message) {
    if (error) *error = std::move(message);
    return false;
  };
  if (samples < 1 || samples > 100000000) return fail(fmt::format("samples = {}: must be in [1, 100000000]", samples));
  if (threads < 0 || threads > optimize::ThreadPool::kMaxWorkers)
    return fail(fmt::format("threads = {}: must be in [0, {}]", threads, optimize::ThreadPool::kMaxWorkers));
  if (!(defensive_share > 0.0 && defensive_share <= 1.0))
    return fail(fmt::format("defensive_share = {:.6g}: must be in (0, 1]", defensive_share));
  return true;
}

double ImportanceWeight(std::span<const double> u, const std::vector<std::vector<double>>& centres,
                        double defensive_share) {
  if (centres.empty()) return 1.0;
  // h(u) / phi(u) = pi_0 + sum_k pi_k phi(u - c_k) / phi(u), and
  // phi(u - c) / phi(u) = exp(c . u - |c|^2 / 2).
  const double share = (1.0 - defensive_share) / static_cast<double>(centres.size());
  double ratio = defensive_share;
  for (const std::vector<double>& c : centres) ratio += share * std::exp(Dot(c, u) - 0.5 * Dot(c, c));
  return 1.0 / ratio;
}

ImportanceSamplingEstimate EstimateByImportanceSampling(
    int dimension, const std::vector<std::vector<double>>& centres, const ImportanceSamplingOptions& options,
    const std::function<bool(std::span<const double> u, long index)>& fails) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("importance sampling: " + error);
  if (dimension < 1) throw std::invalid_argument("importance sampling: needs at least one continuous input");
  for (const std::vector<double>& c : centres)
    if (static_cast<int>(c.size()) != dimension)
      throw std::invalid_argument(fmt::format("importance sampling: a centre has {} coordinates, the space {}",
                                              c.size(), dimension));
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads <= 0 ? optimize::ThreadPool::HardwareThreads() : options.threads;
  optimize::ThreadPool pool(threads - 1);
  std::vector<double> values;  // 1_fail w per draw, by index
  std::vector<char> failed;
  const long batch = std::max<long>(16, 4L * threads);
  ImportanceSamplingEstimate e;
  long done = 0;
  while (done < options.samples) {
    if (optimize::StopRequested()) {
      e.interrupted = true;
      break;
    }
    const long n = std::min(batch, options.samples - done);
    values.resize(static_cast<std::size_t>(done + n));
    failed.resize(static_cast<std::size_t>(done + n));
    pool.ParallelFor(static_cast<int>(n), [&](int k) {
      const long i = done + k;
      std::vector<double> u(static_cast<std::size_t>(dimension));
      MixtureDraw(centres, options.defensive_share, options.seed, i, u);
      const bool f = fails(u, i);
      failed[static_cast<std::size_t>(i)] = f ? 1 : 0;
      values[static_cast<std::size_t>(i)] = f ? ImportanceWeight(u, centres, options.defensive_share) : 0.0;
    });
    done += n;
  }
  e.samples = done;
  double sum = 0.0, sum_sq = 0.0;
  for (long i = 0; i < done; ++i) {
    const double v = values[static_cast<std::size_t>(i)];
    sum += v;
    sum_sq += v * v;
    e.failing_draws += failed[static_cast<std::size_t>(i)];
  }
  if (done > 0) {
    const double n = static_cast<double>(done);
    e.probability = sum / n;
    const double variance = done > 1 ? std::max(0.0, (sum_sq - n * e.probability * e.probability) / (n - 1.0)) : 0.0;
    e.standard_error = std::sqrt(variance / n);
    e.interval95 = {std::max(0.0, e.probability - 1.96 * e.standard_error),
                    std::min(1.0, e.probability + 1.96 * e.standard_error)};
    e.effective_failures = sum_sq > 0.0 ? sum * sum / sum_sq : 0.0;
  }
  e.centres = centres;
  e.defensive_share = options.defensive_share;
  e.seed = options.seed;
  e.threads = threads;
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

ImportanceSamplingEstimate EstimateFailureByImportanceSampling(const Scenario& nominal, const SampleSpace& space,
                                                               const ClimbCounting& counting,
                                                               const ClimbReliability& form,
                                                               const ImportanceSamplingOptions& options) {
  // The coordinates of u are the reliability analysis's (StandardCoordinates).
  const std::vector<Parameter>& ps = space.parameters();
  const std::vector<std::size_t> coordinates = StandardCoordinates(ps);
  const int dimension = static_cast<int>(coordinates.size());
  auto usable = [&](const FormSummary& f) {
    return std::isfinite(f.beta) && static_cast<int>(f.design_point.size()) == dimension &&
           (f.termination == FormTermination::kConverged || f.termination == FormTermination::kMaxIterations);
  };
  std::vector<std::vector<double>> centres;
  if (usable(form.form)) centres.push_back(form.form.design_point);
  if (form.second_mode && form.second_mode_distinct && form.second_mode->converged() && usable(*form.second_mode))
    centres.push_back(form.second_mode->design_point);
  std::atomic<long> invalid{0};  // a sum: the same on any number of threads
  ImportanceSamplingEstimate e = EstimateByImportanceSampling(
      dimension, centres, options, [&](std::span<const double> u, long index) {
        thread_local Scenario scratch;
        std::vector<double> draws;
        // The discrete inputs keep the draws of the plain sample `index`.
        space.Draw(options.seed, static_cast<std::uint64_t>(index), draws);
        for (int j = 0; j < dimension; ++j)
          draws[coordinates[static_cast<std::size_t>(j)]] =
              DrawOfStandard(ps[coordinates[static_cast<std::size_t>(j)]].distribution, u[static_cast<std::size_t>(j)]);
        const SampleRecord rec = EvaluateDraws(space, nominal, draws, index, scratch);
        if (!rec.valid) invalid.fetch_add(1, std::memory_order_relaxed);
        return !(rec.valid && counting.Counts(rec.climbed, rec.margins));
      });
  e.invalid = invalid.load();
  return e;
}

nlohmann::json ImportanceSamplingToJson(const ImportanceSamplingEstimate& e) {
  return {{"samples", e.samples},
          {"failing_draws", e.failing_draws},
          {"invalid", e.invalid},
          {"probability", e.probability},
          {"standard_error", e.standard_error},
          {"interval95", {e.interval95.first, e.interval95.second}},
          {"effective_failures", e.effective_failures},
          {"centres", e.centres},
          {"defensive_share", e.defensive_share},
          {"seed", e.seed},
          {"threads", e.threads},
          {"interrupted", e.interrupted},
          {"wall_time_s", e.wall_time_s}};
}

std::string ImportanceSamplingText(const ImportanceSamplingEstimate& e) {
  return fmt::format(
      "  importance sampling about {} design point(s), {:.0f} % plain draws: P_f = {:.4g} +- {:.2g} (95 % {:.4g} .. "
      "{:.4g}); {} of {} draws failed ({} invalid), effective failures {:.1f}; {:.2f} s on {} thread(s){}\n",
      e.centres.size(), 100.0 * e.defensive_share, e.probability, e.standard_error, e.interval95.first,
      e.interval95.second, e.failing_draws, e.samples, e.invalid, e.effective_failures, e.wall_time_s, e.threads,
      e.interrupted ? " (interrupted)" : "");
}

}  // namespace stepsynth::robust
