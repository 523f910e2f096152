// The one place that turns the scenario's simulation options into an
// Integrator (integrator.hpp): CVODE, Euler, or the Runge-Kutta 5(4)
// integrator with Dormand-Prince's or Tsitouras's pair.
#pragma once

#include <memory>

#include "core/scenario/scenario.hpp"
#include "core/sim/integrator.hpp"

namespace stepsynth {

/// The integrator `options.integrator` names, for `system` with `state_size`
/// states and `guard_count` guards, with the options' method (CVODE), rtol,
/// atol and max_step (CVODE and the Runge-Kutta pairs) or dt (Euler).
/// `system` must outlive it.
std::unique_ptr<Integrator> MakeIntegrator(const SimulationOptions& options, int state_size, int guard_count,
                                           OdeSystem* system);

}  // namespace stepsynth
