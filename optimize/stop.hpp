// The process-wide stop request: RequestStop() (solver.hpp), or SIGINT /
// SIGTERM once InstallInterruptHandler() ran. Long commands (optimise,
// compare, robustness) poll StopRequested() between evaluations, finish with
// what they have (the best point, an incomplete shard marked as such) and
// exit with InterruptedExitStatus() (cli/command.hpp, README "Exit codes").
#pragma once

namespace stepsynth::optimize {

/// True once RequestStop() was called (or SIGINT / SIGTERM arrived) and until ResetStop().
bool StopRequested() noexcept;

/// The signal that requested the stop (SIGINT or SIGTERM), or 0 when none did
/// (no stop, or RequestStop()).
int StopSignal() noexcept;

/// The exit status of a run that a signal stopped: 128 + the signal number
/// (130 after SIGINT, 143 after SIGTERM), as a shell reports a process killed
/// by it; 0 when no signal stopped the run.
int InterruptedExitStatus() noexcept;

}  // namespace stepsynth::optimize
