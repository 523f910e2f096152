// Design parameters of a phased drive profile (profile.phases, issue 12):
// a trigger's threshold, its delay-to-act and a phase's level, named by the
// phase, e.g. "phases.approach.range_below", "phases.brake.delay",
// "phases.accelerate.accel". The key's last part names the quantity, so its
// dimension is known without the base scenario; the phase is resolved
// against the base scenario by DesignSpace.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"

namespace stepsynth::problems {

struct ParameterInfo;

/// Which member of a phase a parameter moves.
enum class PhaseMember {
  kNone,       ///< not a phase parameter
  kThreshold,  ///< until.<kind>: the trigger's threshold (SI unit of the kind)
  kDelay,      ///< until.delay: the sensing + acting delay, s
  kLevel,      ///< the level the phase holds: its last knot's acceleration (signed, m/s^2)
};

/// "phases.<name>.<suffix>" split; nullopt if `key` is not of that form.
struct PhaseKey {
  std::string phase;   ///< the phase name
  std::string suffix;  ///< "accel", "delay" or a trigger kind ("pitch_above", ...)
};
std::optional<PhaseKey> SplitPhaseKey(const std::string& key);

/// The ParameterInfo of a phase key's suffix (static), or null.
const ParameterInfo* FindPhaseParameter(const std::string& key);

/// The allowed forms, for error messages.
const char* PhaseParameterForms();

/// Index of phase `name` in `phases`, checked against the parameter: the
/// phase exists, a threshold's kind is the phase's trigger kind (a contact
/// trigger has none), a delay needs a trigger. Throws std::invalid_argument
/// naming the key otherwise.
int ResolvePhase(const std::vector<DrivePhase>& phases, const std::string& key, PhaseMember member);

/// The parameter's value in `phases[index]`.
double PhaseValue(const DrivePhase& phase, PhaseMember member);
/// Writes `value` into `phases[index]`. A level moves the phase's last knot
/// and, when the next phase opens with a ramp (two or more knots), that
/// ramp's first knot, so that the 1 ms ramps between levels stay continuous.
void SetPhaseValue(std::vector<DrivePhase>& phases, int index, PhaseMember member, double value);

/// Peak |a| over every phase's knots (m/s^2).
double PhasesPeakAbs(const std::vector<DrivePhase>& phases);
/// Peak |a| a scenario commands: its knots or its phases (m/s^2).
double PeakDriveAccel(const Scenario& scenario);
/// Integral of a^2 dt over the phases (m^2/s^3), each phase lasting its
/// `elapsed` threshold plus its delay, else its time-out (an upper bound),
/// else up to its last knot if that commands a = 0 (a closing ramp).
/// Throws std::invalid_argument for a phase with a non-zero level and no
/// known duration (a sensed trigger and no time-out; the open last phase).
double PhasesIntegralOfSquare(const std::vector<DrivePhase>& phases);

}  // namespace stepsynth::problems
