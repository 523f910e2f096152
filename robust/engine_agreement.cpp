#include "robust/engine_agreement.hpp"

#include <chrono>
#include <exception>

#include <fmt/format.h>

#include "optimize/stop.hpp"
#include "robust/statistics.hpp"

namespace stepsynth::robust {

std::pair<double, double> EngineAgreement::both_wilson95() const {
  return samples > 0 ? WilsonInterval(both_climbed, samples) : std::pair<double, double>{0.0, 1.0};
}

EngineAgreement CompareWithEngine(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                                  std::span<const SampleRecord> records, long count, const std::string& engine_name,
                                  const OutcomeEngine& engine, const std::function<void(long, long)>& progress) {
  EngineAgreement a;
  a.engine = engine_name;
  const auto start = std::chrono::steady_clock::now();
  long asked = 0;
  for (const SampleRecord& r : records) {
    if (asked >= count || optimize::StopRequested()) break;
    if (!r.valid) continue;  // no run to compare
    if (asked == 0) a.first_sample = r.index;
    a.last_sample = r.index;
    ++asked;
    Scenario sc = SampleScenario(space, nominal, seed, r.index);
    sc.simulation.sample_rate_hz = 0.0;
    try {
      const bool other = engine(sc) == Outcome::kClimbed;
      ++a.samples;
      if (r.climbed && other) ++a.both_climbed;
      else if (r.climbed) ++a.rigid_only;
      else if (other) ++a.engine_only;
      else ++a.neither;
    } catch (const std::exception&) {
      ++a.errors;
    }
    if (progress) progress(asked, count);
  }
  a.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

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
          {"wall_time", a.wall_time_s}};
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
