#include "commands/simulate_run.hpp"

#include <fmt/format.h>

#include "commands/mujoco_opinion.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"

namespace stepsynth::commands {

SimulateRun RunSimulate(const Scenario& scenario, bool ask_mujoco) {
  SimulateRun run;
  run.result = Simulate(scenario);
  if (run.result.Climbed() && ask_mujoco) {
    run.mujoco = problems::AskSecondOpinion({.required = true, .engine = MujocoSecondOpinion()}, scenario);
  }
  run.mujoco_skipped = run.result.Climbed() && !ask_mujoco;
  return run;
}

nlohmann::json SimulateRunToJson(const SimulateRun& run, const Scenario& scenario) {
  nlohmann::json j = ResultToJson(run.result, scenario);
  j["mujoco_check"] = problems::SecondOpinionToJson(run.mujoco);
  return j;
}

std::string SimulateRunText(const SimulateRun& run, const Scenario& scenario, const std::string& source, bool full,
                            UnitSystem units) {
  std::string out = fmt::format("scenario: {} ({}; model {}, integrator {}; printed in {} units)\n", scenario.name, source,
                                ToString(scenario.simulation.model), ToString(scenario.simulation.integrator),
                                units == UnitSystem::kImperial ? "imperial" : "SI");
  out += full ? run.result.FullReport(units) : run.result.BriefReport(units);
  if (run.mujoco) out += "second opinion " + problems::SecondOpinionLine(*run.mujoco, units) + "\n";
  else if (run.mujoco_skipped) out += "second opinion: MuJoCo not asked (--no-mujoco)\n";
  return out;
}

}  // namespace stepsynth::commands
