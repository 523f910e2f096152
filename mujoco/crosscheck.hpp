// stepsynth's rigid model and MuJoCo on the same scenario, side by side:
// outcome, the climb's event times, pitch peaks and margins.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "io/units.hpp"
#include "mujoco/mujoco_run.hpp"

namespace stepsynth::mujoco {

struct Crosscheck {
  Scenario scenario;
  Result rigid;                 ///< Simulate(scenario)
  ClimbEventTimes rigid_events; ///< RigidEventTimes(rigid)
  MujocoRun mujoco;
  MujocoRunOptions mujoco_options;  ///< what MuJoCo ran with (echoed in the JSON)
  bool SameOutcome() const { return rigid.outcome == mujoco.outcome; }
};

/// Runs both. A phased profile (profile.phases) reaches MuJoCo as the
/// rigid run's switch instants (ReplayedProfile, core/sim/phase_replay.hpp). Throws as ExportMjcf does for a scenario MuJoCo cannot take.
Crosscheck RunCrosscheck(const Scenario& scenario, const MujocoRunOptions& options = {});

/// The climb's stage times in a stepsynth result: the first time each wheel
/// leaves the ground (a liftoff event, or any event whose phases take it from
/// the ground into the air, such as the other wheel's landing impact) and
/// reaches the step top (a landing there, or rolling onto it from the corner).
/// The one place that reads Event::kind (front_liftoff, front_landing_top,
/// rear_liftoff, rear_landing_top).
ClimbEventTimes RigidEventTimes(const Result& result);

/// The two verdicts as a table of rows "quantity | stepsynth | MuJoCo", the
/// lengths in `units` (io/unit_system.hpp).
std::string CrosscheckTable(const Crosscheck& c, UnitSystem units);

/// {"kind": "crosscheck", "scenario_name", "same_outcome", "stepsynth_model",
/// "rigid": {...} (stepsynth's run, of simulation.model), "mujoco": {...}, "scenario"}; SI,
/// radians; an event that did not happen and a non-finite number are null.
nlohmann::json CrosscheckToJson(const Crosscheck& c);

}  // namespace stepsynth::mujoco
