// The work of `stepsynth optimise QUESTION PROBLEM.toml` and `stepsynth
// compare DESIGNS.toml`, without flags or files: the problem file read, the
// command-line options applied over its [solver] table, the question solved
// (or swept over the step height), rendered as the CLI prints and writes it.
// cli/optimise_command.cpp and the Python module (python/) both call these.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "problems/problem_spec.hpp"
#include "problems/questions.hpp"

namespace stepsynth::commands {

/// The command-line options of `optimise` (unset: the problem file's value).
/// Values are checked as CLI11 checks the flags, with the flag's name in the message.
struct OptimiseOptions {
  std::optional<std::string> strategy;   ///< --strategy synthesis|backend
  std::optional<std::string> polish;     ///< --polish gradient|ipopt|mma|cobyla (solver.polish: the synthesis's polish)
  std::optional<std::string> backend;    ///< --backend nlopt|ipopt (selects the backend strategy)
  std::optional<std::string> algorithm;  ///< --algorithm NAME (selects the backend strategy)
  std::optional<long> max_evaluations;   ///< --max-evaluations, [1, 1e8]
  std::optional<long> starts;            ///< --starts, [1, 1e4]
  std::optional<long> threads;           ///< --threads, [0, 256]
  std::optional<long long> seed;         ///< --seed, [0, 2^32 - 1]
  std::optional<double> max_time;        ///< --max-time, s, [1e-3, 1e7]
  std::optional<std::string> sweep;      ///< --sweep step.height=FROM:TO:STEP
  bool quiet = false;                    ///< --quiet: no progress on stderr
  bool no_mujoco = false;                ///< --no-mujoco: verify in the rigid model only
  std::optional<std::string> units;      ///< --units si|imperial (unset: the problem files' system)
  /// --no-slider: the robot without its slider (problems/no_slider.hpp:
  /// slider.locked, a negligible mass, no slider.* variable); not with shortest-slider.
  bool no_slider = false;
  /// --shard K/N (with --sweep): only the heights [floor((K-1) n / N), floor(K n / N))
  /// of the sweep's n, written as a shard for `stepsynth merge` (commands/sweep_shard_run.hpp).
  std::optional<std::string> shard;
  /// --seed-from FILE... (with --shard): the feasible designs of earlier shards,
  /// sweeps or answers seed every taller height of the shard.
  std::vector<std::string> seed_from;
};

/// "shortest-slider", "min-accel" or "tallest-step" (also with '_'); else InputError.
problems::Question ParseQuestion(const std::string& name);

/// The problem file with the options applied and MuJoCo attached as the
/// confirming engine. Throws InputError / std::invalid_argument on bad input.
problems::ProblemSpec LoadOptimiseProblem(const std::string& path, problems::Question question,
                                          const OptimiseOptions& options);

/// An answer (or a sweep's answers) as the CLI renders it.
struct OptimiseRun {
  bool swept = false;
  std::vector<problems::Answer> answers;  ///< one unless swept
  std::string text;                       ///< what the CLI prints (Answer::Report or the sweep table)
  nlohmann::json json;                    ///< what --json writes
};

/// Solves the problem (problems::SolveWithStarts, or problems::Sweep
/// when options.sweep is set, or one shard of the sweep when options.shard is:
/// RunSweepShard, which digests the files of `problem_path`). Stops with the
/// best point so far on optimize::StopRequested(). With options.no_slider the
/// text begins, and the JSON has "no_slider": true, to say the slider is locked.
OptimiseRun RunOptimise(const problems::ProblemSpec& spec, const OptimiseOptions& options,
                        const std::string& problem_path = {});

/// `compare`: the designs file simulated side by side, MuJoCo asked unless
/// `no_mujoco`. Throws InputError / std::invalid_argument on bad input.
struct CompareRun {
  std::vector<problems::ComparedDesign> designs;
  std::string text;     ///< the table the CLI prints
  nlohmann::json json;  ///< what --json writes
};
/// The table is printed in `units` (unset: the designs file's and its files' system);
/// `progress`: a line on stderr per stage of each design (LoadAndCompare).
CompareRun RunCompare(const std::string& designs_path, bool no_mujoco, const std::optional<std::string>& units,
                      bool progress);

}  // namespace stepsynth::commands
