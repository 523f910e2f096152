#include "robust/shards.hpp"

#include <algorithm>
#include <limits>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/result.hpp"
#include "io/digest.hpp"
#include "robust/summary.hpp"

namespace stepsynth::robust {

namespace {

using nlohmann::json;

/// The shard format this stepsynth writes and reads (2: the header's digest
/// and the records_digest).
constexpr int kShardFormat = 2;

json RecordToJson(const SampleRecord& r) {
  json values = json::array();
  for (double v : r.values) values.push_back(NumberToJson(v));
  json j = {{"sample", r.index}, {"values", values}, {"outcome", r.outcome}, {"climbed", r.climbed},
            {"margins", MarginsToJson(r.margins)}};
  if (!r.valid) j["message"] = r.message;
  return j;
}

/// True for an outcome name a record may hold: an Outcome or kInvalidSample.
bool KnownOutcome(const std::string& name) {
  if (name == kInvalidSample) return true;
  for (int o = 0; o <= static_cast<int>(Outcome::kSolverFailure); ++o) {
    if (name == ToString(static_cast<Outcome>(o))) return true;
  }
  return false;
}

/// A record, checked to be one a run writes: a known outcome, `climbed`
/// exactly for "climbed", one value per parameter, a message exactly for an
/// invalid sample. Throws std::invalid_argument saying what is wrong.
SampleRecord RecordFromJson(const json& j, std::size_t parameters) {
  static const std::set<std::string> kKeys = {"sample", "values", "outcome", "climbed", "margins", "message",
                                              "scenario_toml"};
  for (const auto& [key, value] : j.items()) {
    if (!kKeys.contains(key)) throw std::invalid_argument(fmt::format("unknown key \"{}\" in a sample record", key.substr(0, 64)));
  }
  SampleRecord r;
  r.index = j.at("sample").get<long>();
  for (const json& v : j.at("values")) r.values.push_back(NumberFromJson(v));
  r.outcome = j.at("outcome").get<std::string>();
  r.climbed = j.at("climbed").get<bool>();
  r.margins = MarginsFromJson(j.at("margins"));
  r.valid = r.outcome != kInvalidSample;
  if (j.contains("message")) r.message = j["message"].get<std::string>();
  if (!KnownOutcome(r.outcome)) {
    throw std::invalid_argument(fmt::format("sample {}: unknown outcome \"{}\"", r.index, r.outcome.substr(0, 64)));
  }
  if (r.climbed != (r.outcome == ToString(Outcome::kClimbed))) {
    throw std::invalid_argument(fmt::format("sample {}: \"climbed\": {} with outcome \"{}\"", r.index, r.climbed, r.outcome));
  }
  for (const double v : r.values) {
    if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("sample {}: a value is not a finite number", r.index));
  }
  if (r.values.size() != parameters) {
    throw std::invalid_argument(
        fmt::format("sample {}: {} values for {} parameters", r.index, r.values.size(), parameters));
  }
  if (r.valid == j.contains("message")) {
    throw std::invalid_argument(fmt::format("sample {}: a \"message\" belongs to an invalid sample, and only to one",
                                            r.index));
  }
  return r;
}

/// The run header as the summary reads it (robust/summary.hpp MakeRunHeader):
/// every key it uses present and of its type, so that a hostile header is an
/// error here, never a missing key in Summarize.
void CheckRunHeader(const json& h) {
  auto need = [](bool ok, std::string_view what) {
    if (!ok) throw std::invalid_argument(fmt::format("malformed run header: {}", what));
  };
  need(h.is_object(), "not an object");
  auto has = [&](const json& j, const char* key, bool (json::*is)() const noexcept) {
    return j.is_object() && j.contains(key) && (j[key].*is)();
  };
  need(has(h, "scenario", &json::is_string), "\"scenario\" is not a string");
  need(has(h, "digest", &json::is_string), "\"digest\" is not a string");
  need(has(h, "seed", &json::is_number_unsigned), "\"seed\" is not an integer >= 0");
  need(has(h, "samples", &json::is_number_unsigned), "\"samples\" is not an integer >= 0");
  need(has(h, "worst_count", &json::is_number_unsigned), "\"worst_count\" is not an integer >= 0");
  need(has(h, "map_bins", &json::is_number_unsigned) && h["map_bins"].get<std::uint64_t>() >= 1 &&
           h["map_bins"].get<std::uint64_t>() <= 1000,
       "\"map_bins\" is not an integer in [1, 1000]");
  need(has(h, "nominal", &json::is_object) && has(h["nominal"], "outcome", &json::is_string) &&
           has(h["nominal"], "climbed", &json::is_boolean) && has(h["nominal"], "margins", &json::is_object),
       "\"nominal\" is not {outcome, climbed, margins}");
  need(has(h, "parameters", &json::is_array), "\"parameters\" is not an array");
  std::set<std::string> names;
  for (const json& p : h["parameters"]) {
    need(has(p, "name", &json::is_string) && has(p, "distribution", &json::is_object) &&
             has(p["distribution"], "kind", &json::is_string),
         "a parameter is not {name, distribution: {kind, ...}, ...}");
    names.insert(p["name"].get<std::string>());
  }
  need(has(h, "map_inputs", &json::is_array) && h["map_inputs"].size() <= 2, "\"map_inputs\" is not a list of two names");
  for (const json& n : h["map_inputs"]) {
    need(n.is_string() && names.contains(n.get<std::string>()), "\"map_inputs\" names no parameter");
  }
  MarginsFromJson(h["nominal"]["margins"]);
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
  std::string lines;
  for (const SampleRecord& r : records) {
    json j = RecordToJson(r);
    if (const auto it = worst_toml.find(r.index); it != worst_toml.end()) j["scenario_toml"] = it->second;
    lines += j.dump() + "\n";
  }
  return json{{"stepsynth_robustness_shard", kShardFormat}, {"shard", shard}, {"shards", shards},
              {"first", first}, {"end", end}, {"complete", complete}, {"header", header},
              {"records_digest", DigestHex(Fnv1a64(lines))}}
             .dump() + "\n" + lines;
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
    std::uint64_t digest = Fnv1a64("");
    std::size_t parameters = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      json j;
      try {
        j = json::parse(line);
      } catch (const json::exception& e) {  // parse_error, or out_of_range for a number too large for a double
        fail(fmt::format("not JSON: {}", e.what()));
      }
      try {
        if (first_line.is_null()) {
          if (!j.contains("stepsynth_robustness_shard")) fail("not a robustness shard (first line has no \"stepsynth_robustness_shard\")");
          if (j.at("stepsynth_robustness_shard") != kShardFormat) {
            fail(fmt::format("shard format {}, this stepsynth reads format {}: rerun the shard with it",
                             j.at("stepsynth_robustness_shard").dump(), kShardFormat));
          }
          first_line = j;
          if (!j.at("complete").get<bool>()) fail("the shard is incomplete (its run was interrupted)");
          // An integer that fits an int: a number out of range (or a float) is
          // a clean error, never a conversion with undefined behaviour.
          auto small_integer = [&](const char* key) {
            const json& v = j.at(key);
            if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > std::numeric_limits<int>::max())
              fail(fmt::format("\"{}\" must be an integer in 1..{}", key, std::numeric_limits<int>::max()));
            return static_cast<int>(v.get<long long>());
          };
          const int k = small_integer("shard");
          const int of = small_integer("shards");
          if (k > of) fail("\"shard\" is not in 1..shards");
          if (f == 0) {
            shards = of, run.header = j.at("header");
            CheckRunHeader(run.header);
          }
          if (of != shards) fail(fmt::format("shard of {} shards, the first file has {}", of, shards));
          if (j.at("header") != run.header) fail("the shard is from another run (scenario, parameters, seed or sample count differ)");
          if (!seen.insert(k).second) fail(fmt::format("shard {}/{} given twice", k, shards));
          const auto [a, b] = ShardRange(run.header.at("samples").get<long>(), k, shards);
          if (j.at("first").get<long>() != a || j.at("end").get<long>() != b) fail("sample range does not match its shard number");
          expect = a, end = b;
          parameters = run.header.at("parameters").size();
          continue;
        }
        digest = Fnv1a64(line + "\n", digest);
        SampleRecord r = RecordFromJson(j, parameters);
        if (r.index != expect) fail(fmt::format("sample {} where sample {} was expected", r.index, expect));
        ++expect;
        if (j.contains("scenario_toml")) run.worst_toml[r.index] = j["scenario_toml"].get<std::string>();
        run.records.push_back(std::move(r));
      } catch (const json::exception& e) {
        fail(fmt::format("malformed shard line: {}", e.what()));
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        if (what.starts_with(names[f] + ":")) throw;
        fail(fmt::format("malformed sample record: {}", what));
      }
    }
    if (first_line.is_null()) fail("empty shard file");
    if (expect != end) fail(fmt::format("holds samples up to {}, the shard ends at {}", expect, end));
    if (first_line.value("records_digest", std::string()) != DigestHex(digest)) {
      fail("the records do not match the shard's records_digest: the file was edited or damaged after it was written");
    }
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
