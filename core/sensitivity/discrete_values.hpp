// The continuous values held in the run's discrete state (SimState): times
// and speeds that a reset sets from the state at an event and the dynamics
// then read (a drive phase's start time and encoder origin, its pending
// switch time, the rims' reference speeds of robot.traction = "slip" and of a
// driven wheel on the step). They are constant between events and depend on
// the parameters through the event times, so the replay carries their
// sensitivities beside the state vector's and perturbs them with it.
#pragma once

#include <array>

#include "core/sim/sim_state.hpp"

namespace stepsynth {

inline constexpr int kDiscreteValueCount = 7;
using DiscreteValues = std::array<double, kDiscreteValueCount>;

/// drive.start_t (s), drive.start_x (m), drive.switch_at (s; 0 when none is
/// pending), step_rim (s, m/s), slip_rim (s, m/s).
DiscreteValues DiscreteValuesOf(const SimState& state);
/// Writes them back; a switch time only where one is pending.
void SetDiscreteValues(SimState& state, const DiscreteValues& values);

}  // namespace stepsynth
