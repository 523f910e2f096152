// "Did you mean": the known name nearest to a misspelt one, for the messages
// of unknown keys and tables in every input file (io/toml_reader.hpp Section,
// the scenario's top level) and of unknown names on the command line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace stepsynth {

/// Edit distance with adjacent transpositions (optimal string alignment):
/// insertions, deletions, substitutions and swaps of neighbours cost 1.
std::size_t EditDistance(std::string_view a, std::string_view b);

/// The candidate `word` most likely means, or "" when none is close. Names are
/// compared case-blind, with '-' as '_' and British "tyre" as "tire" (so
/// `tyre_friction` means `tire_friction`, at distance 0); otherwise a candidate
/// within max(1, min(3, length / 3)) edits, the nearest, ties going to the
/// first in `candidates`.
std::string Nearest(std::string_view word, const std::vector<std::string_view>& candidates);

/// " (did you mean `X`?)" for Nearest's X (shown as `prefix` + X), or "".
std::string DidYouMean(std::string_view word, const std::vector<std::string_view>& candidates,
                       std::string_view prefix = "");

}  // namespace stepsynth
