// The error of bad user input, shared by the command line (exit 2) and the
// Python module (stepsynth.InputError, a ValueError).
#pragma once

#include <stdexcept>

namespace stepsynth::commands {

/// Bad input from the user (unreadable file, out-of-range option or
/// override). The message is the one line the CLI prints after
/// "stepsynth: error: ". std::invalid_argument from the readers is bad input too.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stepsynth::commands
