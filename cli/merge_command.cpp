// `stepsynth merge SHARDS... --json F`: combines the JSON Lines shards of a
// `stepsynth robustness --shard K/N` run into the summary one run would have
// written, byte for byte (robust/shards.hpp).
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/output_plan.hpp"
#include "cli/robustness_outputs.hpp"
#include "commands/output_units.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"

namespace stepsynth::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> shard_paths;
  RobustnessOutputs outputs;
};

int RunMerge(const MergeArgs& a) {
  std::vector<std::string> texts;
  std::vector<NamedPath> inputs;
  for (const std::string& path : a.shard_paths) inputs.push_back({"shard file", path});
  OutputPlan plan = PlanRobustnessOutputs(inputs, a.outputs);
  for (const std::string& path : a.shard_paths) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("shard file '{}': not a regular file", path));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("cannot read shard file '{}'", path));
    std::ostringstream text;
    text << in.rdbuf();
    texts.push_back(text.str());
  }
  const robust::MergedRun run = robust::MergeShards(texts, a.shard_paths);
  // Shards carry no input file to tell the system by: SI unless --units says.
  WriteRobustnessOutputs(robust::Summarize(run.header, run.records, run.worst_toml, false), a.outputs, plan,
                         commands::OutputUnits(a.outputs.units.Given(), {}));
  return kExitOk;
}

}  // namespace

Command AddMergeCommand(CLI::App& parent) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = parent.add_subcommand("merge", "Combine the shards of 'stepsynth robustness --shard K/N' into one result");
  sub->add_option("shards", args->shard_paths, "Shard files (JSON Lines), every K of one N, in any order")->required();
  sub->add_option("--json", args->outputs.json_path, "Write the summary JSON (identical to an unsharded run's)")->type_name("FILE");
  sub->add_option("--report", args->outputs.report_path, "Write a self-contained HTML report")->type_name("FILE");
  sub->add_option("--worst-dir", args->outputs.worst_dir, "Write the worst samples as scenario TOML files")->type_name("DIR");
  AddUnitsOption(sub, args->outputs.units);
  return {sub, [args] { return RunMerge(*args); }, "the shards' sample count (every record is held): merge fewer samples"};
}

}  // namespace stepsynth::cli
