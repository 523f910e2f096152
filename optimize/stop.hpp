// The process-wide stop request behind RequestStop() / SIGINT (solver.hpp).
#pragma once

namespace stepsynth::optimize {

/// True once RequestStop() was called (or SIGINT arrived) and until ResetStop().
bool StopRequested() noexcept;

}  // namespace stepsynth::optimize
