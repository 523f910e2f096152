// `stepsynth simulate`: load a scenario, apply command-line overrides, run it,
// print the report and write the JSON / CSV results atomically.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/number_option.hpp"
#include "commands/scenario_overrides.hpp"
#include "commands/simulate_run.hpp"
#include "cli/output_plan.hpp"
#include "cli/units_option.hpp"
#include "commands/output_units.hpp"
#include "io/atomic_file.hpp"
#include "core/sim/result_io.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "report/report_html.hpp"

namespace stepsynth::cli {

namespace {

/// Values of the options; the CLI::Option pointers tell which were given.
struct SimulateArgs {
  std::string scenario_path;
  std::string json_path;
  std::string csv_path;
  std::string report_path;
  bool full = false;
  bool no_mujoco = false;  ///< --no-mujoco: no second opinion on a climb
  UnitsFlag units;         ///< --units si|imperial

  double rate_hz = 0.0;
  std::string model_name;       ///< "rigid" | "thesis" (checked by CLI11)
  std::string integrator_name;  ///< "cvode" | "euler" | "dopri5" | "tsit5" (checked by CLI11)
  double dt_s = 0.0;
  double rtol = 0.0;
  double atol = 0.0;
  double duration_s = 0.0;

  CLI::Option* json = nullptr;
  CLI::Option* csv = nullptr;
  CLI::Option* report = nullptr;
  CLI::Option* rate = nullptr;
  CLI::Option* model_opt = nullptr;
  CLI::Option* integrator_opt = nullptr;
  CLI::Option* dt = nullptr;
  CLI::Option* rtol_opt = nullptr;
  CLI::Option* atol_opt = nullptr;
  CLI::Option* duration = nullptr;
};

/// Applies the options that were given; returns whether any was.
bool ApplyOverrides(const SimulateArgs& a, Scenario& s) {
  bool any = false;
  auto given = [&](const CLI::Option* opt) {
    const bool yes = opt->count() > 0;
    any = any || yes;
    return yes;
  };
  SimulationOptions& sim = s.simulation;
  if (given(a.rate)) sim.sample_rate_hz = a.rate_hz;
  if (given(a.model_opt)) {
    sim.model = a.model_name == "thesis" ? ModelFamily::kThesis : ModelFamily::kRigid;
  }
  if (given(a.integrator_opt)) {
    sim.integrator = a.integrator_name == "euler"    ? IntegratorKind::kEuler
                     : a.integrator_name == "dopri5" ? IntegratorKind::kDopri5
                     : a.integrator_name == "tsit5"  ? IntegratorKind::kTsit5
                                                     : IntegratorKind::kCvode;
  }
  if (given(a.dt)) sim.dt_s = a.dt_s;
  if (given(a.rtol_opt)) sim.rtol = a.rtol;
  if (given(a.atol_opt)) sim.atol = a.atol;
  if (given(a.duration)) sim.duration_s = a.duration_s;
  return any;
}

int RunSimulate(const SimulateArgs& a) {
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.csv, "--csv", a.csv_path);
  AddIfGiven(outputs, a.report, "--report", a.report_path);
  OutputPlan plan({{"the scenario file", a.scenario_path}}, outputs);
  std::ostream& out = plan.messages();

  Scenario scenario = commands::LoadScenarioWithOverrides(a.scenario_path, {});  // validated by the loader
  const bool overridden = ApplyOverrides(a, scenario);
  try {
    Validate(scenario);
  } catch (const std::invalid_argument& e) {
    if (!overridden) throw;
    throw InputError(fmt::format("invalid command-line override: {}", e.what()));
  }

  const commands::SimulateRun run = commands::RunSimulate(scenario, !a.no_mujoco);

  // Render everything before writing anything.
  if (plan.Has("--json")) plan.Set("--json", commands::SimulateRunToJson(run, scenario).dump(2) + "\n");
  if (plan.Has("--csv")) plan.Set("--csv", TrajectoryCsv(run.result));
  if (plan.Has("--report")) {
    nlohmann::json payload = commands::SimulateRunToJson(run, scenario);  // MuJoCo's opinion included
    payload["kind"] = "simulate";
    plan.Set("--report", RenderReportHtml(payload));
  }

  out << commands::SimulateRunText(run, scenario, a.scenario_path, a.full,
                                   commands::OutputUnits(a.units.Given(), {a.scenario_path}));
  out.flush();
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddSimulateCommand(CLI::App& parent) {
  auto args = std::make_shared<SimulateArgs>();
  SimulateArgs& a = *args;
  CLI::App* sub = parent.add_subcommand(
      "simulate",
      "Simulate one scenario and report its outcome and margins. Exits 0 whether or not the "
      "robot climbed, 2 on bad input (nothing written).");

  sub->add_option("scenario", a.scenario_path, "Scenario file (TOML)")->required();
  a.json = sub->add_option("--json", a.json_path,
                           "Write the result (outcome, margins, events, trajectory, scenario "
                           "echo) as JSON to FILE")
               ->type_name("FILE");
  a.csv = sub->add_option("--csv", a.csv_path, "Write the sampled trajectory as CSV to FILE")
              ->type_name("FILE");
  a.report = sub->add_option("--report", a.report_path,
                             "Write a self-contained HTML report (plots, animation of the climb) "
                             "to FILE")
                 ->type_name("FILE.html");
  a.rate = sub->add_option("--rate", a.rate_hz,
                           "Trajectory samples per second, 0 = events only "
                           "(overrides simulation.sample_rate)")
               ->check(Number("samples per second, a plain number such as 200"))
               ->type_name("HZ");

  a.model_opt = sub->add_option("--model", a.model_name, "Model family (overrides simulation.model)")
                    ->check(CLI::IsMember({"rigid", "thesis"}));
  a.integrator_opt =
      sub->add_option("--integrator", a.integrator_name,
                      "Integrator (overrides simulation.integrator)")
          ->check(CLI::IsMember({"cvode", "euler", "dopri5", "tsit5"}));
  a.dt = sub->add_option("--dt", a.dt_s, "Euler step in s (overrides simulation.dt)")
             ->check(Number("seconds, a plain number such as 0.001"))
             ->type_name("S");
  a.rtol_opt = sub->add_option("--rtol", a.rtol, "CVODE relative tolerance (overrides simulation.rtol)")
                   ->check(Number("a plain number such as 1e-8"))
                   ->type_name("X");
  a.atol_opt = sub->add_option("--atol", a.atol, "CVODE absolute tolerance (overrides simulation.atol)")
                   ->check(Number("a plain number such as 1e-10"))
                   ->type_name("X");
  a.duration = sub->add_option("--duration", a.duration_s,
                               "Simulated time in s (overrides simulation.duration)")
                   ->check(Number("seconds, a plain number such as 6"))
                   ->type_name("S");
  sub->add_flag("--full", a.full, "Print the full report: every event and peak");
  sub->add_flag("--no-mujoco", a.no_mujoco,
                "Skip MuJoCo's second opinion, which a rigid `climbed` otherwise gets (text and JSON mujoco_check)");

  AddUnitsOption(sub, a.units);

  return Command{sub, [args] { return RunSimulate(*args); }, kTrajectoryLimits};
}

}  // namespace stepsynth::cli
