// Designs made by a method for `stepsynth compare`: the thesis's hand
// procedure automated (problems/thesis_procedure.hpp) and stepsynth's
// synthesis (problems/synthesis.hpp), each run on a problem file, so that a
// designs file can set "the thesis's method" beside stepsynth's on the same
// robot and step.
#pragma once

#include <filesystem>
#include <string>

#include "core/scenario/scenario.hpp"

namespace stepsynth::problems {

struct MethodDesign {
  Scenario scenario;
  std::string source;     ///< "thesis procedure on FILE", "synthesis on FILE"
  int simulations = 0;    ///< spent by the method (verification included)
  bool met = false;       ///< climbs with every requirement of the problem met (verified)
};

/// method: "thesis_procedure" or "synthesis"; problem: a shortest-slider
/// problem file. Throws like LoadProblemToml.
MethodDesign DesignByMethod(const std::string& method, const std::filesystem::path& problem);

}  // namespace stepsynth::problems
