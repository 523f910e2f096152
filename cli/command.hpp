// The pieces every stepsynth subcommand shares: exit codes, the input-error
// type and the registration signature. To add a subcommand `foo`: write
// cli/foo_command.cpp defining AddFooCommand, declare it here, list the file
// in CMakeLists.txt (target stepsynth) and call it in cli/main.cpp.
#pragma once

#include <functional>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "commands/input_error.hpp"

namespace stepsynth::cli {

inline constexpr int kExitOk = 0;        ///< the command ran (whatever the outcome of the run)
inline constexpr int kExitFailure = 1;   ///< it could not finish, e.g. an output not writable
inline constexpr int kExitBadInput = 2;  ///< bad command line or scenario; nothing was written
/// A long command (optimise, compare, robustness) stopped by SIGINT or SIGTERM
/// exits 128 + the signal (130, 143) after writing what it has: the best point
/// so far, an incomplete summary or shard marked as such
/// (optimize::InterruptedExitStatus(); main() applies it to every command).
inline constexpr int kExitInterruptedBase = 128;

/// Bad input from the user (unreadable scenario, out-of-range override;
/// commands/input_error.hpp, shared with the library's commands and the
/// Python module). main() prints "stepsynth: error: <what>" and exits with
/// kExitBadInput, as for std::invalid_argument.
using InputError = commands::InputError;

/// A registered subcommand: its CLI11 app, and what to run when it was chosen.
/// `run` is called after parsing and returns the exit code; it may throw.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
  /// What sizes the command's memory, for the message when it runs out
  /// (std::bad_alloc): the limits to lower.
  const char* memory_limits = "";
};

/// The memory limits of a command that runs one scenario.
inline constexpr const char* kTrajectoryLimits =
    "simulation.sample_rate x simulation.duration (trajectory samples, at most simulation.max_samples)";

/// `stepsynth simulate SCENARIO.toml [...]` (cli/simulate_command.cpp).
Command AddSimulateCommand(CLI::App& parent);
/// `stepsynth optimise shortest-slider|min-accel PROBLEM.toml` (cli/optimise_command.cpp).
Command AddOptimiseCommand(CLI::App& parent);
/// `stepsynth compare DESIGNS.toml` (cli/optimise_command.cpp).
Command AddCompareCommand(CLI::App& parent);
/// `stepsynth report PAYLOAD.json -o FILE.html` (cli/report_command.cpp).
Command AddReportCommand(CLI::App& parent);
/// `stepsynth plot RESULT.json --svg DIR` (cli/plot_command.cpp).
Command AddPlotCommand(CLI::App& parent);
/// `stepsynth robustness SCENARIO.toml` (cli/robustness_command.cpp).
Command AddRobustnessCommand(CLI::App& parent);
/// `stepsynth merge SHARDS... --json F` (cli/merge_command.cpp).
Command AddMergeCommand(CLI::App& parent);
/// `stepsynth export-mjcf SCENARIO.toml -o model.xml` (cli/export_mjcf_command.cpp).
Command AddExportMjcfCommand(CLI::App& parent);
/// `stepsynth export-profile SCENARIO.toml -o FILE` (cli/export_profile_command.cpp).
Command AddExportProfileCommand(CLI::App& parent);
/// `stepsynth draw SCENARIO.toml -o FILE.svg` (cli/draw_command.cpp).
Command AddDrawCommand(CLI::App& parent);
/// `stepsynth crosscheck SCENARIO.toml` (cli/crosscheck_command.cpp).
Command AddCrosscheckCommand(CLI::App& parent);
/// `stepsynth sensitivities SCENARIO.toml` (cli/sensitivities_command.cpp).
Command AddSensitivitiesCommand(CLI::App& parent);

}  // namespace stepsynth::cli
