// CLI11 validators for numeric options. A value that does not read as a
// number is a parse error that says what is expected ("--max-time: parse
// error: '2min' is not a number; expected seconds, a plain number such as
// 120"); one that reads but lies outside the range says so ("must be in
// [0.001, 1e+07]"). CLI11 runs validators on the text before converting it,
// so its own "not in range" / "could not convert" never shows for these options.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace stepsynth::cli {

/// A finite number, read whole (no unit, no trailing text); `expected` says what
/// it means, e.g. "seconds, a plain number such as 120".
CLI::Validator Number(const std::string& expected);
/// The same within [min, max].
CLI::Validator NumberIn(double min, double max, const std::string& expected);
/// A decimal integer within [min, max], read whole ("1.5", "1e3", "ten" are parse errors).
CLI::Validator IntegerIn(long long min, long long max, const std::string& expected);

}  // namespace stepsynth::cli
