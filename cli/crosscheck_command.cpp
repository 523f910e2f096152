// `stepsynth crosscheck SCENARIO.toml [--json F] [--mjcf F]`: the scenario in
// stepsynth's rigid model and in MuJoCo, verdicts side by side
// (mujoco/crosscheck.hpp). Exits 0 whatever the verdicts.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/command.hpp"
#include "cli/number_option.hpp"
#include "cli/output_plan.hpp"
#include "cli/scenario_input.hpp"
#include "cli/units_option.hpp"
#include "commands/output_units.hpp"
#include "io/atomic_file.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "mujoco/crosscheck.hpp"
#include "mujoco/mjcf_option_set.hpp"

namespace stepsynth::cli {

namespace {

struct CrosscheckArgs {
  std::string scenario_path;
  std::string json_path;
  std::string mjcf_path;
  double duration_s = 0.0;
  std::vector<std::string> mujoco_options;  ///< NAME=VALUE, in order
  bool contact_log = false;                 ///< --contact-log
  CLI::Option* json = nullptr;
  CLI::Option* mjcf = nullptr;
  CLI::Option* duration = nullptr;
  UnitsFlag units;
};

int RunCrosscheckCommand(const CrosscheckArgs& a) {
  std::vector<NamedPath> outputs;
  AddIfGiven(outputs, a.json, "--json", a.json_path);
  AddIfGiven(outputs, a.mjcf, "--mjcf", a.mjcf_path);
  OutputPlan plan({{"the scenario file", a.scenario_path}}, outputs);
  Scenario scenario = LoadScenarioInput(a.scenario_path);
  if (a.duration->count() > 0) {
    scenario.simulation.duration_s = a.duration_s;
    try {
      Validate(scenario);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("invalid command-line override: {}", e.what()));
    }
  }
  mujoco::MujocoRunOptions options;
  options.contact_log = a.contact_log;
  for (const std::string& assignment : a.mujoco_options) {
    try {
      mujoco::SetMjcfOption(options.mjcf, assignment);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("--mujoco-option: {}", e.what()));
    }
  }
  const mujoco::Crosscheck c = mujoco::RunCrosscheck(scenario, options);
  if (plan.Has("--json")) plan.Set("--json", mujoco::CrosscheckToJson(c).dump(2) + "\n");
  if (plan.Has("--mjcf")) plan.Set("--mjcf", mujoco::ExportMjcf(scenario, options.mjcf).xml);

  std::ostream& out = plan.messages();
  out << fmt::format("scenario: {} ({})\n", scenario.name, a.scenario_path) << mujoco::CrosscheckTable(c, commands::OutputUnits(a.units.Given(), {a.scenario_path}));
  out.flush();
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddCrosscheckCommand(CLI::App& parent) {
  auto args = std::make_shared<CrosscheckArgs>();
  CrosscheckArgs& a = *args;
  CLI::App* sub = parent.add_subcommand(
      "crosscheck",
      "Run a scenario in stepsynth's rigid model and in MuJoCo and print both verdicts side by side. "
      "Exits 0 whatever the verdicts, 2 on bad input.");
  sub->add_option("scenario", a.scenario_path, "Scenario file (TOML)")->required();
  a.json = sub->add_option("--json", a.json_path, "Write both verdicts (and MuJoCo's trajectory) as JSON to FILE")
               ->type_name("FILE");
  a.mjcf = sub->add_option("--mjcf", a.mjcf_path, "Also write the MJCF model that was run to FILE")
               ->type_name("FILE.xml");
  a.duration = sub->add_option("--duration", a.duration_s, "Simulated time, s (overrides simulation.duration)")
                   ->check(Number("seconds, a plain number such as 6"))
                   ->type_name("S");
  sub->add_option("--mujoco-option", a.mujoco_options,
                  "Set one of the MuJoCo model's numerical features, NAME=VALUE in SI (repeatable; for experiments "
                  "that switch them one at a time): " + fmt::format("{}", fmt::join(mujoco::MjcfOptionNames(), ", ")))
      ->type_name("NAME=VALUE");
  sub->add_flag("--contact-log", a.contact_log,
               "A diagnostic: with --json, also write MuJoCo's step-box contacts at every step they act "
               "(mujoco.contact_log: forces on each tyre, the base's velocities)");
  AddUnitsOption(sub, a.units);
  return {sub, [args] { return RunCrosscheckCommand(*args); }, kTrajectoryLimits};
}

}  // namespace stepsynth::cli
