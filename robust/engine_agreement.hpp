// A second engine's verdict on sampled scenarios: how often MuJoCo (or any
// engine the caller attaches) agrees with the rigid model on the samples of a
// robustness run, and the probability that a sample climbs in both. The
// rigid P(climbed) is an estimate of one model; this is the check of it by an
// independent one (`stepsynth robustness --mujoco N`).
//
// robust/ does not link MuJoCo (docs/architecture.md): the engine is a
// function object the cli attaches (commands/mujoco_opinion.hpp).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/result.hpp"
#include "robust/evaluation.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// The other engine's outcome of one scenario; it may throw (counted as an error).
using OutcomeEngine = std::function<Outcome(const Scenario&)>;

/// Rigid against engine on the first `samples` valid records of a run.
struct EngineAgreement {
  std::string engine;        ///< e.g. "MuJoCo 2.2.2"
  long samples = 0;          ///< samples run in both engines
  long both_climbed = 0;
  long rigid_only = 0;       ///< rigid climbed, the engine did not: a climb the engine does not confirm
  long engine_only = 0;      ///< the engine climbed, rigid did not
  long neither = 0;
  long errors = 0;           ///< samples the engine could not run (not counted above)
  long first_sample = 0;     ///< index of the first sample asked
  long last_sample = -1;     ///< index of the last sample asked
  double wall_time_s = 0.0;  ///< the engine's runs, s
  /// The samples whose verdicts differ, by index: which ones to look at.
  struct Disagreement {
    long sample = 0;
    std::string rigid;   ///< the rigid outcome, ToString(Outcome)
    std::string engine;  ///< the engine's outcome
    double rigid_climb_margin = 0.0;  ///< m
  };
  std::vector<Disagreement> disagreements;

  long agree() const { return both_climbed + neither; }
  /// Fraction of the asked samples that climb in both engines, with its 95 % Wilson interval.
  double both_probability() const { return samples > 0 ? static_cast<double>(both_climbed) / samples : 0.0; }
  std::pair<double, double> both_wilson95() const;
  /// The engine's own P(climbed) on the asked samples (whatever the rigid
  /// model said), with its 95 % Wilson interval.
  long engine_climbed() const { return both_climbed + engine_only; }
  double engine_probability() const { return samples > 0 ? static_cast<double>(engine_climbed()) / samples : 0.0; }
  std::pair<double, double> engine_wilson95() const;
};

/// Runs `engine` on the scenario of each of the first `count` valid records
/// (by index; records from EvaluateSamples on `space`, `nominal`, `seed`) on
/// `threads` threads (the caller included; 0: all hardware threads; more than
/// one needs an engine that is safe to call concurrently). Stops early, with
/// the samples done, when optimize::StopRequested(). `progress` (may be empty)
/// is called with (done, count), one call at a time. The samples run in
/// chunks of kEngineChunk, in order; after each chunk, `give_up` (may be
/// empty) sees the counts so far and may end the run (e.g. once the engine
/// has failed too often for a requirement to hold). The counts do not depend
/// on the threads.
EngineAgreement CompareWithEngine(const SampleSpace& space, const Scenario& nominal, std::uint64_t seed,
                                  std::span<const SampleRecord> records, long count, const std::string& engine_name,
                                  const OutcomeEngine& engine, const std::function<void(long, long)>& progress = {},
                                  int threads = 1, const std::function<bool(const EngineAgreement&)>& give_up = {});
inline constexpr long kEngineChunk = 20;

/// {"engine", "samples", "first_sample", "last_sample", "both_climbed", "rigid_only",
///  "engine_only", "neither", "agree", "errors", "both_probability", "both_wilson95", "wall_time",
///  "disagreements": [{"sample", "rigid", "engine", "rigid_climb_margin_m"}]}
nlohmann::json ToJson(const EngineAgreement& a);

/// Two lines for the terminal.
std::string AgreementText(const EngineAgreement& a);

}  // namespace stepsynth::robust
