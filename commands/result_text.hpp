// The printed report of one run (`stepsynth simulate`, the Python module's
// Result.text) in a unit system (io/unit_system.hpp): lengths in mm or
// inches, angles in deg, every number with its unit.
//
// Result::BriefReport / FullReport (core/sim/result.hpp) are the report;
// this is the commands' one name for it.
#pragma once

#include <string>

#include "core/sim/result.hpp"
#include "io/units.hpp"

namespace stepsynth::commands {

/// Outcome, end time, every margin flagged OK / VIOLATED / unknown, the peaks,
/// the solver's counters and the warnings; `full` adds every event and peak.
std::string ResultText(const Result& result, UnitSystem units, bool full);

}  // namespace stepsynth::commands
