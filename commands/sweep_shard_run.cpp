#include "commands/sweep_shard_run.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "io/digest.hpp"
#include "io/unit_system.hpp"
#include "optimize/stop.hpp"
#include "problems/frontier.hpp"
#include "problems/input_files.hpp"
#include "robust/shards.hpp"

namespace stepsynth::commands {

namespace {

using nlohmann::json;

template <typename T>
json Optional(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

template <typename T>
std::optional<T> OptionalOf(const json& j, const char* key) {
  const json& v = j.at(key);
  if (v.is_null()) return std::nullopt;
  return v.get<T>();
}

std::string ReadFileText(const std::string& path, const std::string& role) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read {} '{}'", role, path));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The digest of the bytes of the problem file and its base scenario, in that order.
std::string InputsDigest(const std::string& problem_path) {
  std::uint64_t digest = Fnv1a64("");
  for (const problems::InputFile& in : problems::ProblemFileInputs(problem_path)) {
    const std::string bytes = ReadFileText(in.path.string(), in.role);
    digest = Fnv1a64(fmt::format("{}\n", bytes.size()), digest);  // file boundaries count
    digest = Fnv1a64(bytes, digest);
  }
  return DigestHex(digest);
}

}  // namespace

json SweepShardHeader(const problems::ProblemSpec& spec, const problems::SweepSpec& sweep, const OptimiseOptions& o,
                      const std::string& problem_path) {
  json header = problems::SweepShardBaseHeader(spec, sweep);
  header["question"] = problems::ToString(spec.question);
  header["inputs_digest"] = InputsDigest(problem_path);
  header["options"] = {{"strategy", Optional(o.strategy)},   {"backend", Optional(o.backend)},
                       {"algorithm", Optional(o.algorithm)}, {"max_evaluations", Optional(o.max_evaluations)},
                       {"starts", Optional(o.starts)},       {"seed", Optional(o.seed)},
                       {"max_time", Optional(o.max_time)},   {"sweep", Optional(o.sweep)},
                       {"no_mujoco", o.no_mujoco},           {"no_slider", o.no_slider},
                       {"units", Optional(o.units)}};
  return header;
}

OptimiseOptions OptionsOfShardHeader(const json& header) {
  const json& j = header.at("options");
  OptimiseOptions o;
  o.strategy = OptionalOf<std::string>(j, "strategy");
  o.backend = OptionalOf<std::string>(j, "backend");
  o.algorithm = OptionalOf<std::string>(j, "algorithm");
  o.max_evaluations = OptionalOf<long>(j, "max_evaluations");
  o.starts = OptionalOf<long>(j, "starts");
  o.seed = OptionalOf<long long>(j, "seed");
  o.max_time = OptionalOf<double>(j, "max_time");
  o.sweep = OptionalOf<std::string>(j, "sweep");
  o.no_mujoco = j.at("no_mujoco").get<bool>();
  o.no_slider = j.at("no_slider").get<bool>();
  o.units = OptionalOf<std::string>(j, "units");
  return o;
}

std::vector<problems::PriorDesign> LoadPriorDesigns(const std::vector<std::string>& paths,
                                                    const problems::ProblemSpec& spec, json* seeded_from) {
  std::vector<problems::PriorDesign> priors;
  for (const std::string& path : paths) {
    json j;
    try {
      j = json::parse(ReadFileText(path, "--seed-from file"));
    } catch (const json::exception& e) {
      throw InputError(fmt::format("--seed-from {}: not JSON: {}", path, e.what()));
    }
    for (problems::PriorDesign& p : problems::PriorDesignsFromJson(j, spec, "--seed-from " + path)) {
      seeded_from->push_back({{"file", path}, {"step_height", p.step_height_m}});
      priors.push_back(std::move(p));
    }
  }
  return priors;
}

OptimiseRun RunSweepShard(const problems::ProblemSpec& spec, const OptimiseOptions& options,
                          const std::string& problem_path) {
  if (!options.shard) throw InputError("RunSweepShard: no --shard");
  if (!options.sweep)
    throw InputError(fmt::format("--shard {}: a shard is a share of a sweep's heights; give --sweep step.height=FROM:TO:STEP",
                                 *options.shard));
  if (spec.question == problems::Question::kTallestStep)
    throw InputError("--sweep step.height: tallest-step has the step height as its objective; sweep the "
                     "shortest-slider or min-accel question instead");
  std::pair<int, int> kn;
  try {
    kn = robust::ParseShard(*options.shard);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const auto [k, n] = kn;
  const problems::SweepSpec sweep = problems::ParseSweep(*options.sweep);
  const std::vector<double> heights = problems::SweepHeights(sweep);
  if (static_cast<std::size_t>(n) > heights.size())
    throw InputError(fmt::format("--shard {}: the sweep has {} heights, so at most {} shards (each height a job)",
                                 *options.shard, heights.size(), heights.size()));
  json seeded_from = json::array();
  const std::vector<problems::PriorDesign> priors = LoadPriorDesigns(options.seed_from, spec, &seeded_from);
  const json header = SweepShardHeader(spec, sweep, options, problem_path);
  const auto [first, end] = problems::SweepShardRange(heights.size(), k, n);
  OptimiseRun run;
  run.swept = true;
  run.answers = problems::SweepUpward(spec, heights, first, end, priors);
  run.json = problems::SweepShardToJson(header, k, n, run.answers, sweep, seeded_from);
  run.text = fmt::format("shard {}/{} of the sweep: heights {} to {} of {} ({} to {}), seeded with {} earlier design{}\n",
                         k, n, first + 1, end, heights.size(), ShowLength(heights[first], spec.units),
                         ShowLength(heights[end - 1], spec.units), priors.size(), priors.size() == 1 ? "" : "s") +
             problems::SweepTable(run.answers) +
             "not checked for monotonicity nor repaired: `stepsynth merge` of every shard does that\n";
  return run;
}

MergeSweepRun RunMergeSweep(const std::vector<json>& shards, const std::vector<std::string>& names,
                            const std::optional<std::string>& repair_problem, std::optional<long> threads, bool quiet,
                            std::optional<UnitSystem> units) {
  problems::MergedSweep merged = problems::MergeSweepShards(shards, names);
  MergeSweepRun run;
  std::string summary = fmt::format("merged {} shard file{}: {} heights\n", shards.size(), shards.size() == 1 ? "" : "s",
                                    merged.points.size());
  if (repair_problem) {
    OptimiseOptions o = OptionsOfShardHeader(merged.header);
    o.threads = threads;
    o.quiet = quiet;
    const problems::Question question = ParseQuestion(merged.header.at("question").get<std::string>());
    const problems::ProblemSpec spec = LoadOptimiseProblem(*repair_problem, question, o);
    const problems::SweepSpec sweep = problems::ParseSweep(*o.sweep);
    if (SweepShardHeader(spec, sweep, o, *repair_problem) != merged.header)
      throw InputError(fmt::format("--repair {}: not the problem the shards ran (its files or its base scenario's "
                                   "differ from those digested in the shards' header)",
                                   *repair_problem));
    std::vector<problems::Answer> answers = problems::AnswersFromPoints(merged.points, spec.objective, &spec);
    const problems::FrontierRepair repair =
        problems::RepairFrontier(answers, problems::SolveProblem, {}, [] { return optimize::StopRequested(); });
    for (std::size_t i = 0; i < answers.size(); ++i) {
      if (std::find(repair.replaced.begin(), repair.replaced.end(), i) != repair.replaced.end()) {
        merged.points[i] = problems::SweepToJson({answers[i]}, sweep).at("frontier").at(0);
      } else {
        merged.points[i]["frontier_note"] =
            answers[i].frontier_note.empty() ? json(nullptr) : json(answers[i].frontier_note);
      }
    }
    run.non_monotone = repair.still_non_monotone;
    summary += fmt::format("repair (--repair {}): {} search{} again, {} point{} improved; {}\n", *repair_problem,
                           repair.searches, repair.searches == 1 ? "" : "es", repair.improved,
                           repair.improved == 1 ? "" : "s",
                           run.non_monotone.empty() ? "the frontier is monotone"
                                                    : fmt::format("{} point(s) still not monotone (their notes say why)",
                                                                  run.non_monotone.size()));
  } else {
    std::string files;
    for (const std::string& n : names) files += " '" + n + "'";
    const std::string hint = "`stepsynth merge --repair PROBLEM.toml" + files +
                             "` searches it again from that design, as one sweep does";
    run.non_monotone = problems::NoteNonMonotone(merged, hint);
    if (run.non_monotone.empty()) summary += "the frontier is monotone: nothing to repair\n";
    else
      summary += fmt::format("{} point(s) not monotone (a lower step needs more than the one above it); the merge "
                             "searches nothing again: {}\n",
                             run.non_monotone.size(), hint);
  }
  run.json = problems::MergedSweepJson(merged);
  run.text = problems::MergedSweepTable(merged, units) + summary;
  if (merged.header.at("options").at("no_slider").get<bool>()) {  // as RunOptimise says of one sweep
    run.json["no_slider"] = true;
    run.text = "--no-slider: the shards ran with the slider locked (slider.locked = true: the robot without it)\n" + run.text;
  }
  return run;
}

}  // namespace stepsynth::commands
