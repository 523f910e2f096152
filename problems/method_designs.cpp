#include "problems/method_designs.hpp"

#include <stdexcept>

#include "problems/questions.hpp"
#include "problems/thesis_procedure.hpp"

namespace stepsynth::problems {

MethodDesign DesignByMethod(const std::string& method, const std::filesystem::path& problem,
                            const SecondOpinionEngine& engine) {
  ProblemSpec spec = LoadProblemToml(problem, Question::kShortestSlider);
  spec.solver.progress = false;
  spec.confirm.engine = engine;
  MethodDesign d;
  if (method == "thesis_procedure") {
    const ThesisProcedureResult r = RunThesisProcedure(spec);
    d.scenario = r.design;
    d.simulations = r.simulations + (r.met ? 1 : 0);  // the verification of the last design
    d.met = r.met;
    if (r.met && spec.confirm.required) {
      // The procedure verifies in the rigid model; the problem asks MuJoCo too.
      d.met = spec.confirm.engine && (d.mujoco = AskSecondOpinion(spec.confirm, d.scenario))->confirmed();
    }
    d.source = "thesis procedure on " + problem.filename().string();
  } else if (method == "synthesis") {
    spec.strategy = Strategy::kSynthesis;
    const Answer a = SolveProblem(spec);
    d.scenario = a.best;
    d.simulations = a.summary.evaluations + a.synthesis.verifications + 2;  // + the answer's run and its verification
    d.met = a.verified;
    d.mujoco = a.mujoco;
    d.source = "synthesis on " + problem.filename().string();
  } else {
    throw std::invalid_argument("method \"" + method + "\": allowed: thesis_procedure, synthesis");
  }
  return d;
}

}  // namespace stepsynth::problems
