#include "problems/sweep_shards.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "io/unit_system.hpp"
#include "problems/frontier.hpp"

namespace stepsynth::problems {

namespace {

using nlohmann::json;

/// The objective a header names (ToString(Objective)); throws for another name.
Objective ObjectiveNamed(const std::string& name) {
  for (Objective o : {Objective::kSliderHeight, Objective::kPeakAccel, Objective::kAccelSquared, Objective::kStepHeight})
    if (name == ToString(o)) return o;
  throw std::invalid_argument(fmt::format("unknown objective \"{}\"", name.substr(0, 64)));
}

SweepSpec SweepOfHeader(const json& header) {
  const json& s = header.at("sweep");
  return SweepSpec{.key = s.at("key").get<std::string>(), .from = s.at("from").get<double>(),
                   .to = s.at("to").get<double>(), .step = s.at("step").get<double>()};
}

UnitSystem UnitsOfHeader(const json& header) {
  return ParseUnitSystem(header.at("units").get<std::string>()).value_or(UnitSystem::kSi);
}

/// The free variables' values of an answer's JSON, checked to be `keys`, in order.
std::vector<double> DesignOf(const json& answer, const std::vector<std::string>& keys, const std::string& name) {
  std::vector<std::string> names;
  std::vector<double> x;
  for (const json& v : answer.at("variables")) {
    names.push_back(v.at("name").get<std::string>());
    x.push_back(v.at("value").get<double>());
  }
  if (names != keys) {
    auto list = [](const std::vector<std::string>& ks) {
      std::string out;
      for (const std::string& k : ks) out += (out.empty() ? "" : ", ") + k;
      return out.empty() ? std::string("none") : out;
    };
    throw std::invalid_argument(fmt::format("{}: its designs' free variables ({}) are not this problem's ({})", name,
                                            list(names), list(keys)));
  }
  return x;
}

}  // namespace

std::pair<std::size_t, std::size_t> SweepShardRange(std::size_t heights, int shard, int shards) {
  const auto at = [&](int k) { return heights * static_cast<std::size_t>(k) / static_cast<std::size_t>(shards); };
  return {at(shard - 1), at(shard)};
}

json SweepShardBaseHeader(const ProblemSpec& spec, const SweepSpec& sweep) {
  return {{"objective", ToString(spec.objective)},
          {"sweep", {{"key", sweep.key}, {"from", sweep.from}, {"to", sweep.to}, {"step", sweep.step}}},
          {"heights", SweepHeights(sweep).size()},
          {"units", ToString(spec.units)}};
}

json SweepShardToJson(const json& header, int shard, int shards, const std::vector<Answer>& answers,
                      const SweepSpec& sweep, const json& seeded_from) {
  const auto [first, end] = SweepShardRange(header.at("heights").get<std::size_t>(), shard, shards);
  const bool interrupted = !answers.empty() && answers.back().summary.status == optimize::Status::kInterrupted;
  const json sweep_json = SweepToJson(answers, sweep);
  return {{"kind", "sweep_shard"},
          {"stepsynth_sweep_shard", kSweepShardFormat},
          {"shard", shard},
          {"shards", shards},
          {"first", first},
          {"end", end},
          {"complete", answers.size() == end - first && !interrupted},
          {"header", header},
          {"name", sweep_json.at("name")},
          {"seeded_from", seeded_from},
          {"frontier", sweep_json.at("frontier")}};
}

bool IsSweepShard(const json& j) { return j.is_object() && j.contains("stepsynth_sweep_shard"); }

MergedSweep MergeSweepShards(const std::vector<json>& shards, const std::vector<std::string>& names) {
  MergedSweep merged;
  std::vector<double> heights;
  std::vector<int> given_by;  // the file of each shard number, -1 while not given
  int count = 0;
  for (std::size_t f = 0; f < shards.size(); ++f) {
    const json& j = shards[f];
    auto fail = [&](const std::string& why) { throw std::invalid_argument(fmt::format("{}: {}", names[f], why)); };
    if (!IsSweepShard(j)) {
      if (j.is_object() && j.value("kind", std::string()) == "sweep") fail("a whole sweep (kind \"sweep\"), not a shard: nothing to merge");
      fail("not a sweep shard (no \"stepsynth_sweep_shard\"; `stepsynth optimise ... --sweep ... --shard K/N` writes them)");
    }
    try {
      if (j.at("stepsynth_sweep_shard") != kSweepShardFormat)
        fail(fmt::format("sweep shard format {}, this stepsynth reads format {}: rerun the shard with it",
                         j.at("stepsynth_sweep_shard").dump(), kSweepShardFormat));
      auto small_integer = [&](const char* key) {
        const json& v = j.at(key);
        if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > std::numeric_limits<int>::max())
          fail(fmt::format("\"{}\" must be an integer in 1..{}", key, std::numeric_limits<int>::max()));
        return static_cast<int>(v.get<long long>());
      };
      const int k = small_integer("shard"), of = small_integer("shards");
      if (k > of) fail("\"shard\" is not in 1..shards");
      if (!j.at("complete").get<bool>()) fail(fmt::format("shard {}/{} is incomplete (its run was interrupted): rerun it", k, of));
      if (f == 0) {
        merged.header = j.at("header");
        ObjectiveNamed(merged.header.at("objective").get<std::string>());
        heights = SweepHeights(SweepOfHeader(merged.header));
        if (merged.header.at("heights").get<std::size_t>() != heights.size())
          fail("the header's \"heights\" is not its sweep's number of heights");
        count = of;
        given_by.assign(static_cast<std::size_t>(of) + 1, -1);
        merged.points.assign(heights.size(), json());
      }
      if (of != count) fail(fmt::format("a shard of {} shards, {} is one of {}", of, names[0], count));
      if (j.at("header") != merged.header)
        fail(fmt::format("from another sweep than {} (the question, problem files, options or heights differ)", names[0]));
      if (given_by[k] >= 0) fail(fmt::format("shard {}/{} given twice (also {})", k, of, names[given_by[k]]));
      given_by[k] = static_cast<int>(f);
      const auto [first, end] = SweepShardRange(heights.size(), k, of);
      if (j.at("first").get<std::size_t>() != first || j.at("end").get<std::size_t>() != end)
        fail(fmt::format("heights [{}, {}) where shard {}/{} has [{}, {})", j.at("first").get<std::size_t>(),
                         j.at("end").get<std::size_t>(), k, of, first, end));
      const json& points = j.at("frontier");
      if (!points.is_array() || points.size() != end - first)
        fail(fmt::format("{} points where shard {}/{} has {} heights", points.size(), k, of, end - first));
      for (std::size_t i = first; i < end; ++i) {
        const json& p = points[i - first];
        if (p.at("step_height").get<double>() != heights[i])
          fail(fmt::format("point {} is at step height {} m, the sweep's height {} is {} m", i - first,
                           p.at("step_height").get<double>(), i + 1, heights[i]));
        merged.points[i] = p;
      }
      if (k == 1) merged.name = j.at("name").get<std::string>();
    } catch (const json::exception& e) {
      fail(fmt::format("malformed sweep shard: {}", e.what()));
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).starts_with(names[f] + ":")) throw;
      fail(fmt::format("malformed sweep shard: {}", e.what()));
    }
  }
  if (shards.empty()) throw std::invalid_argument("merge: no shard files");
  std::string missing;
  for (int k = 1; k <= count; ++k)
    if (given_by[k] < 0) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, count);
  if (!missing.empty()) throw std::invalid_argument(fmt::format("merge: missing sweep shard(s) {} of {}'s sweep", missing, names[0]));
  return merged;
}

json MergedSweepJson(const MergedSweep& merged) {
  return {{"kind", "sweep"},
          {"name", merged.name},
          {"objective", merged.header.at("objective")},
          {"sweep", merged.header.at("sweep")},
          {"frontier", merged.points}};
}

std::vector<Answer> AnswersFromPoints(const std::vector<json>& points, Objective objective, const ProblemSpec* spec) {
  std::vector<Answer> answers;
  for (const json& p : points) {
    Answer a;
    const double h = p.at("step_height").get<double>();
    if (spec) a.spec = SpecAtHeight(*spec, h);
    a.spec.objective = objective;
    a.spec.base.step.height_m = h;
    a.summary.feasible = p.at("feasible").get<bool>();
    a.verified = p.at("verified").get<bool>();
    a.verdict = p.at("verdict").get<std::string>();
    if (p.at("frontier_note").is_string()) a.frontier_note = p["frontier_note"].get<std::string>();
    const json& answer = p.at("answer");
    if (!answer.is_null()) {
      for (const json& v : answer.at("variables")) a.summary.x.push_back(v.at("value").get<double>());
      const json& shown = p.at("objective");
      a.summary.objective = shown.is_number() ? ShownObjective(objective, shown.get<double>())
                                              : std::numeric_limits<double>::quiet_NaN();
    }
    a.best = a.spec.base;
    if (spec && !a.summary.x.empty()) {
      a.best = a.spec.Space().Apply(a.summary.x);
      a.best.name = a.spec.name + " (optimised)";
    }
    answers.push_back(std::move(a));
  }
  return answers;
}

Objective ObjectiveOfHeader(const json& header) { return ObjectiveNamed(header.at("objective").get<std::string>()); }

std::vector<std::size_t> NoteNonMonotone(MergedSweep& merged, const std::string& repair_hint) {
  const Objective objective = ObjectiveOfHeader(merged.header);
  const UnitSystem u = UnitsOfHeader(merged.header);
  const std::vector<Answer> answers = AnswersFromPoints(merged.points, objective);
  auto shown = [&](const Answer& a) {
    return a.summary.feasible ? ObjectiveText(objective, ShownObjective(objective, a.summary.objective), u)
                              : std::string("none feasible");
  };
  const std::vector<std::size_t> points = NonMonotonePoints(answers);
  for (std::size_t i : points) {
    json& note = merged.points[i]["frontier_note"];
    const std::string text = fmt::format(
        "not monotone: needs more than the {} step above it ({} against {}); not searched again by the merge: {}",
        ShowLength(answers[i + 1].spec.base.step.height_m, u), shown(answers[i]), shown(answers[i + 1]), repair_hint);
    note = note.is_string() ? json(note.get<std::string>() + "; " + text) : json(text);
  }
  return points;
}

std::string MergedSweepTable(const MergedSweep& merged, std::optional<UnitSystem> units) {
  const UnitSystem u = units.value_or(UnitsOfHeader(merged.header));
  const Objective objective = ObjectiveNamed(merged.header.at("objective").get<std::string>());
  std::string out = fmt::format("{:>12s}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", fmt::format("step [{}]", LengthUnit(u)),
                                "objective", "feasible", "MuJoCo", "verified", "verdict");
  for (const json& p : merged.points) {
    const json& shown = p.at("objective");
    const std::string obj = p.at("answer").is_null() || !shown.is_number() ? "-"
                            : objective == Objective::kSliderHeight ? ShowLength(shown.get<double>(), u)
                                                                     : fmt::format("{:.3f} m/s^2", shown.get<double>());
    const json& confirmed = p.at("mujoco_confirmed");
    out += fmt::format("{:12.3f}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", LengthIn(p.at("step_height").get<double>(), u),
                       obj, p.at("feasible").get<bool>() ? "yes" : "no",
                       confirmed.is_null() ? "-" : confirmed.get<bool>() ? "confirmed" : "not confirmed",
                       p.at("verified").get<bool>() ? "yes" : "no", p.at("verdict").get<std::string>());
  }
  for (const json& p : merged.points)
    if (p.at("frontier_note").is_string())
      out += fmt::format("  {}: {}\n", ShowLength(p.at("step_height").get<double>(), u), p["frontier_note"].get<std::string>());
  return out;
}

std::vector<PriorDesign> PriorDesignsFromJson(const json& j, const ProblemSpec& spec, const std::string& name) {
  std::vector<std::string> keys;
  const DesignSpace space = spec.Space();  // free() is a reference into it
  for (const DesignParameter& p : space.free()) keys.push_back(p.key);
  std::vector<PriorDesign> priors;
  try {
    const std::string kind = j.is_object() ? j.value("kind", std::string()) : "";
    if (kind == "sweep_shard" || kind == "sweep") {
      for (const json& p : j.at("frontier"))
        if (p.at("feasible").get<bool>() && !p.at("answer").is_null())
          priors.push_back({p.at("step_height").get<double>(), DesignOf(p.at("answer"), keys, name)});
    } else if (kind == "optimise") {
      if (j.at("feasible").get<bool>())
        priors.push_back({j.at("scenario").at("step").at("height").get<double>(), DesignOf(j, keys, name)});
    } else {
      throw std::invalid_argument(fmt::format(
          "{}: not a sweep shard, a sweep or an optimise answer (its \"kind\" is \"{}\"): --seed-from reads those", name,
          kind.substr(0, 64)));
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: malformed answer file: {}", name, e.what()));
  }
  return priors;
}

}  // namespace stepsynth::problems
