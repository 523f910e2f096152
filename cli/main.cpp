// stepsynth's command line: parses, dispatches to one subcommand, and turns
// exceptions into the exit codes of cli/command.hpp with a one-line message.
#include <exception>
#include <new>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "core/version.hpp"
#include "optimize/stop.hpp"

namespace {

/// The message on one line: line breaks become "; ", trailing blanks go.
std::string OneLine(std::string_view text) {
  std::string out;
  for (char ch : text) {
    if (ch == '\n' || ch == '\r') {
      if (!out.empty() && !out.ends_with("; ")) out += "; ";
    } else {
      out += ch;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  // A last bound on what is echoed (the readers quote input with ShownText).
  constexpr std::size_t kMaxMessage = 4000;
  if (out.size() > kMaxMessage) out = out.substr(0, kMaxMessage) + fmt::format("... ({} characters)", out.size());
  return out;
}

int Fail(int code, std::string_view message) {
  std::cerr << "stepsynth: error: " << OneLine(message) << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stepsynth::cli;

  CLI::App app{
      "stepsynth: finds, verifies and explains passive spring-loaded sliders that make a "
      "wheeled robot hop up a step.",
      "stepsynth"};
  app.set_version_flag("--version", std::string("stepsynth ") + stepsynth::kVersion,
                       "Print the version and exit");
  app.require_subcommand(1);

  const std::vector<Command> commands = {
      AddSimulateCommand(app),
      AddOptimiseCommand(app),
      AddCompareCommand(app),
      AddReportCommand(app),
      AddPlotCommand(app),
      AddRobustnessCommand(app),
      AddMergeCommand(app),
      AddExportMjcfCommand(app),
      AddExportProfileCommand(app),
      AddDrawCommand(app),
      AddCrosscheckCommand(app),
      AddSensitivitiesCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0: let CLI11 print them.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    return Fail(kExitBadInput, std::string(e.what()) + " (run 'stepsynth --help')");
  }

  const Command* chosen = nullptr;
  try {
    for (const Command& command : commands) {
      if (!command.app->parsed()) continue;
      chosen = &command;
      const int code = command.run();
      // Stopped by SIGINT / SIGTERM: the outputs hold the partial result.
      if (const int interrupted = stepsynth::optimize::InterruptedExitStatus(); interrupted != 0 && code == kExitOk) {
        std::cerr << "stepsynth: stopped by signal " << stepsynth::optimize::StopSignal()
                  << "; the outputs hold the result so far (exit " << interrupted << ")\n";
        return interrupted;
      }
      return code;
    }
    return Fail(kExitBadInput, "no subcommand given (run 'stepsynth --help')");
  } catch (const InputError& e) {
    return Fail(kExitBadInput, e.what());
  } catch (const std::invalid_argument& e) {
    return Fail(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    // Never "std::bad_alloc": what ran out, and the limits that size the run.
    const std::string name = chosen ? chosen->app->get_name() : std::string("stepsynth");
    return Fail(kExitFailure, std::string("out of memory in 'stepsynth ") + name +
                                  "': the run needs more memory than the process may use; lower " +
                                  (chosen && *chosen->memory_limits ? chosen->memory_limits : "the size of the run") +
                                  ", or raise the memory limit (ulimit -v, the scheduler's memory request)");
  } catch (const std::exception& e) {
    return Fail(kExitFailure, e.what());
  }
}
