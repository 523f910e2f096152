// The work of `stepsynth simulate` after the scenario is read: the run, and
// MuJoCo's second opinion when the rigid model says climbed (problems/
// confirmation.hpp), with the JSON `--json` writes and the text it prints.
// cli/simulate_command.cpp and the Python module (python/) both call these.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/result.hpp"
#include "problems/confirmation.hpp"

namespace stepsynth::commands {

struct SimulateRun {
  Result result;
  std::optional<problems::SecondOpinion> mujoco;  ///< set when asked and the rigid run climbed
  bool mujoco_skipped = false;                    ///< climbed, but not asked (--no-mujoco)
};

/// Simulates a validated scenario; asks MuJoCo on a climb when `ask_mujoco`.
SimulateRun RunSimulate(const Scenario& scenario, bool ask_mujoco);

/// ResultToJson plus "mujoco_check" (null when not asked): `simulate --json`.
nlohmann::json SimulateRunToJson(const SimulateRun& run, const Scenario& scenario);

/// The report `simulate` prints in `units` (commands/output_units.hpp):
/// scenario line, the run's report (Result::BriefReport, core/sim/result.hpp; `full`: every
/// event and peak), the second-opinion line.
std::string SimulateRunText(const SimulateRun& run, const Scenario& scenario, const std::string& source, bool full,
                            UnitSystem units);

}  // namespace stepsynth::commands
