// Shards of a step-height sweep and their merge (issue 25: sweeps that scale
// out). `stepsynth optimise QUESTION PROBLEM.toml --sweep step.height=... --shard K/N`
// solves the heights [floor((K-1) n / N), floor(K n / N)) of the sweep's n:
// contiguous blocks (the rule of the robustness shards, robust/shards.hpp), so
// that within a shard each height is seeded with the answers just below it as
// in one sweep, and shard K's heights can be seeded with the lower shards'
// answers (`--seed-from`). It writes one JSON object:
//   {"kind": "sweep_shard", "stepsynth_sweep_shard": 1, "shard": K, "shards": N,
//    "first": i0, "end": i1, "complete": bool (false: interrupted),
//    "header": {"objective", "sweep": {key, from, to, step}, "heights": n, "units", ...},
//    "name": the sweep's name (that of its lowest height's problem),
//    "seeded_from": [{"file", "step_height"}, ...] (the priors it was given),
//    "frontier": [its heights' points, as SweepToJson writes them]}
// The header says which sweep a shard belongs to; the caller adds what else
// identifies one (commands/sweep_shard_run.hpp: the question, the problem's
// files, the options); shards merge only with an identical header.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/units.hpp"
#include "problems/questions.hpp"
#include "problems/sweep_pass.hpp"

namespace stepsynth::problems {

/// The shard format this stepsynth writes and reads.
inline constexpr int kSweepShardFormat = 1;

/// Heights [first, end) of shard `shard` (1-based) of `shards` over `heights` heights.
std::pair<std::size_t, std::size_t> SweepShardRange(std::size_t heights, int shard, int shards);

/// The header keys this layer reads: the objective's name, the sweep, its
/// height count and the unit system of the names and the table.
nlohmann::json SweepShardBaseHeader(const ProblemSpec& spec, const SweepSpec& sweep);

/// The shard file of `answers` (those of SweepShardRange(header "heights", shard, shards),
/// fewer when interrupted: then complete = false).
nlohmann::json SweepShardToJson(const nlohmann::json& header, int shard, int shards, const std::vector<Answer>& answers,
                                const SweepSpec& sweep, const nlohmann::json& seeded_from);

/// True for a JSON object that says it is a sweep shard.
bool IsSweepShard(const nlohmann::json& j);

/// The shards of one sweep, merged: every height's point, lowest first.
struct MergedSweep {
  nlohmann::json header;
  std::string name;                    ///< the sweep's name (shard 1's)
  std::vector<nlohmann::json> points;  ///< SweepToJson's frontier points
};

/// Merges parsed shard files (`names` for messages). Throws
/// std::invalid_argument naming the file when a file is not a sweep shard or
/// of another format, incomplete, from another sweep (its header differs
/// from the first file's), a shard given twice, with heights other than its
/// shard's, and naming the missing shards when some are missing.
MergedSweep MergeSweepShards(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names);

/// The merged sweep as one `--sweep` run writes it (SweepToJson).
nlohmann::json MergedSweepJson(const MergedSweep& merged);

/// The points as Answers for the frontier's check and repair
/// (problems/frontier.hpp): the summary's feasible, x and objective, the
/// step height and the verdict; with `spec`, also the problem at each height
/// (SpecAtHeight) and the design as a scenario (Space().Apply(x)), enough
/// for RepairFrontier to search them again.
std::vector<Answer> AnswersFromPoints(const std::vector<nlohmann::json>& points, Objective objective,
                                      const ProblemSpec* spec = nullptr);

/// The objective the header names. Throws std::invalid_argument for an unknown one.
Objective ObjectiveOfHeader(const nlohmann::json& header);

/// The merged frontier's check without its repair: NonMonotonePoints
/// (problems/frontier.hpp) of the points; each such point's frontier_note
/// (appended to one it has) says which step above it needs less, and that
/// `repair_hint` searches it again.
std::vector<std::size_t> NoteNonMonotone(MergedSweep& merged, const std::string& repair_hint);

/// The merged table: step height, objective, feasible, MuJoCo, verified,
/// verdict (SweepTable's columns, from the JSON), then the frontier notes;
/// lengths in `units`, or (unset) in the system the shards' problem file was
/// written in (their header's).
std::string MergedSweepTable(const MergedSweep& merged, std::optional<UnitSystem> units = std::nullopt);

/// The feasible designs a file holds, for `--seed-from`: a sweep shard's or a
/// sweep's points, or an optimise answer (its scenario's step height). Throws
/// std::invalid_argument naming the file when it is none of these or its
/// free variables are not `spec`'s, in its order.
std::vector<PriorDesign> PriorDesignsFromJson(const nlohmann::json& j, const ProblemSpec& spec, const std::string& name);

}  // namespace stepsynth::problems
