// `stepsynth merge SHARDS...`: combines shards into the result one run writes.
// It tells the kind by the files: the JSON Lines shards of `stepsynth
// robustness --shard K/N` (robust/shards.hpp: the summary one run would have
// written, byte for byte), or the JSON shards of `stepsynth optimise ...
// --sweep ... --shard K/N` (problems/sweep_shards.hpp: the frontier one sweep
// writes, checked for monotonicity, searched again only with --repair).
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/output_plan.hpp"
#include "cli/robustness_outputs.hpp"
#include "commands/output_units.hpp"
#include "commands/sweep_shard_run.hpp"
#include "optimize/stop.hpp"
#include "problems/report_payloads.hpp"
#include "report/report_html.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"

namespace stepsynth::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> shard_paths;
  RobustnessOutputs outputs;
  std::string repair_problem;  ///< sweep shards: --repair PROBLEM.toml
  int threads = 0;
  bool quiet = false;
  CLI::Option *repair = nullptr, *threads_opt = nullptr, *worst_dir = nullptr;
};

/// A sweep shard is one JSON object that says so; a robustness shard is JSON
/// Lines (a header line and records), which is no single JSON value.
std::optional<nlohmann::json> SweepShardOf(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !problems::IsSweepShard(j)) return std::nullopt;
  return j;
}

int MergeSweep(const MergeArgs& a, const std::vector<nlohmann::json>& shards) {
  if (a.worst_dir->count())
    throw InputError("--worst-dir: the worst samples are a robustness run's; these are sweep shards");
  std::vector<NamedPath> inputs;
  for (const std::string& path : a.shard_paths) inputs.push_back({"shard file", path});
  if (a.repair->count()) inputs.push_back({"--repair problem file", a.repair_problem});
  std::vector<NamedPath> outputs;
  if (!a.outputs.json_path.empty()) outputs.push_back({"--json", a.outputs.json_path});
  if (!a.outputs.report_path.empty()) outputs.push_back({"--report", a.outputs.report_path});
  OutputPlan plan(inputs, outputs);
  optimize::ResetStop();
  optimize::InstallInterruptHandler();  // a repair's search stops with its best point
  const commands::MergeSweepRun run = commands::RunMergeSweep(
      shards, a.shard_paths, a.repair->count() ? std::optional(a.repair_problem) : std::nullopt,
      a.threads_opt->count() ? std::optional<long>(a.threads) : std::nullopt, a.quiet,
      a.outputs.units.Given() ? std::optional(commands::OutputUnits(a.outputs.units.Given(), {})) : std::nullopt);
  plan.messages() << run.text;
  if (plan.Has("--json")) plan.Set("--json", run.json.dump(2) + "\n");
  if (plan.Has("--report")) plan.Set("--report", RenderReportHtml(problems::SweepReportPayload(run.json)));
  plan.Commit();
  return kExitOk;
}

int RunMerge(const MergeArgs& a) {
  std::vector<std::string> texts;
  for (const std::string& path : a.shard_paths) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("shard file '{}': not a regular file", path));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("cannot read shard file '{}'", path));
    std::ostringstream text;
    text << in.rdbuf();
    texts.push_back(text.str());
  }
  // The kind of the first file decides; a file of the other kind is an error naming it.
  std::vector<nlohmann::json> sweep_shards;
  bool first_is_sweep = false;
  for (std::size_t f = 0; f < texts.size(); ++f) {
    std::optional<nlohmann::json> j = SweepShardOf(texts[f]);
    if (f == 0) first_is_sweep = j.has_value();
    if (j.has_value() != first_is_sweep)
      throw InputError(fmt::format("shard file '{}' is {} sweep shard but '{}' is {}: merge the shards of one run",
                                   a.shard_paths[f], j ? "a" : "not a", a.shard_paths[0],
                                   first_is_sweep ? "one" : "not"));
    if (j) sweep_shards.push_back(std::move(*j));
  }
  if (!sweep_shards.empty()) return MergeSweep(a, sweep_shards);
  if (a.repair->count()) throw InputError("--repair: searches a merged sweep's frontier again; these are robustness shards");
  std::vector<NamedPath> inputs;
  for (const std::string& path : a.shard_paths) inputs.push_back({"shard file", path});
  OutputPlan plan = PlanRobustnessOutputs(inputs, a.outputs);
  const robust::MergedRun run = robust::MergeShards(texts, a.shard_paths);
  // Shards carry no input file to tell the system by: SI unless --units says.
  WriteRobustnessOutputs(robust::Summarize(run.header, run.records, run.worst_toml, false), a.outputs, plan,
                         commands::OutputUnits(a.outputs.units.Given(), {}));
  return kExitOk;
}

}  // namespace

Command AddMergeCommand(CLI::App& parent) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = parent.add_subcommand(
      "merge", "Combine the shards of 'stepsynth robustness --shard K/N' or 'stepsynth optimise ... --sweep ... --shard "
               "K/N' into one result");
  sub->add_option("shards", args->shard_paths, "Shard files (robustness: JSON Lines; sweep: JSON), every K of one N, in any order")->required();
  sub->add_option("--json", args->outputs.json_path, "Write the summary JSON (robustness: identical to an unsharded run's) or the sweep's frontier JSON")->type_name("FILE");
  sub->add_option("--report", args->outputs.report_path, "Write a self-contained HTML report")->type_name("FILE");
  args->worst_dir = sub->add_option("--worst-dir", args->outputs.worst_dir, "Robustness: write the worst samples as scenario TOML files")->type_name("DIR");
  args->repair = sub->add_option("--repair", args->repair_problem, "Sweep: search the non-monotone points again as one sweep does, with the problem file the shards ran (default: report them only)")->type_name("PROBLEM.toml");
  args->threads_opt = sub->add_option("--threads", args->threads, "Sweep --repair: worker threads, 0 = all cores (default: the problem's solver.threads)")->check(CLI::Range(0, 256));
  sub->add_flag("--quiet", args->quiet, "Sweep --repair: no progress lines on stderr");
  AddUnitsOption(sub, args->outputs.units);
  return {sub, [args] { return RunMerge(*args); }, "the shards' sample count (every record is held): merge fewer samples"};
}

}  // namespace stepsynth::cli
