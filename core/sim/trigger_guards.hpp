// The drive-phase trigger as a guard of the rigid model (profile.phases): the value
// whose increasing zero crossing is the trigger condition becoming true.
#pragma once

#include "core/scenario/drive_phases.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The sensed quantity minus its threshold, signed so that the condition
/// holds when the value is >= 0 (pitch_below: threshold - theta, ...).
/// `inactive` (a positive constant) if no continuous trigger is armed: no
/// trigger, an elapsed-time or contact trigger, or one that already fired.
double TriggerValue(const RigidModel& model, const DriveProgress& drive, Pivot pivot, const double* y,
                    double inactive);

/// Range-sensor reading: riser x minus the foremost point of the front wheel (m).
double RangeToRiser(const RigidModel& model, Pivot pivot, const double* y);
/// World x of the rear axle (m), what the encoders integrate.
double RearAxleX(const RigidModel& model, Pivot pivot, const double* y);

}  // namespace stepsynth
