// The sharded sweep of `stepsynth optimise QUESTION PROBLEM.toml --sweep ...
// --shard K/N [--seed-from FILE...]` and the merge of its shards
// (`stepsynth merge`), without flags or files (problems/sweep_shards.hpp has
// the format; docs/synthesis.md "Sweeps that scale out" the workflow).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands/optimise_run.hpp"
#include "problems/sweep_shards.hpp"

namespace stepsynth::commands {

/// A shard's header: problems::SweepShardBaseHeader with the question, the
/// FNV-1a 64 digest of the bytes of the problem's files (the problem file and
/// its base scenario: where they lie does not matter), and every option that
/// changes an answer (OptimiseOptions but threads, quiet, shard and
/// seed_from: the answers do not depend on the thread count, and a shard's
/// seeds are its own business, listed in its "seeded_from").
nlohmann::json SweepShardHeader(const problems::ProblemSpec& spec, const problems::SweepSpec& sweep,
                                const OptimiseOptions& options, const std::string& problem_path);

/// The options a header records, to search the merged frontier again with them.
OptimiseOptions OptionsOfShardHeader(const nlohmann::json& header);

/// The feasible designs of every `--seed-from` file (problems::PriorDesignsFromJson);
/// `seeded_from` gets {"file", "step_height"} of each. Throws InputError
/// naming an unreadable file, std::invalid_argument a file of another problem.
std::vector<problems::PriorDesign> LoadPriorDesigns(const std::vector<std::string>& paths,
                                                    const problems::ProblemSpec& spec, nlohmann::json* seeded_from);

/// `--shard K/N` of `--sweep`: the shard's heights solved upwards
/// (problems::SweepUpward, seeded also with the --seed-from designs below
/// them), not repaired (the merge checks the whole frontier). Throws
/// InputError for a bad --shard or more shards than heights.
OptimiseRun RunSweepShard(const problems::ProblemSpec& spec, const OptimiseOptions& options,
                          const std::string& problem_path);

/// `stepsynth merge SHARDS...` of sweep shards.
struct MergeSweepRun {
  std::string text;                      ///< the frontier table, its notes and what the check found
  nlohmann::json json;                   ///< what one `--sweep` run writes (SweepToJson)
  std::vector<std::size_t> non_monotone; ///< NonMonotonePoints of the written frontier
};

/// Merges the parsed `shards` (`names` for messages) and checks the
/// frontier's monotonicity (problems/frontier.hpp). Without `repair_problem`
/// a non-monotone point is only reported: its frontier_note and the text say
/// so and give the command that searches it again. With it (the problem file
/// the shards ran, checked against their header), RepairFrontier searches
/// them again as one sweep does, with the shards' options and `threads`.
/// The table's lengths are in `units` (`--units`), else in the shards' own.
MergeSweepRun RunMergeSweep(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names,
                            const std::optional<std::string>& repair_problem, std::optional<long> threads, bool quiet,
                            std::optional<UnitSystem> units = std::nullopt);

}  // namespace stepsynth::commands
