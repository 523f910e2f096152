#include "core/sim/trigger_guards.hpp"

#include "core/sim/sim_state.hpp"

namespace stepsynth {

double RangeToRiser(const RigidModel& model, Pivot pivot, const double* y) {
  return model.step.riser_x_m - (ComputeWheels(model, pivot, y).front.x + model.wheel_radius);
}

double RearAxleX(const RigidModel& model, Pivot pivot, const double* y) {
  return ComputeWheels(model, pivot, y).rear.x;
}

double TriggerValue(const RigidModel& model, const DriveProgress& drive, Pivot pivot, const double* y,
                    double inactive) {
  if (!drive.Active() || !drive.armed || !drive.Current().until) return inactive;
  const Trigger& tr = *drive.Current().until;
  switch (tr.kind) {
    case TriggerKind::kPitchAbove: return y[kItheta] - tr.threshold;
    case TriggerKind::kPitchBelow: return tr.threshold - y[kItheta];
    case TriggerKind::kPitchRateAbove: return y[kIthetaDot] - tr.threshold;
    case TriggerKind::kPitchRateBelow: return tr.threshold - y[kIthetaDot];
    case TriggerKind::kRangeBelow: return tr.threshold - RangeToRiser(model, pivot, y);
    case TriggerKind::kEncoderDistance: return RearAxleX(model, pivot, y) - drive.start_x - tr.threshold;
    default: return inactive;  // elapsed: a stop time; contact kinds: from the events
  }
}

}  // namespace stepsynth
