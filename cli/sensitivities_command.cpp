// `stepsynth sensitivities`: load a scenario, differentiate every margin,
// event time and the end state by the requested keys (core/sensitivity/),
// print the ranked table and write the JSON atomically.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/output_paths.hpp"
#include "cli/output_plan.hpp"
#include "commands/scenario_overrides.hpp"
#include "commands/sensitivity_run.hpp"
#include "problems/problem_spec.hpp"

namespace stepsynth::cli {
namespace {

struct SensitivitiesArgs {
  std::string scenario_path;
  std::string json_path;
  std::string problem_path;
  std::vector<std::string> wrt;
  bool check = false;
  SensitivityOptions options;
  bool exact_central = false;
  bool fast = false;
  std::string differences;
  std::string variational;
  std::string segment_scheme;
  CLI::Option* json = nullptr;
  CLI::Option* problem = nullptr;
};

int RunSensitivitiesCommand(const SensitivitiesArgs& a) {
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  std::vector<NamedPath> inputs = {{"the scenario file", a.scenario_path}};
  if (a.problem->count() > 0) inputs.push_back({"the problem file", a.problem_path});
  OutputPlan plan(inputs, outputs);
  std::ostream& out = plan.messages();

  const Scenario scenario = commands::LoadScenarioWithOverrides(a.scenario_path, {});  // validated by the loader
  // A problem file's variables give the ranges of the ranked table.
  std::map<std::string, std::pair<double, double>> bounds;
  if (a.problem->count() > 0) {
    const problems::ProblemSpec spec = problems::LoadProblemToml(a.problem_path, problems::Question::kShortestSlider);
    for (const problems::DesignParameter& p : spec.parameters) bounds[p.key] = {p.lower, p.upper};
  }
  const std::vector<commands::SensitivityKey> keys = commands::SelectSensitivityKeys(scenario, a.wrt, bounds);
  SensitivityOptions options = a.options;
  if (a.fast) {
    options.route = VariationalRoute::kStepJacobians;
    options.central = false;
    options.segment_scheme = SegmentScheme::kRungeKutta4;
  }
  if (!a.differences.empty()) options.central = a.differences == "central";
  if (a.variational == "stages") options.route = VariationalRoute::kStageDifferences;
  if (a.variational == "step-jacobians") options.route = VariationalRoute::kStepJacobians;
  if (a.segment_scheme == "dormand-prince") options.segment_scheme = SegmentScheme::kDormandPrince;
  if (a.segment_scheme == "rk4") options.segment_scheme = SegmentScheme::kRungeKutta4;
  if (a.exact_central)
    options.replay_rtol = 0.0, options.central = true, options.route = VariationalRoute::kStageDifferences;
  const commands::SensitivityRun run = commands::RunSensitivities(scenario, keys, a.check, 1e-5, options);

  if (plan.Has("--json")) plan.Set("--json", commands::SensitivityRunToJson(run, scenario).dump(2) + "\n");
  out << commands::SensitivityRunText(run, a.scenario_path);
  out.flush();
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddSensitivitiesCommand(CLI::App& parent) {
  auto args = std::make_shared<SensitivitiesArgs>();
  SensitivitiesArgs& a = *args;
  CLI::App* sub = parent.add_subcommand(
      "sensitivities",
      "Exact derivatives of every margin, event time and the end state with respect to scenario keys, "
      "carried through the run's events (not differences of simulations), and which key moves each margin most. "
      "Exits 0 when the run ran, 2 on bad input (nothing written).");
  sub->add_option("scenario", a.scenario_path, "Scenario file (TOML)")->required();
  a.json = sub->add_option("--json", a.json_path,
                           "Write {outputs: {NAME: {value, gradient: {KEY: d/dKEY}}}, event_sequence, keys, scenario} "
                           "as JSON to FILE")
               ->type_name("FILE");
  sub->add_option("--wrt", a.wrt,
                  "The keys to differentiate by, comma-separated (default: every key a problem can free that "
                  "applies to this scenario; any numeric robot.*, slider.*, step.*, initial.* key too)")
      ->delimiter(',')
      ->type_name("KEY,...");
  a.problem = sub->add_option("--problem", a.problem_path,
                              "A problem file whose variables' bounds scale the ranked table (default: 20 % of "
                              "each key's value)")
                  ->type_name("PROBLEM.toml");
  sub->add_flag("--check", a.check,
                "Also compare every gradient with central differences of whole simulations (two steps, only where "
                "the event sequence is the same on both sides) and print the median and worst relative error");
  sub->add_option("--replay-rtol", a.options.replay_rtol,
                  "The relative tolerance of the run whose steps carry the sensitivities (0: the run's own "
                  "steps; docs/sensitivities.md, Cost)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--differences", a.differences,
                  "The directional differences of the right-hand side: central or forward (default: "
                  "SensitivityOptions::central)")
      ->check(CLI::IsMember({"central", "forward"}));
  sub->add_option("--variational", a.variational,
                  "How the sensitivities are integrated between events: stages (a directional difference per "
                  "key at every Runge-Kutta stage) or step-jacobians (the Jacobians once per step, interpolated "
                  "in time) (default: SensitivityOptions::route)")
      ->check(CLI::IsMember({"stages", "step-jacobians"}));
  sub->add_option("--segment-scheme", a.segment_scheme,
                  "With step-jacobians, how the sensitivities are integrated over each step on the interpolated "
                  "Jacobians: dormand-prince (six stages) or rk4 (four, one interpolation per step) (default: "
                  "SensitivityOptions::segment_scheme)")
      ->check(CLI::IsMember({"dormand-prince", "rk4"}));
  CLI::Option* exact = sub->add_flag("--exact-grid-central", a.exact_central,
                                     "The replay on the run's own steps with central differences at every "
                                     "stage (the slower reference of docs/sensitivities.md)");
  sub->add_flag("--fast", a.fast,
                "The fastest route, --variational step-jacobians --differences forward --segment-scheme rk4, "
                "which those options refine when given too: about 5x one simulation's time against the "
                "default's 15x-18x, with median errors against whole runs' differences up to 60x the "
                "default's (docs/sensitivities.md, Cost)")
      ->excludes(exact);
  return Command{sub, [args] { return RunSensitivitiesCommand(*args); }, kTrajectoryLimits};
}

}  // namespace stepsynth::cli
