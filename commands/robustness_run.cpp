#include "commands/robustness_run.hpp"

#include <algorithm>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "commands/input_error.hpp"
#include "commands/mujoco_opinion.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "robust/engine_agreement.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::commands {

namespace {

namespace fs = std::filesystem;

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

std::map<long, std::string> WorstScenarios(const robust::SampleSpace& space, const Scenario& nominal,
                                           std::uint64_t seed, const std::vector<robust::SampleRecord>& records,
                                           long count) {
  std::map<long, std::string> out;
  for (long i : robust::WorstIndices(records, count)) {
    out[i] = ScenarioToToml(robust::SampleScenario(space, nominal, seed, i));
  }
  return out;
}

}  // namespace

std::pair<Scenario, robust::UncertaintyModel> LoadScenarioAndUncertainty(const std::string& path, bool& defaulted) {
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

RobustnessRun RunRobustness(const RobustnessRequest& r) {
  if (r.threads < 0 || r.threads > 256) throw InputError(fmt::format("--threads {}: must be in [0, 256]", r.threads));
  if (r.shards < 1 || r.shard < 1 || r.shard > r.shards)
    throw InputError(fmt::format("--shard {}/{}: K must be in [1, N]", r.shard, r.shards));
  bool defaulted = false;
  auto inputs = LoadScenarioAndUncertainty(r.scenario_path, defaulted);
  RobustnessRun run;
  run.scenario = std::move(inputs.first);
  const robust::UncertaintyModel& model = inputs.second;
  const Scenario& scenario = run.scenario;
  run.samples = r.samples ? *r.samples : model.samples;
  run.seed = r.seed ? *r.seed : model.seed;
  if (run.samples < 1 || run.samples > kMaxRobustnessSamples)
    throw InputError(fmt::format("samples {}: must be in [1, {}]", run.samples, kMaxRobustnessSamples));
  if (r.worst < 0) throw InputError(fmt::format("--worst {}: must be >= 0", r.worst));
  if (r.mujoco < 0 || r.mujoco > run.samples)
    throw InputError(fmt::format("--mujoco {}: must be in [0, --samples = {}]", r.mujoco, run.samples));
  if (r.mujoco > 0 && r.shards > 1) throw InputError("--mujoco belongs to an unsharded run: run it without --shard");
  const robust::SampleSpace space = [&] {
    try {
      return robust::SampleSpace(scenario, model);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: {}", r.scenario_path, e.what()));
    }
  }();
  robust::SummaryOptions summary_options;
  summary_options.worst_count = r.worst;
  summary_options.map_inputs = ParseMap(r.map, space);
  if (r.note) {
    r.note(fmt::format("robustness: {} uncertain parameters ({}), seed {}\n", space.parameters().size(),
                       defaulted ? "the default set: the scenario has no [uncertainty]" : "[uncertainty]", run.seed));
  }

  Scenario nominal_run = scenario;
  nominal_run.simulation.sample_rate_hz = 0.0;
  const Result nominal = Simulate(nominal_run);
  run.header = robust::MakeRunHeader(space, scenario, nominal, run.seed, run.samples, summary_options);

  std::tie(run.first, run.end) = robust::ShardRange(run.samples, r.shard, r.shards);
  const long count = run.end - run.first;  // a lambda cannot capture a structured binding (C++17, clang)
  robust::EvaluationOptions eo;
  eo.seed = run.seed;
  eo.first = run.first;
  eo.end = run.end;
  eo.threads = r.threads;
  eo.progress = r.progress;
  try {
    run.evaluation = robust::EvaluateSamples(space, scenario, eo);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(fmt::format(
        "out of memory evaluating {} samples: the run keeps every sample's record; lower --samples or split "
        "the run with --shard K/N (then 'stepsynth merge')",
        count));
  }
  run.worst = WorstScenarios(space, scenario, run.seed, run.evaluation.records, r.worst);
  if (r.shards > 1) return run;

  run.summary = robust::Summarize(run.header, run.evaluation.records, run.worst, run.evaluation.interrupted);
  if (r.mujoco > 0 && !run.evaluation.interrupted) {
    // The rigid model's probability checked by an independent engine on the
    // first samples (robust/engine_agreement.hpp).
    const robust::EngineAgreement agreement = robust::CompareWithEngine(
        space, scenario, run.seed, run.evaluation.records, r.mujoco, fmt::format("MuJoCo {}", mj_versionString()),
        [](const Scenario& s) { return MujocoOpinion(s).outcome; },
        r.mujoco_progress ? r.mujoco_progress() : std::function<void(long, long)>{}, r.threads);
    run.summary["mujoco_check"] = robust::ToJson(agreement);
    run.mujoco_text = robust::AgreementText(agreement);
  }
  return run;
}

}  // namespace stepsynth::commands
