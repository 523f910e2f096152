// `stepsynth optimise shortest-slider|min-accel PROBLEM.toml` and
// `stepsynth compare DESIGNS.toml`: the design questions of problems/, with
// progress on stderr, Ctrl-C keeping the best point, and every answer written
// as a scenario, JSON and an optional HTML report (all atomically).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/output_file.hpp"
#include "core/atomic_file.hpp"
#include "core/result_io.hpp"
#include "core/scenario_toml.hpp"
#include "optimize/solver.hpp"
#include "problems/questions.hpp"
#include "problems/report_payloads.hpp"
#include "report/report_html.hpp"

namespace stepsynth::cli {
namespace {

namespace fs = std::filesystem;

struct OptimiseArgs {
  problems::Question question = problems::Question::kShortestSlider;
  std::string problem_path, json_path, scenario_out, report_path, sweep, backend, algorithm;
  int max_evaluations = 0, starts = 0, threads = -1;
  unsigned seed = 0;
  double max_time = 0.0;
  bool quiet = false;
  CLI::Option *json = nullptr, *scenario = nullptr, *report = nullptr, *sweep_opt = nullptr, *backend_opt = nullptr,
              *algorithm_opt = nullptr, *evals_opt = nullptr, *starts_opt = nullptr, *threads_opt = nullptr,
              *seed_opt = nullptr, *time_opt = nullptr;
};

int RunOptimise(const OptimiseArgs& a) {
  problems::ProblemSpec spec;
  try {
    spec = problems::LoadProblemToml(a.problem_path, a.question);
  } catch (const std::runtime_error& e) {  // unreadable file, not TOML (bad content is std::invalid_argument)
    throw InputError(e.what());
  }
  optimize::Options& o = spec.solver;
  if (a.backend_opt->count()) o.backend = a.backend == "ipopt" ? optimize::Backend::kIpopt : optimize::Backend::kNlopt;
  if (a.algorithm_opt->count()) o.algorithm = a.algorithm;
  if (a.evals_opt->count()) o.max_evaluations = a.max_evaluations;
  if (a.starts_opt->count()) o.starts = a.starts;
  if (a.threads_opt->count()) o.threads = a.threads;
  if (a.seed_opt->count()) o.seed = a.seed;
  if (a.time_opt->count()) o.max_time_s = a.max_time;
  o.progress = !a.quiet;
  std::string error;
  if (!o.IsValid(&error)) throw InputError("invalid solver option: " + error);
  problems::SweepSpec sweep;
  if (a.sweep_opt->count()) {
    try {
      sweep = problems::ParseSweep(a.sweep);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }

  optimize::ResetStop();
  optimize::InstallInterruptHandler();
  if (a.sweep_opt->count()) {
    const std::vector<problems::Answer> answers = problems::Sweep(spec, sweep);
    std::cout << problems::SweepTable(answers);
    const nlohmann::json json = problems::SweepToJson(answers, sweep);
    if (a.json->count()) WriteOutput(a.json_path, json.dump(2) + "\n"), std::cout << "wrote " << a.json_path << '\n';
    if (a.report->count()) {
      WriteReportHtml(a.report_path, problems::SweepReportPayload(answers, spec.objective, spec.name));
      std::cout << "wrote " << a.report_path << '\n';
    }
    return kExitOk;
  }

  const problems::Answer answer = problems::SolveProblem(spec);
  std::cout << answer.Report();
  const nlohmann::json json = problems::AnswerToJson(answer);
  if (a.scenario->count()) {
    WriteOutput(a.scenario_out, "# " + answer.verdict + "\n" + ScenarioToToml(answer.best));
    std::cout << "wrote " << a.scenario_out << '\n';
  }
  if (a.json->count()) WriteOutput(a.json_path, json.dump(2) + "\n"), std::cout << "wrote " << a.json_path << '\n';
  if (a.report->count()) {
    WriteReportHtml(a.report_path, problems::OptimiseReportPayload(answer));
    std::cout << "wrote " << a.report_path << '\n';
  }
  return kExitOk;
}

void AddOptimiseQuestion(CLI::App* parent, problems::Question q, std::shared_ptr<OptimiseArgs> args,
                         std::shared_ptr<problems::Question> chosen) {
  OptimiseArgs& a = *args;
  CLI::App* sub = parent->add_subcommand(
      ToString(q), q == problems::Question::kShortestSlider
                       ? "The lowest slider (least slider.height) that climbs with every requirement met"
                       : "The profile with the least peak |acceleration| (objective.kind = \"squared\": least "
                         "integral of a^2) that climbs");
  sub->callback([chosen, q] { *chosen = q; });
  sub->add_option("problem", a.problem_path, "Problem file (TOML; README: Problem files)")->required();
  a.json = sub->add_option("--json", a.json_path, "Write the answer (with the scenario and the problem echoed) as JSON")->type_name("FILE");
  a.scenario = sub->add_option("--scenario-out", a.scenario_out, "Write the optimum as a scenario TOML `stepsynth simulate` accepts")->type_name("FILE");
  a.report = sub->add_option("--report", a.report_path, "Write a self-contained HTML report")->type_name("FILE");
  a.sweep_opt = sub->add_option("--sweep", a.sweep, "Frontier over the step height: step.height=FROM:TO:STEP (units allowed, e.g. 1.5in:3.5in:0.25in)")->type_name("SPEC");
  a.backend_opt = sub->add_option("--backend", a.backend, "nlopt | ipopt (overrides solver.backend)")->check(CLI::IsMember({"nlopt", "ipopt"}));
  a.algorithm_opt = sub->add_option("--algorithm", a.algorithm, "NLopt algorithm, e.g. GN_ISRES, LN_COBYLA (overrides solver.algorithm)");
  a.evals_opt = sub->add_option("--max-evaluations", a.max_evaluations, "Simulation budget per start")->check(CLI::Range(1, 100000000));
  a.starts_opt = sub->add_option("--starts", a.starts, "Multi-start count")->check(CLI::Range(1, 10000));
  a.threads_opt = sub->add_option("--threads", a.threads, "Worker threads, 0 = all cores (at most 1024)")->check(CLI::Range(0, 1024));
  a.seed_opt = sub->add_option("--seed", a.seed, "Random seed");
  a.time_opt = sub->add_option("--max-time", a.max_time, "Wall-clock budget, s")->check(CLI::Range(1e-3, 1e7));
  sub->add_flag("--quiet", a.quiet, "No progress lines on stderr");
}

struct CompareArgs {
  std::string designs_path, json_path, report_path;
  CLI::Option *json = nullptr, *report = nullptr;
};

int RunCompare(const CompareArgs& a) {
  std::vector<problems::ComparedDesign> designs;
  try {
    designs = problems::LoadAndCompare(a.designs_path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::cout << problems::CompareTable(designs);
  if (a.json->count()) {
    WriteOutput(a.json_path, problems::CompareToJson(designs).dump(2) + "\n");
    std::cout << "wrote " << a.json_path << '\n';
  }
  if (a.report->count()) {
    WriteReportHtml(a.report_path, problems::CompareReportPayload(designs, "compare: " + a.designs_path));
    std::cout << "wrote " << a.report_path << '\n';
  }
  return kExitOk;
}

}  // namespace

Command AddOptimiseCommand(CLI::App& parent) {
  auto args = std::make_shared<OptimiseArgs>();
  auto chosen = std::make_shared<problems::Question>(problems::Question::kShortestSlider);
  CLI::App* sub = parent.add_subcommand("optimise", "Design optimisation: shortest-slider or min-accel");
  sub->alias("optimize");
  sub->require_subcommand(1);
  // Both questions share one argument block: only one is parsed per run.
  AddOptimiseQuestion(sub, problems::Question::kShortestSlider, args, chosen);
  auto args2 = std::make_shared<OptimiseArgs>();
  AddOptimiseQuestion(sub, problems::Question::kMinAccel, args2, chosen);
  return Command{sub, [args, args2, chosen] {
                   OptimiseArgs& a = *chosen == problems::Question::kShortestSlider ? *args : *args2;
                   a.question = *chosen;
                   return RunOptimise(a);
                 }};
}

Command AddCompareCommand(CLI::App& parent) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = parent.add_subcommand("compare", "Several designs on the same step side by side");
  sub->add_option("designs", args->designs_path, "Designs file (TOML; README: Designs files)")->required();
  args->json = sub->add_option("--json", args->json_path, "Write the comparison as JSON")->type_name("FILE");
  args->report = sub->add_option("--report", args->report_path, "Write a self-contained HTML report")->type_name("FILE");
  return Command{sub, [args] { return RunCompare(*args); }};
}

}  // namespace stepsynth::cli
