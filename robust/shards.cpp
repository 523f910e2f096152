#include "robust/shards.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "robust/summary.hpp"

namespace stepsynth::robust {

namespace {

using nlohmann::json;

json RecordToJson(const SampleRecord& r) {
  json values = json::array();
  for (double v : r.values) values.push_back(NumberToJson(v));
  json j = {{"sample", r.index}, {"values", values}, {"outcome", r.outcome}, {"climbed", r.climbed},
            {"margins", MarginsToJson(r.margins)}};
  if (!r.valid) j["message"] = r.message;
  return j;
}

SampleRecord RecordFromJson(const json& j) {
  SampleRecord r;
  r.index = j.at("sample").get<long>();
  for (const json& v : j.at("values")) r.values.push_back(NumberFromJson(v));
  r.outcome = j.at("outcome").get<std::string>();
  r.climbed = j.at("climbed").get<bool>();
  r.margins = MarginsFromJson(j.at("margins"));
  r.valid = r.outcome != kInvalidSample;
  if (j.contains("message")) r.message = j["message"].get<std::string>();
  return r;
}

}  // namespace

std::pair<long, long> ShardRange(long samples, int shard, int shards) {
  const auto at = [&](long k) { return static_cast<long>((static_cast<__int128>(samples) * k) / shards); };
  return {at(shard - 1), at(shard)};
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  int k = 0, n = 0;
  auto parse = [](std::string_view s, int& out) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), k) ||
      !parse(std::string_view(text).substr(slash + 1), n) || n < 1 || k < 1 || k > n) {
    throw std::invalid_argument(fmt::format("--shard {}: expected K/N with 1 <= K <= N, e.g. 1/4", text));
  }
  return {k, n};
}

std::string ShardToJsonLines(const json& header, int shard, int shards, long first, long end,
                             bool complete, const std::vector<SampleRecord>& records,
                             const std::map<long, std::string>& worst_toml) {
  std::string out = json{{"stepsynth_robustness_shard", 1}, {"shard", shard}, {"shards", shards},
                         {"first", first}, {"end", end}, {"complete", complete}, {"header", header}}
                        .dump() + "\n";
  for (const SampleRecord& r : records) {
    json j = RecordToJson(r);
    if (const auto it = worst_toml.find(r.index); it != worst_toml.end()) j["scenario_toml"] = it->second;
    out += j.dump() + "\n";
  }
  return out;
}

MergedRun MergeShards(const std::vector<std::string>& texts, const std::vector<std::string>& names) {
  MergedRun run;
  std::set<int> seen;
  int shards = 0;
  for (std::size_t f = 0; f < texts.size(); ++f) {
    std::istringstream in(texts[f]);
    std::string line;
    long line_no = 0;
    auto fail = [&](const std::string& why) -> void {
      throw std::invalid_argument(fmt::format("{}:{}: {}", names[f], line_no, why));
    };
    json first_line;
    long expect = 0, end = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      json j;
      try {
        j = json::parse(line);
      } catch (const json::parse_error& e) {
        fail(fmt::format("not JSON: {}", e.what()));
      }
      try {
        if (first_line.is_null()) {
          if (!j.contains("stepsynth_robustness_shard")) fail("not a robustness shard (first line has no \"stepsynth_robustness_shard\")");
          first_line = j;
          if (!j.at("complete").get<bool>()) fail("the shard is incomplete (its run was interrupted)");
          const int k = j.at("shard").get<int>();
          if (f == 0) shards = j.at("shards").get<int>(), run.header = j.at("header");
          if (j.at("shards").get<int>() != shards) fail(fmt::format("shard of {} shards, the first file has {}", j.at("shards").get<int>(), shards));
          if (j.at("header") != run.header) fail("the shard is from another run (scenario, parameters, seed or sample count differ)");
          if (!seen.insert(k).second) fail(fmt::format("shard {}/{} given twice", k, shards));
          const auto [a, b] = ShardRange(run.header.at("samples").get<long>(), k, shards);
          if (j.at("first").get<long>() != a || j.at("end").get<long>() != b) fail("sample range does not match its shard number");
          expect = a, end = b;
          continue;
        }
        SampleRecord r = RecordFromJson(j);
        if (r.index != expect) fail(fmt::format("sample {} where sample {} was expected", r.index, expect));
        ++expect;
        if (j.contains("scenario_toml")) run.worst_toml[r.index] = j["scenario_toml"].get<std::string>();
        run.records.push_back(std::move(r));
      } catch (const json::exception& e) {
        fail(fmt::format("malformed shard line: {}", e.what()));
      }
    }
    if (first_line.is_null()) fail("empty shard file");
    if (expect != end) fail(fmt::format("holds samples up to {}, the shard ends at {}", expect, end));
  }
  if (static_cast<int>(seen.size()) != shards) {
    std::string missing;
    for (int k = 1; k <= shards; ++k) {
      if (!seen.contains(k)) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, shards);
    }
    throw std::invalid_argument(fmt::format("merge: missing shard(s) {}", missing));
  }
  std::sort(run.records.begin(), run.records.end(),
            [](const SampleRecord& a, const SampleRecord& b) { return a.index < b.index; });
  return run;
}

}  // namespace stepsynth::robust
