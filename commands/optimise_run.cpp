#include "commands/optimise_run.hpp"

#include <functional>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "commands/mujoco_opinion.hpp"
#include "commands/output_units.hpp"
#include "optimize/solver.hpp"
#include "optimize/thread_pool.hpp"
#include "problems/input_files.hpp"
#include "problems/multi_start.hpp"
#include "problems/no_slider.hpp"
#include "robust/shards.hpp"
#include "commands/sweep_shard_run.hpp"

namespace stepsynth::commands {

namespace {

void CheckRange(const char* flag, long long value, long long lo, long long hi) {
  if (value < lo || value > hi) throw InputError(fmt::format("{} {}: must be in [{}, {}]", flag, value, lo, hi));
}

void CheckMember(const char* flag, const std::string& value, std::initializer_list<const char*> names) {
  std::string list;
  for (const char* n : names) {
    if (value == n) return;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError(fmt::format("{} {}: must be one of {}", flag, value, list));
}

}  // namespace

problems::Question ParseQuestion(const std::string& name) {
  if (name == "shortest-slider" || name == "shortest_slider") return problems::Question::kShortestSlider;
  if (name == "min-accel" || name == "min_accel") return problems::Question::kMinAccel;
  if (name == "tallest-step" || name == "tallest_step") return problems::Question::kTallestStep;
  throw InputError(fmt::format("question {}: must be shortest-slider, min-accel or tallest-step", name));
}

problems::ProblemSpec LoadOptimiseProblem(const std::string& path, problems::Question question,
                                          const OptimiseOptions& a) {
  problems::ProblemSpec spec;
  try {
    spec = problems::LoadProblemToml(path, question);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // unreadable file, not TOML (bad content is std::invalid_argument)
    throw InputError(e.what());
  }
  optimize::Options& o = spec.solver;
  if (a.strategy) CheckMember("--strategy", *a.strategy, {"synthesis", "backend"});
  if (a.backend) CheckMember("--backend", *a.backend, {"nlopt", "ipopt"});
  if (a.polish) CheckMember("--polish", *a.polish, {"gradient", "ipopt", "mma", "cobyla"});
  if (a.max_evaluations) CheckRange("--max-evaluations", *a.max_evaluations, 1, 100000000);
  if (a.starts) CheckRange("--starts", *a.starts, 1, 10000);
  if (a.threads) CheckRange("--threads", *a.threads, 0, optimize::ThreadPool::kMaxWorkers);
  if (a.seed) CheckRange("--seed", *a.seed, 0, 4294967295LL);
  if (a.max_time && !(*a.max_time >= 1e-3 && *a.max_time <= 1e7))
    throw InputError(fmt::format("--max-time {}: must be in [0.001, 1e7] s", *a.max_time));
  // --backend / --algorithm name the backend strategy's solver: giving one selects it.
  if (a.backend || a.algorithm) spec.strategy = problems::Strategy::kBackend;
  if (a.strategy) spec.strategy = *a.strategy == "backend" ? problems::Strategy::kBackend : problems::Strategy::kSynthesis;
  if (a.backend) o.backend = *a.backend == "ipopt" ? optimize::Backend::kIpopt : optimize::Backend::kNlopt;
  if (a.algorithm) o.algorithm = *a.algorithm;
  if (a.polish) spec.synthesis.polish = *problems::PolishMethodNamed(*a.polish);  // a member, checked above
  if (a.max_evaluations) o.max_evaluations = static_cast<int>(*a.max_evaluations);
  if (a.starts) o.starts = static_cast<int>(*a.starts);
  if (a.threads) o.threads = static_cast<int>(*a.threads);
  if (a.seed) o.seed = static_cast<unsigned>(*a.seed);
  if (a.max_time) o.max_time_s = *a.max_time;
  o.progress = !a.quiet;
  if (a.no_mujoco) spec.confirm.required = false;
  if (!a.seed_from.empty() && !a.shard)
    throw InputError("--seed-from: seeds the heights of a sharded sweep; give --sweep and --shard K/N with it");
  if (a.shard && !a.sweep)
    throw InputError(fmt::format("--shard {}: a shard is a share of a sweep's heights; give --sweep step.height=FROM:TO:STEP",
                                 *a.shard));
  if (a.shard) {
    try {
      (void)robust::ParseShard(*a.shard);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  if (a.no_slider) {
    try {
      problems::LockSlider(spec);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  if (a.units) spec.units = OutputUnits(a.units, {});
  o.objective_text = [objective = spec.objective, units = spec.units](double minimised) {
    return problems::ObjectiveText(objective, problems::ShownObjective(objective, minimised), units);
  };
  spec.confirm.engine = MujocoSecondOpinion();  // asked when solver.confirm_with_mujoco (problems/confirmation.hpp)
  std::string error;
  if (!o.IsValid(&error)) throw InputError("invalid solver option: " + error);
  if (a.sweep) {
    try {
      (void)problems::ParseSweep(*a.sweep);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  return spec;
}

namespace {

/// What --no-slider did, as the first line of the text.
std::string NoSliderLine(const problems::ProblemSpec& spec) {
  return fmt::format("--no-slider: the slider is locked (slider.locked = true, welded at rest, mass {:.3g} g: the "
                     "robot without it); no slider.* variable is searched\n",
                     spec.base.slider.mass_kg * 1000.0);
}

OptimiseRun Solve(const problems::ProblemSpec& spec, const OptimiseOptions& options, const std::string& problem_path) {
  if (options.shard) return RunSweepShard(spec, options, problem_path);
  OptimiseRun run;
  if (options.sweep) {
    const problems::SweepSpec sweep = problems::ParseSweep(*options.sweep);  // checked by LoadOptimiseProblem
    run.swept = true;
    run.answers = problems::Sweep(spec, sweep);
    run.text = problems::SweepTable(run.answers);
    run.json = problems::SweepToJson(run.answers, sweep);
    return run;
  }
  run.answers.push_back(problems::SolveWithStarts(spec));
  run.text = run.answers.front().Report();
  run.json = problems::AnswerToJson(run.answers.front());
  return run;
}

}  // namespace

OptimiseRun RunOptimise(const problems::ProblemSpec& spec, const OptimiseOptions& options,
                        const std::string& problem_path) {
  OptimiseRun run = Solve(spec, options, problem_path);
  if (options.no_slider) {
    run.text = NoSliderLine(spec) + run.text;
    run.json["no_slider"] = true;
  }
  return run;
}

CompareRun RunCompare(const std::string& designs_path, bool no_mujoco, const std::optional<std::string>& units_flag,
                      bool progress) {
  std::vector<std::filesystem::path> inputs;
  for (const problems::InputFile& in : problems::DesignsFileInputs(designs_path)) inputs.push_back(in.path);
  const UnitSystem units = OutputUnits(units_flag, inputs);
  CompareRun run;
  try {
    std::function<void(const std::string&)> note;
    if (progress) note = [](const std::string& line) { std::cerr << line << std::flush; };
    run.designs =
        problems::LoadAndCompare(designs_path, no_mujoco ? problems::SecondOpinionEngine{} : MujocoSecondOpinion(), note);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  run.text = problems::CompareTable(run.designs, units);
  run.json = problems::CompareToJson(run.designs);
  return run;
}

}  // namespace stepsynth::commands
