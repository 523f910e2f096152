// `stepsynth optimise shortest-slider|min-accel|tallest-step PROBLEM.toml` and
// `stepsynth compare DESIGNS.toml`: the design questions of problems/, with
// progress on stderr, Ctrl-C keeping the best point, and every answer written
// as a scenario, JSON and an optional HTML report (all atomically).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/number_option.hpp"
#include "commands/input_error.hpp"
#include "commands/optimise_run.hpp"
#include "cli/output_plan.hpp"
#include "cli/units_option.hpp"
#include "core/sim/result_io.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "optimize/solver.hpp"
#include "problems/input_files.hpp"
#include "optimize/thread_pool.hpp"
#include "problems/questions.hpp"
#include "problems/report_payloads.hpp"
#include "report/report_html.hpp"

namespace stepsynth::cli {
namespace {

namespace fs = std::filesystem;

struct OptimiseArgs {
  problems::Question question = problems::Question::kShortestSlider;
  std::string problem_path, json_path, scenario_out, report_path, sweep, backend, algorithm, strategy, polish;
  int max_evaluations = 0, starts = 0, threads = -1;
  unsigned seed = 0;
  double max_time = 0.0;
  bool quiet = false;
  bool no_mujoco = false;
  bool no_slider = false;
  std::string shard;
  std::vector<std::string> seed_from;
  UnitsFlag units;
  CLI::Option *shard_opt = nullptr, *json = nullptr, *scenario = nullptr, *report = nullptr, *sweep_opt = nullptr, *backend_opt = nullptr,
              *algorithm_opt = nullptr, *evals_opt = nullptr, *starts_opt = nullptr, *threads_opt = nullptr,
              *seed_opt = nullptr, *time_opt = nullptr, *strategy_opt = nullptr, *polish_opt = nullptr;
};

/// The flags that were given, as the library's options (commands/optimise_run.hpp).
commands::OptimiseOptions OptionsOf(const OptimiseArgs& a) {
  commands::OptimiseOptions o;
  if (a.strategy_opt->count()) o.strategy = a.strategy;
  if (a.polish_opt->count()) o.polish = a.polish;
  if (a.backend_opt->count()) o.backend = a.backend;
  if (a.algorithm_opt->count()) o.algorithm = a.algorithm;
  if (a.evals_opt->count()) o.max_evaluations = a.max_evaluations;
  if (a.starts_opt->count()) o.starts = a.starts;
  if (a.threads_opt->count()) o.threads = a.threads;
  if (a.seed_opt->count()) o.seed = a.seed;
  if (a.time_opt->count()) o.max_time = a.max_time;
  if (a.sweep_opt->count()) o.sweep = a.sweep;
  o.quiet = a.quiet;
  o.no_mujoco = a.no_mujoco;
  o.no_slider = a.no_slider;
  if (a.shard_opt->count()) o.shard = a.shard;
  o.seed_from = a.seed_from;
  o.units = a.units.Given();
  return o;
}

int RunOptimise(const OptimiseArgs& a) {
  const commands::OptimiseOptions options = OptionsOf(a);
  const problems::ProblemSpec spec = commands::LoadOptimiseProblem(a.problem_path, a.question, options);
  if (options.shard && !a.json->count())
    throw commands::InputError(fmt::format("--shard {}: give --json FILE, the shard file `stepsynth merge` reads", a.shard));
  if (options.shard && (a.report->count() || a.scenario->count()))
    throw commands::InputError(fmt::format("--shard {}: a shard is part of a sweep; --report and --scenario-out belong "
                                           "to `stepsynth merge` of every shard (--report)",
                                           a.shard));
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.scenario, "--scenario-out", a.scenario_out);
  AddIfGiven(outputs, a.report, "--report", a.report_path);
  std::vector<NamedPath> inputs;
  for (const problems::InputFile& in : problems::ProblemFileInputs(a.problem_path)) inputs.push_back({in.role, in.path.string()});
  for (const std::string& path : a.seed_from) inputs.push_back({"--seed-from file", path});
  OutputPlan plan(inputs, outputs);
  std::ostream& out = plan.messages();

  optimize::ResetStop();
  optimize::InstallInterruptHandler();
  const commands::OptimiseRun run = commands::RunOptimise(spec, options, a.problem_path);
  out << run.text;
  if (plan.Has("--json")) plan.Set("--json", run.json.dump(2) + "\n");
  if (run.swept) {
    if (plan.Has("--report")) plan.Set("--report", RenderReportHtml(problems::SweepReportPayload(run.json)));
    plan.Commit();
    return kExitOk;
  }
  const problems::Answer& answer = run.answers.front();
  if (plan.Has("--scenario-out")) plan.Set("--scenario-out", "# " + answer.verdict + "\n" + ScenarioToToml(answer.best));
  if (plan.Has("--report")) plan.Set("--report", RenderReportHtml(problems::OptimiseReportPayload(run.json)));
  plan.Commit();
  return kExitOk;
}

void AddOptimiseQuestion(CLI::App* parent, problems::Question q, std::shared_ptr<OptimiseArgs> args,
                         std::shared_ptr<problems::Question> chosen) {
  OptimiseArgs& a = *args;
  CLI::App* sub = parent->add_subcommand(
      ToString(q), q == problems::Question::kShortestSlider
                       ? "The lowest slider (least slider.height) that climbs with every requirement met"
                   : q == problems::Question::kTallestStep
                       ? "The tallest step (greatest step.height, a variable of the problem) that the robot climbs "
                         "with every requirement met"
                       : "The profile with the least peak |acceleration| (objective.kind = \"squared\": least "
                         "integral of a^2) that climbs");
  sub->callback([chosen, q] { *chosen = q; });
  sub->add_option("problem", a.problem_path, "Problem file (TOML; README: Problem files)")->required();
  a.json = sub->add_option("--json", a.json_path, "Write the answer (with the scenario and the problem echoed) as JSON")->type_name("FILE");
  a.scenario = sub->add_option("--scenario-out", a.scenario_out, "Write the optimum as a scenario TOML `stepsynth simulate` accepts")->type_name("FILE");
  a.report = sub->add_option("--report", a.report_path, "Write a self-contained HTML report")->type_name("FILE");
  a.sweep_opt = sub->add_option("--sweep", a.sweep, "Frontier over the step height: step.height=FROM:TO:STEP (units allowed, e.g. 1.5in:3.5in:0.25in)")->type_name("SPEC");
  a.strategy_opt = sub->add_option("--strategy", a.strategy, "synthesis (default) | backend: the NLopt/Ipopt back-end alone (overrides solver.strategy)")->check(CLI::IsMember({"synthesis", "backend"}));
  a.polish_opt = sub->add_option("--polish", a.polish, "gradient (default): SLSQP on the climb's exact gradients, held to each candidate's event sequence | ipopt: Ipopt on them | mma: MMA on them | cobyla (overrides solver.polish)")->check(CLI::IsMember({"gradient", "ipopt", "mma", "cobyla"}));
  a.backend_opt = sub->add_option("--backend", a.backend, "nlopt | ipopt (overrides solver.backend)")->check(CLI::IsMember({"nlopt", "ipopt"}));
  a.algorithm_opt = sub->add_option("--algorithm", a.algorithm, "NLopt algorithm, e.g. GN_ISRES, LN_COBYLA (overrides solver.algorithm)");
  a.evals_opt = sub->add_option("--max-evaluations", a.max_evaluations, "Simulation budget (synthesis: in all, replacing a robust question's stage counts; backend: per start; default: solver.max_evaluations)")->check(IntegerIn(1, 100000000, "a number of simulations, e.g. 5000"));
  a.starts_opt = sub->add_option("--starts", a.starts, "Independent starts (synthesis: K whole searches from seeds seed .. seed + K - 1, each with the full budget, the best answer and the spread of the K; backend: multi-start per solve)")->check(IntegerIn(1, 10000, "a number of starts, e.g. 4"));
  a.threads_opt = sub->add_option("--threads", a.threads, "Worker threads, 0 = all cores (at most 256)")->check(IntegerIn(0, 256, "a number of threads, 0 = all cores"));
  a.seed_opt = sub->add_option("--seed", a.seed, "Random seed")->check(IntegerIn(0, 4294967295LL, "an integer seed in [0, 2^32 - 1]"));
  a.time_opt = sub->add_option("--max-time", a.max_time, "Wall-clock cap, s (default: solver.max_time, 7200 s; the counts are the budget, and an answer the cap ended says it is not reproducible)")->check(NumberIn(1e-3, 1e7, "seconds, a plain number such as 120"));
  sub->add_flag("--quiet", a.quiet, "No progress lines on stderr");
  sub->add_flag("--no-mujoco", a.no_mujoco, "Verify in the rigid model only (sets solver.confirm_with_mujoco = false)");
  sub->add_flag("--no-slider", a.no_slider, "The robot without its slider: slider.locked = true with a negligible mass (1e-3 of robot.mass), every slider.* variable removed; not with shortest-slider (default: off)");
  a.shard_opt = sub->add_option("--shard", a.shard, "With --sweep: solve only shard K of N, the heights [floor((K-1) n / N), floor(K n / N)) of the n, written by --json for `stepsynth merge` (default: every height)")->type_name("K/N");
  sub->add_option("--seed-from", a.seed_from, "With --shard: seed each height with the feasible designs below it in these shard, sweep or answer JSON files (default: none)")->type_name("FILE...");
  AddUnitsOption(sub, a.units);
}

struct CompareArgs {
  std::string designs_path, json_path, report_path;
  bool no_mujoco = false;
  bool quiet = false;
  UnitsFlag units;
  CLI::Option *json = nullptr, *report = nullptr;
};

int RunCompare(const CompareArgs& a) {
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.report, "--report", a.report_path);
  std::vector<NamedPath> inputs;
  for (const problems::InputFile& in : problems::DesignsFileInputs(a.designs_path)) inputs.push_back({in.role, in.path.string()});
  OutputPlan plan(inputs, outputs);
  std::ostream& out = plan.messages();
  optimize::ResetStop();
  optimize::InstallInterruptHandler();  // a method design's search stops with its best point
  const commands::CompareRun run = commands::RunCompare(a.designs_path, a.no_mujoco, a.units.Given(), !a.quiet);
  out << run.text;
  if (plan.Has("--json")) plan.Set("--json", run.json.dump(2) + "\n");
  if (plan.Has("--report")) plan.Set("--report", RenderReportHtml(problems::CompareReportPayload(run.json, "compare: " + a.designs_path)));
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddOptimiseCommand(CLI::App& parent) {
  auto args = std::make_shared<OptimiseArgs>();
  auto chosen = std::make_shared<problems::Question>(problems::Question::kShortestSlider);
  CLI::App* sub = parent.add_subcommand("optimise", "Design optimisation: shortest-slider, min-accel or tallest-step");
  sub->alias("optimize");
  sub->require_subcommand(1);
  // Both questions share one argument block: only one is parsed per run.
  AddOptimiseQuestion(sub, problems::Question::kShortestSlider, args, chosen);
  auto args2 = std::make_shared<OptimiseArgs>();
  AddOptimiseQuestion(sub, problems::Question::kMinAccel, args2, chosen);
  auto args3 = std::make_shared<OptimiseArgs>();
  AddOptimiseQuestion(sub, problems::Question::kTallestStep, args3, chosen);
  return Command{sub, [args, args2, args3, chosen] {
                   OptimiseArgs& a = *chosen == problems::Question::kShortestSlider ? *args
                                     : *chosen == problems::Question::kMinAccel     ? *args2
                                                                                    : *args3;
                   a.question = *chosen;
                   return RunOptimise(a);
                 },
                 "solver.max_evaluations (every evaluation is kept in the history), --threads, simulation.max_samples"};
}

Command AddCompareCommand(CLI::App& parent) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = parent.add_subcommand("compare", "Several designs on the same step side by side");
  sub->add_option("designs", args->designs_path, "Designs file (TOML; README: Designs files)")->required();
  args->json = sub->add_option("--json", args->json_path, "Write the comparison as JSON")->type_name("FILE");
  args->report = sub->add_option("--report", args->report_path, "Write a self-contained HTML report")->type_name("FILE");
  sub->add_flag("--no-mujoco", args->no_mujoco,
                "Do not ask MuJoCo about the climbing designs (method designs: solver.confirm_with_mujoco still applies, "
                "and with no engine they are not verified)");
  sub->add_flag("--quiet", args->quiet, "No progress lines on stderr");
  AddUnitsOption(sub, args->units);
  return Command{sub, [args] { return RunCompare(*args); },
                 "common.robustness_samples, common.gap_sweep, the method designs' solver.max_evaluations, "
                 "simulation.max_samples"};
}

}  // namespace stepsynth::cli
