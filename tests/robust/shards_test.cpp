#include "robust/shards.hpp"

#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "robust/summary.hpp"
#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

using testing::ClimbingExample;
using testing::Uniform;

struct Fixture {
  Scenario sc = ClimbingExample();
  UncertaintyModel model;
  std::unique_ptr<SampleSpace> space;
  nlohmann::json header;
  long n = 9;
  std::uint64_t seed = 5;

  Fixture() {
    model.inputs = {Uniform(Target::kStepGap, -0.008, 0.008),
                    Uniform(Target::kTireFriction, 0.7, 1.0, Mode::kAbsolute)};
    space = std::make_unique<SampleSpace>(sc, model);
    SummaryOptions so;
    so.worst_count = 3;
    header = MakeRunHeader(*space, sc, Simulate(sc), seed, n, so);
  }
  std::vector<SampleRecord> Records(long first, long end) const {
    EvaluationOptions o;
    o.seed = seed, o.first = first, o.end = end, o.threads = 1;
    return EvaluateSamples(*space, sc, o).records;
  }
  std::map<long, std::string> Worst(const std::vector<SampleRecord>& r) const {
    std::map<long, std::string> out;
    for (long i : WorstIndices(r, 3)) out[i] = ScenarioToToml(SampleScenario(*space, sc, seed, i));
    return out;
  }
  std::string Shard(int k, int shards) const {
    const auto [a, b] = ShardRange(n, k, shards);
    const auto r = Records(a, b);
    return ShardToJsonLines(header, k, shards, a, b, true, r, Worst(r));
  }
};

TEST(Shards, RangesPartitionTheSamples) {
  long next = 0;
  for (int k = 1; k <= 7; ++k) {
    const auto [a, b] = ShardRange(100, k, 7);
    EXPECT_EQ(a, next);
    EXPECT_GE(b, a);
    next = b;
  }
  EXPECT_EQ(next, 100);
  EXPECT_EQ(ParseShard("2/3"), std::make_pair(2, 3));
  for (const char* bad : {"0/3", "4/3", "1", "a/b", "1/0", "1/3x"}) EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
}

TEST(Shards, MergeEqualsOneRunByteForByte) {
  const Fixture f;
  const auto all = f.Records(0, f.n);
  const std::string single = Summarize(f.header, all, f.Worst(all), false).dump(2);
  // Shards given out of order.
  const MergedRun run = MergeShards({f.Shard(3, 3), f.Shard(1, 3), f.Shard(2, 3)}, {"c", "a", "b"});
  EXPECT_EQ(Summarize(run.header, run.records, run.worst_toml, false).dump(2), single);
  const nlohmann::json s = nlohmann::json::parse(single);
  for (const auto& w : s["worst"]) EXPECT_TRUE(w["scenario_toml"].is_string());
}

TEST(Shards, MergeRejectsMissingRepeatedForeignAndTruncatedShards) {
  const Fixture f;
  const std::string s1 = f.Shard(1, 2), s2 = f.Shard(2, 2);
  auto message = [](const std::vector<std::string>& texts) {
    try {
      MergeShards(texts, std::vector<std::string>(texts.size(), "shard.jsonl"));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({s1}).find("missing shard(s) 2/2"), std::string::npos);
  EXPECT_NE(message({s1, s1}).find("given twice"), std::string::npos);
  Fixture g;
  g.seed = 6;
  g.header["seed"] = 6;
  EXPECT_NE(message({s1, g.Shard(2, 2)}).find("another run"), std::string::npos);
  const std::string truncated = s2.substr(0, s2.rfind('\n', s2.size() - 2) + 1);
  EXPECT_NE(message({s1, truncated}).find("holds samples up to"), std::string::npos);
  EXPECT_NE(message({s1, "{\"x\": 1}\n"}).find("not a robustness shard"), std::string::npos);
}

/// The merge error for `texts`, or "" when they merge.
std::string MergeError(const std::vector<std::string>& texts) {
  try {
    MergeShards(texts, std::vector<std::string>(texts.size(), "shard.jsonl"));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// A shard with every occurrence of `from` in its records (not its header
/// line) replaced by `to`.
std::string Replaced(const std::string& shard, const std::string& from, const std::string& to) {
  const std::size_t body = shard.find('\n') + 1;
  std::string text = shard.substr(body);
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return shard.substr(0, body) + text;
}

/// Shards are checked by their header's digest of the whole scenario, not its
/// name: another duration under the same name is another run.
TEST(Shards, MergeRejectsAShardOfAnotherScenarioWithTheSameName) {
  const Fixture f;
  Fixture g;
  g.sc.simulation.duration_s += 1.0;
  g.header = MakeRunHeader(*g.space, g.sc, Simulate(g.sc), g.seed, g.n, SummaryOptions{.worst_count = 3});
  ASSERT_EQ(g.header["scenario"], f.header["scenario"]);
  EXPECT_NE(MergeError({f.Shard(1, 2), g.Shard(2, 2)}).find("another run"), std::string::npos);
}

/// Every record is validated, and the records are checksummed: an unknown
/// outcome, "climbed" disagreeing with the outcome, or every outcome
/// rewritten to climbed is refused, never counted.
TEST(Shards, MergeValidatesEveryRecordAndItsChecksum) {
  const Fixture f;
  const std::string s1 = f.Shard(1, 2), s2 = f.Shard(2, 2);
  ASSERT_EQ(MergeError({s1, s2}), "");
  ASSERT_NE(s2.find("\"outcome\":\""), std::string::npos);
  // Tampered records (the digest is left as written).
  const std::size_t body = s2.find('\n') + 1;
  const std::size_t at = s2.find("\"outcome\":\"", body);
  const std::string outcome = s2.substr(at, s2.find('"', at + 11) + 1 - at);  // "outcome":"NAME"
  const std::string unknown = MergeError({s1, Replaced(s2, outcome, "\"outcome\":\"teleported\"")});
  EXPECT_NE(unknown.find("unknown outcome"), std::string::npos) << unknown << " / " << outcome;
  const std::string mixed = Replaced(s2, "\"climbed\":false", "\"climbed\":true");
  ASSERT_NE(mixed, s2) << "the fixture needs a failed sample";
  const std::string disagreeing = MergeError({s1, mixed});
  EXPECT_NE(disagreeing.find("\"climbed\": true with outcome"), std::string::npos) << disagreeing;
  // Every outcome rewritten to climbed, consistently: only the checksum sees it.
  std::string all_climbed = mixed;
  for (const char* o : {"flipped_backward", "flipped_forward", "front_blocked", "rear_blocked", "stalled", "fell_back",
                        "airborne", "timeout"}) {
    all_climbed = Replaced(all_climbed, std::string("\"outcome\":\"") + o + "\"", "\"outcome\":\"climbed\"");
  }
  const std::string checksum = MergeError({s1, all_climbed});
  EXPECT_NE(checksum.find("records_digest"), std::string::npos) << checksum;
  // A record with a value count other than the parameters'.
  const std::string values = s2.substr(s2.find("\"values\":[", s2.find('\n')));
  const std::string list = values.substr(0, values.find(']') + 1);
  EXPECT_NE(MergeError({s1, Replaced(s2, list, "\"values\":[1]")}).find("values for 2 parameters"), std::string::npos);
}

}  // namespace
}  // namespace stepsynth::robust
