// `stepsynth export-mjcf SCENARIO.toml -o model.xml`: the scenario as an MJCF
// model for MuJoCo (mujoco/mjcf_export.hpp), written atomically.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/output_plan.hpp"
#include "cli/scenario_input.hpp"
#include "io/atomic_file.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "mujoco/mjcf_export.hpp"

namespace stepsynth::cli {

namespace {

struct ExportArgs {
  std::string scenario_path;
  std::string output_path;
};

int RunExport(const ExportArgs& a) {
  OutputPlan plan({{"the scenario file", a.scenario_path}}, {{"-o/--output", a.output_path}});
  Scenario scenario = LoadScenarioInput(a.scenario_path);
  const mujoco::MjcfExport exported = mujoco::ExportMjcf(scenario);
  plan.Set("-o/--output", exported.xml,
           fmt::format(" (tyres K = {} N/m, B = {:.1f} / {:.1f} N s/m rear / front; drive kv = {:.4g} N m s/rad)",
                       exported.rear.stiffness_npm, exported.rear.damping_nspm, exported.front.damping_nspm,
                       exported.drive_gain));
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddExportMjcfCommand(CLI::App& parent) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = parent.add_subcommand(
      "export-mjcf",
      "Write a scenario's design, step and drive as an MJCF model for MuJoCo "
      "(docs/physics-crosscheck.md).");
  sub->add_option("scenario", args->scenario_path, "Scenario file (TOML)")->required();
  sub->add_option("-o,--output", args->output_path, "MJCF file to write")->required()->type_name("FILE.xml");
  return {sub, [args] { return RunExport(*args); }, "the scenario (MuJoCo's model of it)"};
}

}  // namespace stepsynth::cli
