// `stepsynth export-profile SCENARIO.toml -o FILE.csv [--format c-header]`:
// the drive command a motor controller can play (commands/drive_export.hpp),
// from one simulated run; for a triggered profile also the phases, their
// triggers and this run's switch times as JSON beside it. Written under the
// output rules of every command (cli/output_plan.hpp).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/number_option.hpp"
#include "cli/output_plan.hpp"
#include "cli/scenario_input.hpp"
#include "commands/drive_export.hpp"

namespace stepsynth::cli {

namespace {

struct ExportProfileArgs {
  std::string scenario_path, output_path, format = "csv", name = "stepsynth_drive", phases_path;
  double rate_hz = 1000.0;
  bool use_double = false;
  CLI::Option* phases = nullptr;
};

/// FILE.csv -> FILE.phases.json, beside it.
std::string PhasesPathBeside(const std::string& output) {
  std::filesystem::path p(output);
  p.replace_extension();
  return p.string() + ".phases.json";
}

int RunExportProfile(const ExportProfileArgs& a) {
  const Scenario scenario = LoadScenarioInput(a.scenario_path);
  const bool triggered = !scenario.drive_phases.empty();
  std::vector<NamedPath> outputs = {{"-o/--output", a.output_path}};
  if (a.phases->count() && !triggered) {
    throw InputError(fmt::format("--phases: {} has a clock-timed profile (no profile.phases): there are no triggers to write",
                                 a.scenario_path));
  }
  if (triggered) {
    if (!a.phases->count() && (a.output_path == "-" || a.output_path == "/dev/stdout"))
      throw InputError("-o -: the profile is triggered; give --phases FILE.json for its phases and triggers");
    outputs.push_back({"--phases", a.phases->count() ? a.phases_path : PhasesPathBeside(a.output_path)});
  }
  OutputPlan plan({{"the scenario file", a.scenario_path}}, outputs);

  const commands::DriveCommand command = [&] {
    try {
      return commands::ExportDriveCommand(scenario, a.rate_hz);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: {}", a.scenario_path, e.what()));
    }
  }();
  const std::string text = a.format == "c-header" ? commands::DriveCommandCHeader(command, a.name, a.use_double)
                                                  : commands::DriveCommandCsv(command);
  plan.Set("-o/--output", text, fmt::format(" ({} rows to t = {:.3f} s; the run ended {})", command.rows.size(),
                                            command.end_time_s, command.outcome));
  if (triggered) plan.Set("--phases", command.phases.dump(2) + "\n");
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddExportProfileCommand(CLI::App& parent) {
  auto args = std::make_shared<ExportProfileArgs>();
  ExportProfileArgs& a = *args;
  CLI::App* sub = parent.add_subcommand(
      "export-profile",
      "Write the drive command of a scenario for a motor controller: time, acceleration, speed, wheel speed and "
      "torque per driven axle, from a simulated run (ideal drive).");
  sub->add_option("scenario", a.scenario_path, "Scenario file (TOML)")->required();
  sub->add_option("-o,--output", a.output_path, "File to write (CSV, or a C header with --format c-header)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--format", a.format, "csv (default) or c-header (C99 arrays for firmware)")
      ->check(CLI::IsMember({"csv", "c-header"}));
  sub->add_option("--rate", a.rate_hz, "Rows per second besides the profile's knots (default 1000)")
      ->check(NumberIn(1e-3, 1e6, "rows per second, a plain number such as 1000"))
      ->type_name("HZ");
  sub->add_option("--name", a.name, "c-header: the C identifier prefixing the arrays (default stepsynth_drive)");
  sub->add_flag("--double", a.use_double, "c-header: double arrays instead of float");
  a.phases = sub->add_option("--phases", a.phases_path,
                             "Triggered profile: where to write its phases and triggers as JSON "
                             "(default: FILE.phases.json beside -o)")
                 ->type_name("FILE.json");
  return {sub, [args] { return RunExportProfile(*args); }, kTrajectoryLimits};
}

}  // namespace stepsynth::cli
