// `stepsynth optimise shortest-slider|min-accel PROBLEM.toml` and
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
#include "cli/output_paths.hpp"
#include "core/atomic_file.hpp"
#include "core/result_io.hpp"
#include "core/scenario_toml.hpp"
#include "optimize/solver.hpp"
#include "optimize/thread_pool.hpp"
#include "problems/questions.hpp"
#include "report/report_html.hpp"

namespace stepsynth::cli {
namespace {

namespace fs = std::filesystem;

void WriteOutput(const std::string& path, const std::string& content) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  WriteFileAtomically(path, content);
}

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

nlohmann::json OptimiseReportPayload(const problems::Answer& a) {
  nlohmann::json answer = problems::AnswerToJson(a);
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : answer["history"])
    history.push_back({{"evaluation", h["evaluation"]}, {"objective", h["objective"]},
                       {"worst_constraint", h["worst_constraint"]},
                       {"feasible", h["worst_constraint"].is_number() && h["worst_constraint"].get<double>() >= 0}});
  nlohmann::json result = answer["result"];
  result["label"] = a.best.name;
  result["requirements"] = {{"climb_margin", a.spec.requirements.climb_margin_m}};
  return {{"kind", "optimise"},
          {"title", fmt::format("{}: {}", ToString(a.spec.question), a.spec.name)},
          {"objective_name", ToString(a.spec.objective)},
          {"history", history},
          {"designs", {{{"label", a.best.name}, {"result", result}, {"variables", answer["variables"]},
                        {"constraints", answer["constraints"]}}}}};
}

int RunOptimise(const OptimiseArgs& a) {
  problems::ProblemSpec spec;
  try {
    spec = problems::LoadProblemToml(a.problem_path, a.question);
  } catch (const std::runtime_error& e) {  // unreadable file, not TOML (bad content is std::invalid_argument)
    throw InputError(e.what());
  }
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.scenario, "--scenario-out", a.scenario_out);
  AddIfGiven(outputs, a.report, "--report", a.report_path);
  const fs::path base = fs::path(a.problem_path).parent_path() / spec.base_path;
  CheckOutputPaths({{"the problem file", a.problem_path}, {"the base scenario", base.string()}}, outputs);
  std::ostream& out = MessageStream(outputs);
  if (a.threads_opt->count() && (a.threads < 0 || a.threads > optimize::ThreadPool::kMaxWorkers))
    throw InputError(fmt::format("--threads {}: must be 0 (all cores) to {}", a.threads, optimize::ThreadPool::kMaxWorkers));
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
    out << problems::SweepTable(answers);
    const nlohmann::json json = problems::SweepToJson(answers, sweep);
    if (a.json->count()) WriteOutput(a.json_path, json.dump(2) + "\n"), out << "wrote " << a.json_path << '\n';
    if (a.report->count()) {
      nlohmann::json frontier = nlohmann::json::array();
      for (const problems::Answer& ans : answers) {
        nlohmann::json point = {{"step_height", ans.spec.base.step.height_m}, {"label", ans.verdict}};
        const bool ok = ans.summary.feasible && !ans.summary.x.empty();
        const double value = ans.summary.objective;
        point["slider_height"] = ok && spec.objective == problems::Objective::kSliderHeight ? nlohmann::json(value) : nlohmann::json(nullptr);
        point["peak_accel"] = ok && spec.objective != problems::Objective::kSliderHeight ? nlohmann::json(value) : nlohmann::json(nullptr);
        if (!ans.summary.x.empty()) point["result"] = ResultToJson(ans.result, ans.best);
        frontier.push_back(point);
      }
      WriteReportHtml(a.report_path, {{"kind", "sweep"}, {"title", "frontier: " + spec.name}, {"frontier", frontier}});
      out << "wrote " << a.report_path << '\n';
    }
    return kExitOk;
  }

  const problems::Answer answer = problems::SolveProblem(spec);
  out << answer.Report();
  const nlohmann::json json = problems::AnswerToJson(answer);
  if (a.scenario->count()) {
    WriteOutput(a.scenario_out, "# " + answer.verdict + "\n" + ScenarioToToml(answer.best));
    out << "wrote " << a.scenario_out << '\n';
  }
  if (a.json->count()) WriteOutput(a.json_path, json.dump(2) + "\n"), out << "wrote " << a.json_path << '\n';
  if (a.report->count()) {
    WriteReportHtml(a.report_path, OptimiseReportPayload(answer));
    out << "wrote " << a.report_path << '\n';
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
  a.evals_opt = sub->add_option("--max-evaluations", a.max_evaluations, "Simulation budget per start");
  a.starts_opt = sub->add_option("--starts", a.starts, "Multi-start count");
  a.threads_opt = sub->add_option("--threads", a.threads, "Worker threads, 0 = all cores");
  a.seed_opt = sub->add_option("--seed", a.seed, "Random seed");
  a.time_opt = sub->add_option("--max-time", a.max_time, "Wall-clock budget, s");
  sub->add_flag("--quiet", a.quiet, "No progress lines on stderr");
}

struct CompareArgs {
  std::string designs_path, json_path, report_path;
  CLI::Option *json = nullptr, *report = nullptr;
};

int RunCompare(const CompareArgs& a) {
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.report, "--report", a.report_path);
  std::vector<NamedPath> inputs = {{"the designs file", a.designs_path}};
  CheckOutputPaths(inputs, outputs);
  std::ostream& out = MessageStream(outputs);
  std::vector<problems::ComparedDesign> designs;
  try {
    designs = problems::LoadAndCompare(a.designs_path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  for (const auto& d : designs) {  // the scenarios it read: "FILE" or "hand-tuned from FILE"
    const std::string file = d.source.starts_with("hand-tuned from ") ? d.source.substr(16) : d.source;
    inputs.push_back({fmt::format("the scenario of design '{}'", d.name),
                      (fs::path(a.designs_path).parent_path() / file).string()});
  }
  CheckOutputPaths(inputs, outputs);
  out << problems::CompareTable(designs);
  if (a.json->count()) {
    WriteOutput(a.json_path, problems::CompareToJson(designs).dump(2) + "\n");
    out << "wrote " << a.json_path << '\n';
  }
  if (a.report->count()) {
    nlohmann::json results = nlohmann::json::array();
    for (const auto& d : designs) {
      nlohmann::json r = ResultToJson(d.result, d.scenario);
      r["label"] = d.name;
      results.push_back(r);
    }
    WriteReportHtml(a.report_path, {{"kind", "compare"}, {"title", "compare: " + a.designs_path}, {"results", results}});
    out << "wrote " << a.report_path << '\n';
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
