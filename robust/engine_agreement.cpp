#include "robust/engine_agreement.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <vector>

#include <fmt/format.h>

#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"
#include "robust/statistics.hpp"

namespace stepsynth::robust {

std::pair<double, double> EngineAgreement::both_wilson95() const {
  return samples > 0 ? WilsonInterval(both_climbed, samples) : std::pair<double, double>{0.0, 1.0};
}

std::pair<double, double> EngineAgreement::engine_wilson95() const {
  return samples > 0 ? WilsonInterval(engine_climbed(), samples) : std::pair<double, double>{0.0, 1.0};
}

EngineAgreement CompareWithEngine(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                                  std::span<const SampleRecord> records, long count, const std::string& engine_name,
                                  const OutcomeEngine& engine, const std::function<void(long, long)>& progress,
                                  int threads, const std::function<bool(const EngineAgreement&)>& give_up) {
  EngineAgreement a;
  a.engine = engine_name;
  const auto start = std::chrono::steady_clock::now();
  std::vector<const SampleRecord*> asked;  // the first `count` valid records, by index
  for (const SampleRecord& r : records) {
    if (static_cast<long>(asked.size()) >= count) break;
    if (r.valid) asked.push_back(&r);  // an invalid sample has no run to compare
  }
  // Each slot: 1 climbed, 0 did not, -1 the engine threw, -2 not run (stop requested).
  std::vector<int> verdicts(asked.size(), -2);
  std::vector<Outcome> outcomes(asked.size(), Outcome::kTimeout);
  std::mutex progress_mutex;
  long done = 0;
  optimize::ThreadPool pool((threads <= 0 ? optimize::ThreadPool::HardwareThreads() : threads) - 1);
  for (std::size_t begin = 0; begin < asked.size(); begin += kEngineChunk) {
    const std::size_t end = std::min(asked.size(), begin + static_cast<std::size_t>(kEngineChunk));
    pool.ParallelFor(static_cast<int>(end - begin), [&](int j) {
      const std::size_t k = begin + static_cast<std::size_t>(j);
      if (optimize::StopRequested()) return;
      Scenario sc = SampleScenario(space, nominal, seed, asked[k]->index);
      sc.simulation.sample_rate_hz = 0.0;
      int verdict = -1;
      try {
        outcomes[k] = engine(sc);
        verdict = outcomes[k] == Outcome::kClimbed ? 1 : 0;
      } catch (const std::exception&) {
      }
      verdicts[k] = verdict;
      std::lock_guard lock(progress_mutex);
      ++done;
      if (progress) progress(done, count);
    });
    bool stopped = false;
    for (std::size_t k = begin; k < end; ++k) {
      const int v = verdicts[k];
      if (v == -2) {  // not run (stop requested): the counts end at the first sample not run
        stopped = true;
        break;
      }
      const SampleRecord& r = *asked[k];
      if (a.samples + a.errors == 0) a.first_sample = r.index;
      a.last_sample = r.index;
      if (v == -1) {
        ++a.errors;
        continue;
      }
      ++a.samples;
      const bool other = v == 1;
      if (r.climbed && other) ++a.both_climbed;
      else if (r.climbed) ++a.rigid_only;
      else if (other) ++a.engine_only;
      else ++a.neither;
      if (r.climbed != other) a.disagreements.push_back({r.index, r.outcome, ToString(outcomes[k]), r.margins.climb_margin_m});
    }
    if (stopped || (give_up && give_up(a))) break;
  }
  a.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

namespace {
nlohmann::json Disagreements(const EngineAgreement& a) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : a.disagreements)
    list.push_back({{"sample", d.sample}, {"rigid", d.rigid}, {"engine", d.engine}, {"rigid_climb_margin_m", d.rigid_climb_margin}});
  return list;
}
}  // namespace

nlohmann::json ToJson(const EngineAgreement& a) {
  const auto w = a.both_wilson95();
  return {{"engine", a.engine},
          {"samples", a.samples},
          {"first_sample", a.first_sample},
          {"last_sample", a.last_sample},
          {"both_climbed", a.both_climbed},
          {"rigid_only", a.rigid_only},
          {"engine_only", a.engine_only},
          {"neither", a.neither},
          {"agree", a.agree()},
          {"errors", a.errors},
          {"both_probability", a.both_probability()},
          {"both_wilson95", {w.first, w.second}},
          {"engine_climbed", a.engine_climbed()},
          {"engine_probability", a.engine_probability()},
          {"engine_wilson95", {a.engine_wilson95().first, a.engine_wilson95().second}},
          {"wall_time", a.wall_time_s},
          {"disagreements", Disagreements(a)}};
}

std::string AgreementText(const EngineAgreement& a) {
  const auto w = a.both_wilson95();
  std::string out = fmt::format(
      "second opinion {} on samples {} to {}: same verdict in {} of {}; climbed in both {}, rigid only {}, {} only {}, "
      "neither {}{}\n",
      a.engine, a.first_sample, a.last_sample, a.agree(), a.samples, a.both_climbed, a.rigid_only, a.engine, a.engine_only,
      a.neither, a.errors > 0 ? fmt::format(" ({} could not be run)", a.errors) : "");
  out += fmt::format("P(climbed in both engines) = {:.4f}  ({} of {}; 95 % Wilson interval {:.4f} .. {:.4f}; {:.1f} s)\n",
                     a.both_probability(), a.both_climbed, a.samples, w.first, w.second, a.wall_time_s);
  return out;
}

}  // namespace stepsynth::robust
