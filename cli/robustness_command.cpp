// `stepsynth robustness SCENARIO.toml`: the probability that a design climbs
// when the world scatters. Draws samples of the scenario's [uncertainty]
// table (or the default set), simulates them on a thread pool and prints and
// writes the summary (robust/summary.hpp), or with --shard K/N one slice of
// the samples as JSON Lines for `stepsynth merge` (robust/shards.hpp).
#include <charconv>
#include <new>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/number_option.hpp"
#include "commands/output_units.hpp"
#include "commands/reliability_run.hpp"
#include "commands/robustness_run.hpp"
#include "cli/output_plan.hpp"
#include "cli/robustness_outputs.hpp"
#include "io/atomic_file.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "optimize/solver.hpp"
#include "optimize/thread_pool.hpp"
#include "report/report_html.hpp"
#include "robust/evaluation.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"

namespace stepsynth::cli {

namespace {

namespace fs = std::filesystem;

struct RobustnessArgs {
  std::string scenario_path;
  std::string samples;  ///< --samples, checked by ParseSamples
  std::string seed;     ///< --seed, checked by ParseSeed
  int threads = 0;
  std::string shard;
  std::string map;
  long worst = 5;
  long mujoco = 0;  ///< --mujoco N: samples also run in MuJoCo (0: none)
  bool quiet = false;
  bool form = false;              ///< --form: first-order reliability instead of sampling
  std::string form_rule = "clear";
  int form_max_iterations = robust::FormOptions{}.max_iterations;
  long importance_samples = 0;    ///< --importance-samples N (with --form): draws about the design points
  RobustnessOutputs outputs;

  CLI::Option* samples_opt = nullptr;
  CLI::Option* seed_opt = nullptr;
  CLI::Option* shard_opt = nullptr;
  CLI::Option* map_opt = nullptr;
  CLI::Option* worst_opt = nullptr;
};

/// Progress on stderr, at most once a second and at the end; `engine` names
/// the runs that are not the rigid model's ("MuJoCo "), else empty.
std::function<void(long, long)> ProgressLine(bool quiet, std::string engine = "") {
  if (quiet) return {};
  const auto start = std::chrono::steady_clock::now();
  auto last = std::make_shared<double>(-1.0);
  return [start, last, engine](long done, long total) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done < total && t - *last < 1.0) return;
    *last = t;
    // On a terminal the line is rewritten in place; in a log, one line each.
    const bool tty = isatty(STDERR_FILENO) != 0;
    std::cerr << fmt::format("robustness: {}{}/{} samples, {:.1f} samples/s{}", engine, done, total,
                             t > 0 ? done / t : 0.0, done < total && tty ? "\r" : "\n")
              << std::flush;
  };
}

constexpr long kMaxSamples = commands::kMaxRobustnessSamples;

/// --samples and --seed, read as exact decimal integers in their range (a
/// seed of -1 or above 2^64 - 1, "1e12" as a seed, are errors, never wrapped
/// or clamped).
long ParseSamples(const std::string& text) {
  long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 1 || v > kMaxSamples) {
    throw InputError(fmt::format("--samples {}: must be an integer in [1, {}] (split large runs with --shard K/N)",
                                 text.substr(0, 40), kMaxSamples));
  }
  return v;
}
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || end != text.data() + text.size()) {
    throw InputError(fmt::format("--seed {}: must be an integer in [0, 2^64 - 1 = 18446744073709551615]",
                                 text.substr(0, 40)));
  }
  return v;
}

/// --form: FORM (robust/climb_reliability.hpp), with --samples N the Monte
/// Carlo of the same failure event beside it; --json writes the reliability JSON.
int RunForm(const RobustnessArgs& a) {
  for (const auto& [given, name] : {std::pair{a.shard_opt->count() > 0, "--shard"},
                                    std::pair{!a.outputs.report_path.empty(), "--report"},
                                    std::pair{!a.outputs.worst_dir.empty(), "--worst-dir"},
                                    std::pair{a.map_opt->count() > 0, "--map"},
                                    std::pair{a.worst_opt->count() > 0, "--worst"},
                                    std::pair{a.mujoco > 0, "--mujoco"}}) {
    if (given) throw InputError(fmt::format("{} belongs to the sampled run: run it without --form", name));
  }
  commands::ReliabilityRequest request;
  request.scenario_path = a.scenario_path;
  request.rule = commands::ParseFormRule(a.form_rule);
  request.max_iterations = a.form_max_iterations;
  request.importance_samples = a.importance_samples;
  if (a.samples_opt->count()) request.check_samples = ParseSamples(a.samples);
  if (a.seed_opt->count()) request.seed = ParseSeed(a.seed);
  request.threads = a.threads;
  request.units = a.outputs.units.Given();
  std::vector<NamedPath> files;
  if (!a.outputs.json_path.empty()) files.push_back({"--json", a.outputs.json_path});
  OutputPlan plan({{"the scenario file", a.scenario_path}}, files, {});
  const commands::ReliabilityRun run = commands::RunReliability(request);
  plan.messages() << run.text;
  if (!a.outputs.json_path.empty()) plan.Set("--json", run.json.dump(2) + "\n");
  plan.Commit();
  return kExitOk;
}

int RunRobustness(const RobustnessArgs& a) {
  if (a.form) return RunForm(a);
  for (const auto& [given, name] : {std::pair{a.form_rule != "clear", "--form-rule"},
                                    std::pair{a.form_max_iterations != robust::FormOptions{}.max_iterations,
                                              "--form-max-iterations"},
                                    std::pair{a.importance_samples != 0, "--importance-samples"}}) {
    if (given) throw InputError(fmt::format("{} needs --form", name));
  }
  const long samples_arg = a.samples_opt->count() ? ParseSamples(a.samples) : 0;
  const std::uint64_t seed_arg = a.seed_opt->count() ? ParseSeed(a.seed) : 0;
  if (a.shard_opt->count()) {
    if (a.outputs.json_path.empty()) throw InputError("--shard needs --json FILE (the shard's JSON Lines)");
    if (!a.outputs.report_path.empty() || !a.outputs.worst_dir.empty()) {
      throw InputError("--report and --worst-dir belong to the merged run: give them to 'stepsynth merge'");
    }
  }
  OutputPlan plan = PlanRobustnessOutputs({{"the scenario file", a.scenario_path}}, a.outputs);
  commands::RobustnessRequest request;
  request.scenario_path = a.scenario_path;
  if (a.samples_opt->count()) request.samples = samples_arg;
  if (a.seed_opt->count()) request.seed = seed_arg;
  request.threads = a.threads;
  request.worst = a.worst;
  request.map = a.map;
  request.mujoco = a.mujoco;
  if (a.shard_opt->count()) {
    try {
      std::tie(request.shard, request.shards) = robust::ParseShard(a.shard);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    if (a.mujoco > 0) throw InputError("--mujoco belongs to an unsharded run: run it without --shard");
  }
  request.progress = ProgressLine(a.quiet);
  request.mujoco_progress = [quiet = a.quiet] { return ProgressLine(quiet, "MuJoCo "); };
  if (!a.quiet) request.note = [](const std::string& line) { std::cerr << line; };
  optimize::ResetStop();
  optimize::InstallInterruptHandler();
  const commands::RobustnessRun run = commands::RunRobustness(request);
  const robust::Evaluation& ev = run.evaluation;

  const double rate = ev.wall_time_s > 0 ? ev.records.size() / ev.wall_time_s : 0.0;
  const std::string speed = fmt::format("{} samples in {:.2f} s on {} thread(s): {:.1f} samples/s",
                                        ev.records.size(), ev.wall_time_s,
                                        a.threads > 0 ? a.threads : optimize::ThreadPool::HardwareThreads(), rate);
  if (a.shard_opt->count()) {
    plan.Set("--json", robust::ShardToJsonLines(run.header, request.shard, request.shards, run.first, run.end,
                                                !ev.interrupted, ev.records, run.worst));
    plan.messages() << fmt::format("shard {}/{}: samples {} to {}; {}\n", request.shard, request.shards, run.first,
                                   run.end - 1, speed);
    plan.Commit();
  } else {
    WriteRobustnessOutputs(run.summary, a.outputs, plan, commands::OutputUnits(a.outputs.units.Given(), {a.scenario_path}),
                           run.mujoco_text);
    plan.messages() << speed << '\n';
  }
  if (ev.interrupted) {
    std::cerr << fmt::format("stepsynth: interrupted after {} of {} samples; the outputs hold those\n",
                             ev.records.size(), run.end - run.first);
  }
  return kExitOk;
}

}  // namespace

bool IsWorstSampleName(std::string_view name) {
  return name.starts_with("worst_") && name.find("_sample_") != std::string_view::npos && name.ends_with(".toml");
}

OutputPlan PlanRobustnessOutputs(const std::vector<NamedPath>& inputs, const RobustnessOutputs& outputs) {
  std::vector<NamedPath> files;
  if (!outputs.json_path.empty()) files.push_back({"--json", outputs.json_path});
  if (!outputs.report_path.empty()) files.push_back({"--report", outputs.report_path});
  std::vector<OutputDirectory> dirs;
  if (!outputs.worst_dir.empty()) dirs.push_back({"--worst-dir", outputs.worst_dir, IsWorstSampleName});
  return OutputPlan(inputs, files, dirs);
}

void WriteRobustnessOutputs(const nlohmann::json& summary, const RobustnessOutputs& outputs, OutputPlan& plan,
                            UnitSystem units, const std::string& extra_text) {
  plan.messages() << robust::SummaryText(summary, units) << extra_text;
  if (!outputs.json_path.empty()) plan.Set("--json", summary.dump(2) + "\n");
  if (!outputs.report_path.empty()) plan.Set("--report", RenderReportHtml(summary));
  if (!outputs.worst_dir.empty()) {
    int rank = 0;
    for (const nlohmann::json& w : summary["worst"]) {
      ++rank;
      if (!w["scenario_toml"].is_string()) continue;
      plan.AddToDirectory("--worst-dir",
                          fmt::format("worst_{}_sample_{}_{}.toml", rank, w["sample"].get<long>(),
                                      w["outcome"].get<std::string>()),
                          w["scenario_toml"].get<std::string>());
    }
  }
  plan.Commit();
}

Command AddRobustnessCommand(CLI::App& parent) {
  auto args = std::make_shared<RobustnessArgs>();
  RobustnessArgs& a = *args;
  CLI::App* sub = parent.add_subcommand(
      "robustness", "Probability of climbing under the scenario's [uncertainty] (or the default set)");
  sub->add_option("scenario", a.scenario_path, "Scenario file (TOML), optionally with an [uncertainty] table")->required();
  a.samples_opt = sub->add_option("--samples", a.samples, "Number of samples (default: uncertainty.samples, else 1000)");
  a.seed_opt = sub->add_option("--seed", a.seed, "Seed of the draws (default: uncertainty.seed, else 1)");
  sub->add_option("--threads", a.threads, "Threads, 0 = all cores (default 0, at most 256)")->check(IntegerIn(0, 256, "a number of threads, 0 = all cores"));
  a.shard_opt = sub->add_option("--shard", a.shard, "Evaluate only slice K of N (1-based) and write JSON Lines to --json")->type_name("K/N");
  sub->add_option("--json", a.outputs.json_path, "Write the summary JSON (with --shard: the shard's JSON Lines)")->type_name("FILE");
  sub->add_option("--report", a.outputs.report_path, "Write a self-contained HTML report")->type_name("FILE");
  sub->add_option("--worst-dir", a.outputs.worst_dir, "Write the worst samples as scenario TOML files")->type_name("DIR");
  a.worst_opt = sub->add_option("--worst", a.worst, "How many worst samples to keep (default 5)")->check(IntegerIn(0, 1000000000000LL, "a number of samples, e.g. 5"));
  a.map_opt = sub->add_option("--map", a.map, "The two inputs of the outcome map, e.g. step.gap,profile.knot_time[1] (default: the two most sensitive)")->type_name("X,Y");
  sub->add_option("--mujoco", a.mujoco, "Also run the first N samples in MuJoCo: agreement and P(climbed in both) (default 0: none)")->check(IntegerIn(0, 1000000000000LL, "a number of samples, e.g. 200"))->type_name("N");
  sub->add_flag("--quiet", a.quiet, "No progress on stderr");
  sub->add_flag("--form", a.form,
                "First-order reliability instead of sampling: beta, P_f ~ Phi(-beta), the most probable failure point "
                "and the inputs' importance, from the exact gradients (docs/robustness.md, FORM); with --samples N "
                "also N Monte Carlo samples scored by the same rule");
  sub->add_option("--form-rule", a.form_rule,
                  "With --form, what fails: clear (climb_margin >= 0: both wheels clear the corner; default) or "
                  "counted (the design questions' rule, front_clearance >= -2 mm)")
      ->type_name("clear|counted");
  sub->add_option("--form-max-iterations", a.form_max_iterations, "With --form, the iterations' limit (default 40)")
      ->check(IntegerIn(1, 10000, "a number of iterations, e.g. 40"))
      ->type_name("N");
  sub->add_option("--importance-samples", a.importance_samples,
                  "With --form, also N draws of importance sampling about the design points, scored by the same "
                  "rule: an unbiased P_f where FORM's is an approximation (default 0: none)")
      ->check(IntegerIn(1, 100000000, "a number of draws, e.g. 500"))
      ->type_name("N");
  AddUnitsOption(sub, a.outputs.units);
  return {sub, [args] { return RunRobustness(*args); }, "--samples (every sample's record is held: split the run with --shard K/N), --threads"};
}

}  // namespace stepsynth::cli
