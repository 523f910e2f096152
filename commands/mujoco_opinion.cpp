#include "commands/mujoco_opinion.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "mujoco/crosscheck.hpp"
#include "mujoco/mujoco_run.hpp"

namespace stepsynth::commands {

problems::SecondOpinion MujocoOpinion(const Scenario& scenario) {
  const mujoco::MujocoRun run =
      scenario.drive_phases.empty() ? mujoco::RunMujoco(scenario) : mujoco::RunCrosscheck(scenario).mujoco;
  problems::SecondOpinion o;
  o.engine = fmt::format("MuJoCo {}", mj_versionString());
  o.outcome = run.outcome;
  o.margins = run.margins;
  o.message = run.message;
  o.wall_time_s = run.wall_time_s;
  return o;
}

problems::SecondOpinionEngine MujocoSecondOpinion() { return [](const Scenario& s) { return MujocoOpinion(s); }; }

}  // namespace stepsynth::commands
