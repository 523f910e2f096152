// Simulate: the pure function from an immutable Scenario to a Result.
#pragma once

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// Runs the scenario's model with its integrator from t = 0 to the first
/// terminal outcome or simulation.duration_s. Never throws for a valid
/// scenario: a solver failure is reported as Outcome::kSolverFailure with the
/// solver's message. Throws std::invalid_argument for an invalid scenario.
Result Simulate(const Scenario& scenario);

}  // namespace stepsynth
