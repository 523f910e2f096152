// MuJoCo as the second-opinion engine of the design questions and of
// `simulate` (problems/confirmation.hpp). The glue lives in commands/, the
// one library that links both problems/ and mujoco/ (docs/architecture.md;
// the CLI and the Python module use it): problems/ takes the engine as a
// function object and never includes MuJoCo.
#pragma once

#include "problems/confirmation.hpp"

namespace stepsynth::commands {

/// Runs a scenario in MuJoCo (mujoco::RunMujoco; a phased profile through
/// mujoco::RunCrosscheck, which replays the rigid run's switch instants) and
/// reads its outcome and margins. Throws as mujoco::ExportMjcf does for a
/// scenario MuJoCo cannot take (problems::AskSecondOpinion reports that).
problems::SecondOpinion MujocoOpinion(const Scenario& scenario);

/// MujocoOpinion as a problems::SecondOpinionEngine.
problems::SecondOpinionEngine MujocoSecondOpinion();

}  // namespace stepsynth::commands
