// Designs made by a method for `stepsynth compare`: the thesis's hand
// procedure automated (problems/thesis_procedure.hpp) and stepsynth's
// synthesis (problems/synthesis.hpp), each run on a problem file, so that a
// designs file can set "the thesis's method" beside stepsynth's on the same
// robot and step.
#pragma once

#include <filesystem>
#include <string>

#include "core/scenario/scenario.hpp"
#include "problems/confirmation.hpp"

namespace stepsynth::problems {

struct MethodDesign {
  Scenario scenario;
  std::string source;     ///< "thesis procedure on FILE", "synthesis on FILE"
  int simulations = 0;    ///< spent by the method (verification included)
  bool met = false;       ///< climbs with every requirement of the problem met (verified; confirmed by MuJoCo when the problem requires it)
  std::optional<SecondOpinion> mujoco;  ///< MuJoCo's run of the design when it was asked
};

/// method: "thesis_procedure" or "synthesis"; problem: a shortest-slider
/// problem file, whose solver.confirm_with_mujoco says whether `met` needs
/// `engine` to confirm the design too. Throws like LoadProblemToml.
MethodDesign DesignByMethod(const std::string& method, const std::filesystem::path& problem,
                            const SecondOpinionEngine& engine = {});

}  // namespace stepsynth::problems
