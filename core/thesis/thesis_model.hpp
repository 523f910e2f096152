// The `thesis` model family: the equations of the thesis (2.5, 2.7, 2.9, 2.11,
// 2.12, 2.13) as its Appendix B program evaluates them, oddities included, so
// that the thesis's figures can be reproduced and set beside the rigid model.
// With the Euler integrator it follows the program's update order step for
// step; with CVODE it integrates the continuous-time limit of the same
// equations. See docs/thesis-reproduction.md for every interpretation made.
#pragma once

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// Runs the scenario with the thesis model (scenario.simulation.model is not
/// consulted). Never throws for a valid scenario.
Result SimulateThesis(const Scenario& scenario);

}  // namespace stepsynth
