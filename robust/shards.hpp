// Shards of a robustness run as JSON Lines, and their merge.
//
// `stepsynth robustness --shard K/N` (K in 1..N) evaluates the samples
// [floor((K-1) S / N), floor(K S / N)) of S and writes one JSON object per line:
//   line 1: {"stepsynth_robustness_shard": 2, "shard": K, "shards": N,
//            "first": i0, "end": i1, "complete": bool, "header": MakeRunHeader(...),
//            "records_digest": FNV-1a 64 (io/digest.hpp) of every following line, newlines included}
//   then one line per sample, by index:
//            {"sample": i, "values": [...], "outcome": s, "climbed": b,
//             "margins": {...}, "message": s (invalid samples only),
//             "scenario_toml": s (the shard's own worst samples only)}
// Non-finite numbers are written as "inf", "-inf", "nan" (NumberToJson), so
// every double reads back to the identical value. A shard's worst samples
// include every sample among the run's worst that falls in it, so the merge
// has every worst scenario.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "robust/evaluation.hpp"

namespace stepsynth::robust {

/// Samples [first, end) of shard `shard` (1-based) out of `shards`.
std::pair<long, long> ShardRange(long samples, int shard, int shards);

/// Parses "K/N" (1 <= K <= N). Throws std::invalid_argument naming --shard.
std::pair<int, int> ParseShard(const std::string& text);

/// The JSON Lines text of one shard.
std::string ShardToJsonLines(const nlohmann::json& header, int shard, int shards, long first, long end,
                             bool complete, const std::vector<SampleRecord>& records,
                             const std::map<long, std::string>& worst_toml);

/// Everything a set of shards holds, checked to be one whole run.
struct MergedRun {
  nlohmann::json header;
  std::vector<SampleRecord> records;           ///< every sample, by index
  std::map<long, std::string> worst_toml;      ///< the scenarios the shards carried
};

/// Merges shard texts (`names` for messages). Throws std::invalid_argument
/// naming the file and line when a shard is malformed, of another format,
/// incomplete, from another run (its header, with the digest of the whole
/// scenario and uncertainty set, differs), repeated, when samples are missing,
/// when a record is not one a run writes (an unknown outcome, `climbed`
/// disagreeing with the outcome, a value count other than the parameters'),
/// or when the records do not match the shard's records_digest.
MergedRun MergeShards(const std::vector<std::string>& texts, const std::vector<std::string>& names);

}  // namespace stepsynth::robust
