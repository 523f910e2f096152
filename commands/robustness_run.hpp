// The work of `stepsynth robustness`, without flags or files: the scenario and
// its [uncertainty] table (or the default set) read, the samples of one shard
// (or all) simulated, and for an unsharded run the summary
// (robust/summary.hpp) and MuJoCo's check of the first samples
// (robust/engine_agreement.hpp). cli/robustness_command.cpp writes it; the
// Python module (python/) returns it. Same inputs, same JSON, byte for byte.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "robust/evaluation.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::commands {

/// The largest sample count: every sample's record is kept (about 200 bytes
/// each), so a run this large is only possible in shards.
inline constexpr long kMaxRobustnessSamples = 1000000000000L;

struct RobustnessRequest {
  std::string scenario_path;
  std::optional<long> samples;          ///< unset: uncertainty.samples (default 1000)
  std::optional<std::uint64_t> seed;    ///< unset: uncertainty.seed (default 1)
  int threads = 0;                      ///< 0: all cores; at most 256
  int shard = 1, shards = 1;            ///< evaluate slice `shard` of `shards` (1-based)
  long worst = 5;                       ///< worst samples kept (>= 0)
  std::string map;                      ///< "X,Y": the outcome map's inputs; empty: the two most sensitive
  long mujoco = 0;                      ///< the first N samples also run in MuJoCo (unsharded only)
  std::function<void(long, long)> progress;         ///< rigid samples (done, total), caller's thread
  /// Makes the MuJoCo samples' progress callback, when those runs start (its clock starts then).
  std::function<std::function<void(long, long)>()> mujoco_progress;
  std::function<void(const std::string&)> note;     ///< the header line ("N uncertain parameters ...")
};

struct RobustnessRun {
  Scenario scenario;             ///< as read
  std::uint64_t seed = 0;
  long samples = 0;
  long first = 0, end = 0;       ///< the shard's sample range
  nlohmann::json header;         ///< robust::MakeRunHeader
  robust::Evaluation evaluation;
  std::map<long, std::string> worst;  ///< sample index -> its scenario TOML
  /// Unsharded runs only: robust::Summarize, with "mujoco_check" when asked
  /// and the run was not interrupted; and the text of that check.
  nlohmann::json summary;
  std::string mujoco_text;
};

/// The scenario file and its [uncertainty] table (`defaulted`: it has none,
/// so DefaultUncertainty()'s). Throws InputError (unreadable file) or
/// std::invalid_argument (bad content; the message names the file).
std::pair<Scenario, robust::UncertaintyModel> LoadScenarioAndUncertainty(const std::string& path, bool& defaulted);

/// Runs the request. Throws InputError or std::invalid_argument (bad input,
/// the message names the file or the option as the CLI spells it),
/// std::runtime_error (out of memory: lower --samples or shard). Stops early,
/// with what it has (evaluation.interrupted), on optimize::StopRequested().
RobustnessRun RunRobustness(const RobustnessRequest& request);

}  // namespace stepsynth::commands
