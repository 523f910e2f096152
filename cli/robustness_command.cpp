// `stepsynth robustness SCENARIO.toml`: the probability that a design climbs
// when the world scatters. Draws samples of the scenario's [uncertainty]
// table (or the default set), simulates them on a thread pool and prints and
// writes the summary (robust/summary.hpp), or with --shard K/N one slice of
// the samples as JSON Lines for `stepsynth merge` (robust/shards.hpp).
#include <algorithm>
#include <charconv>
#include <new>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "cli/command.hpp"
#include "cli/mujoco_opinion.hpp"
#include "cli/output_plan.hpp"
#include "cli/robustness_outputs.hpp"
#include "io/atomic_file.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "optimize/solver.hpp"
#include "optimize/thread_pool.hpp"
#include "report/report_html.hpp"
#include "robust/engine_agreement.hpp"
#include "robust/evaluation.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"
#include "robust/uncertainty_toml.hpp"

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
  RobustnessOutputs outputs;

  CLI::Option* samples_opt = nullptr;
  CLI::Option* seed_opt = nullptr;
  CLI::Option* shard_opt = nullptr;
};

/// The scenario and its uncertainty model; failures are the user's input.
std::pair<Scenario, robust::UncertaintyModel> LoadInputs(const std::string& path, bool& defaulted) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(fmt::format("cannot read scenario file '{}': no such file", path));
  }
  auto named = [&](const char* what) {
    const std::string m = what;
    return m.find(path) == std::string::npos ? fmt::format("{}: {}", path, m) : m;
  };
  try {
    Scenario s = LoadScenarioToml(path);
    std::optional<robust::UncertaintyModel> model = robust::LoadUncertaintyToml(path);
    defaulted = !model.has_value();
    return {std::move(s), model ? *model : robust::DefaultUncertainty()};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(named(e.what()));
  } catch (const std::runtime_error& e) {
    throw InputError(named(e.what()));
  }
}

std::vector<std::string> ParseMap(const std::string& text, const robust::SampleSpace& space) {
  if (text.empty()) return {};
  const auto comma = text.find(',');
  std::vector<std::string> names = {text.substr(0, comma),
                                    comma == std::string::npos ? "" : text.substr(comma + 1)};
  std::string all;
  for (const auto& p : space.parameters()) all += (all.empty() ? "" : ", ") + p.name;
  for (const std::string& n : names) {
    const bool known = std::any_of(space.parameters().begin(), space.parameters().end(),
                                   [&](const robust::Parameter& p) { return p.name == n; });
    if (!known || names[0] == names[1]) {
      throw InputError(fmt::format("--map {}: expected two different parameters X,Y among: {}", text, all));
    }
  }
  return names;
}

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

std::map<long, std::string> WorstScenarios(const robust::SampleSpace& space, const Scenario& nominal,
                                           std::uint64_t seed, const std::vector<robust::SampleRecord>& records,
                                           long count) {
  std::map<long, std::string> out;
  for (long i : robust::WorstIndices(records, count)) {
    out[i] = ScenarioToToml(robust::SampleScenario(space, nominal, seed, i));
  }
  return out;
}

/// The largest --samples: every sample's record is kept (about 200 bytes
/// each), so a run this large is only possible in shards.
constexpr long kMaxSamples = 1000000000000L;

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

int RunRobustness(const RobustnessArgs& a) {
  const long samples_arg = a.samples_opt->count() ? ParseSamples(a.samples) : 0;
  const std::uint64_t seed_arg = a.seed_opt->count() ? ParseSeed(a.seed) : 0;
  if (a.shard_opt->count()) {
    if (a.outputs.json_path.empty()) throw InputError("--shard needs --json FILE (the shard's JSON Lines)");
    if (!a.outputs.report_path.empty() || !a.outputs.worst_dir.empty()) {
      throw InputError("--report and --worst-dir belong to the merged run: give them to 'stepsynth merge'");
    }
  }
  OutputPlan plan = PlanRobustnessOutputs({{"the scenario file", a.scenario_path}}, a.outputs);
  bool defaulted = false;
  auto inputs = LoadInputs(a.scenario_path, defaulted);
  const Scenario& scenario = inputs.first;
  const robust::UncertaintyModel& model = inputs.second;
  const long samples = a.samples_opt->count() ? samples_arg : model.samples;
  const std::uint64_t seed = a.seed_opt->count() ? seed_arg : model.seed;
  if (samples < 1 || samples > kMaxSamples)
    throw InputError(fmt::format("samples {}: must be in [1, {}]", samples, kMaxSamples));
  if (a.worst < 0) throw InputError(fmt::format("--worst {}: must be >= 0", a.worst));
  if (a.mujoco < 0 || a.mujoco > samples)
    throw InputError(fmt::format("--mujoco {}: must be in [0, --samples = {}]", a.mujoco, samples));
  const robust::SampleSpace space = [&] {
    try {
      return robust::SampleSpace(scenario, model);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: {}", a.scenario_path, e.what()));
    }
  }();
  robust::SummaryOptions summary_options;
  summary_options.worst_count = a.worst;
  summary_options.map_inputs = ParseMap(a.map, space);

  int shard = 1, shards = 1;
  if (a.shard_opt->count()) {
    try {
      std::tie(shard, shards) = robust::ParseShard(a.shard);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    if (a.mujoco > 0) throw InputError("--mujoco belongs to an unsharded run: run it without --shard");
  }
  if (!a.quiet) {
    std::cerr << fmt::format("robustness: {} uncertain parameters ({}), seed {}\n", space.parameters().size(),
                             defaulted ? "the default set: the scenario has no [uncertainty]" : "[uncertainty]", seed);
  }

  Scenario nominal_run = scenario;
  nominal_run.simulation.sample_rate_hz = 0.0;
  const Result nominal = Simulate(nominal_run);
  const nlohmann::json header = robust::MakeRunHeader(space, scenario, nominal, seed, samples, summary_options);

  const auto [first, end] = robust::ShardRange(samples, shard, shards);
  const long count = end - first;  // a lambda cannot capture a structured binding (C++17, clang)
  robust::EvaluationOptions eo;
  eo.seed = seed;
  eo.first = first;
  eo.end = end;
  eo.threads = a.threads;
  eo.progress = ProgressLine(a.quiet);
  optimize::ResetStop();
  optimize::InstallInterruptHandler();
  const robust::Evaluation ev = [&] {
    try {
      return robust::EvaluateSamples(space, scenario, eo);
    } catch (const std::bad_alloc&) {
      throw std::runtime_error(fmt::format(
          "out of memory evaluating {} samples: the run keeps every sample's record; lower --samples or split "
          "the run with --shard K/N (then 'stepsynth merge')",
          count));
    }
  }();
  const auto worst = WorstScenarios(space, scenario, seed, ev.records, a.worst);

  const double rate = ev.wall_time_s > 0 ? ev.records.size() / ev.wall_time_s : 0.0;
  const std::string speed = fmt::format("{} samples in {:.2f} s on {} thread(s): {:.1f} samples/s",
                                        ev.records.size(), ev.wall_time_s,
                                        a.threads > 0 ? a.threads : optimize::ThreadPool::HardwareThreads(), rate);
  if (a.shard_opt->count()) {
    plan.Set("--json", robust::ShardToJsonLines(header, shard, shards, first, end, !ev.interrupted, ev.records, worst));
    plan.messages() << fmt::format("shard {}/{}: samples {} to {}; {}\n", shard, shards, first, end - 1, speed);
    plan.Commit();
  } else {
    nlohmann::json summary = robust::Summarize(header, ev.records, worst, ev.interrupted);
    std::string extra;
    if (a.mujoco > 0 && !ev.interrupted) {
      // The rigid model's probability checked by an independent engine on the
      // first samples (robust/engine_agreement.hpp).
      const robust::EngineAgreement agreement = robust::CompareWithEngine(
          space, scenario, seed, ev.records, a.mujoco, fmt::format("MuJoCo {}", mj_versionString()),
          [](const Scenario& s) { return MujocoOpinion(s).outcome; }, ProgressLine(a.quiet, "MuJoCo "), a.threads);
      summary["mujoco_check"] = robust::ToJson(agreement);
      extra = robust::AgreementText(agreement);
    }
    WriteRobustnessOutputs(summary, a.outputs, plan, extra);
    plan.messages() << speed << '\n';
  }
  if (ev.interrupted) {
    std::cerr << fmt::format("stepsynth: interrupted after {} of {} samples; the outputs hold those\n",
                             ev.records.size(), end - first);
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
                            const std::string& extra_text) {
  plan.messages() << robust::SummaryText(summary) << extra_text;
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
  sub->add_option("--threads", a.threads, "Threads, 0 = all cores (default 0, at most 256)")->check(CLI::Range(0, 256));
  a.shard_opt = sub->add_option("--shard", a.shard, "Evaluate only slice K of N (1-based) and write JSON Lines to --json")->type_name("K/N");
  sub->add_option("--json", a.outputs.json_path, "Write the summary JSON (with --shard: the shard's JSON Lines)")->type_name("FILE");
  sub->add_option("--report", a.outputs.report_path, "Write a self-contained HTML report")->type_name("FILE");
  sub->add_option("--worst-dir", a.outputs.worst_dir, "Write the worst samples as scenario TOML files")->type_name("DIR");
  sub->add_option("--worst", a.worst, "How many worst samples to keep (default 5)");
  sub->add_option("--map", a.map, "The two inputs of the outcome map, e.g. step.gap,profile.knot_time[1] (default: the two most sensitive)")->type_name("X,Y");
  sub->add_option("--mujoco", a.mujoco, "Also run the first N samples in MuJoCo: agreement and P(climbed in both) (default 0: none)")->type_name("N");
  sub->add_flag("--quiet", a.quiet, "No progress on stderr");
  return {sub, [args] { return RunRobustness(*args); }, "--samples (every sample's record is held: split the run with --shard K/N), --threads"};
}

}  // namespace stepsynth::cli
