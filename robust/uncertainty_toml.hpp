// The [uncertainty] table of a scenario (or problem) file.
//
//   [uncertainty]
//   samples = 2000                 # default --samples (1000)
//   seed = 1                       # default --seed (1)
//   knot_group = "5 ms"            # knots closer than this form one switch (5 ms)
//   "step.gap" = { uniform = ["-10 mm", "10 mm"] }               # offset from the nominal
//   "robot.tire_friction" = { uniform = [0.7, 1.0], mode = "absolute" }
//   "profile.knot_time" = { normal = ["0 ms", "5 ms"], truncate = ["-10 ms", "10 ms"] }
//   "profile.knot_level" = { uniform = [-0.05, 0.05], mode = "fraction" }
//   "simulation.impact" = { values = ["complementarity", "simple"] }
//
// Each input key is one of KeyOf(Target) (quoted, or as nested tables:
// [uncertainty.step] gap = {...}); its value is a table with exactly one of
//   uniform = [lower, upper]          (lower <= upper)
//   normal = [mean, sd]               (sd > 0), optional truncate = [lower, upper]
//   values = [v1, v2, ...]            (equally likely; impact laws by name)
// and optionally mode = "offset" (default: nominal + draw), "absolute" (the
// draw is the value) or "fraction" (nominal * (1 + draw); plain numbers).
// Numbers take units as in scenario files (io/units.hpp) with the target's
// dimension. A table that declares no input uses DefaultUncertainty()'s.
// The inputs come out in the order of enum Target, whatever the file's order.
// Errors: "<source>:<line>:<column>: uncertainty.<key>...: why".
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// The file's [uncertainty] table, or nullopt when it has none. Throws
/// std::invalid_argument (bad content, message with file:line:column and the
/// key) or std::runtime_error (unreadable file, not TOML).
std::optional<UncertaintyModel> LoadUncertaintyToml(const std::filesystem::path& path);
/// Same, from text; `source` names it in messages.
std::optional<UncertaintyModel> ParseUncertaintyToml(std::string_view text,
                                                     std::string_view source = "<string>");

}  // namespace stepsynth::robust
