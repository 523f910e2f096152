#include "core/model/tyre_slip.hpp"

#include <cmath>

namespace stepsynth {

bool TyreSlipApplies(const RigidModel& model, const Phase& phase) {
  if (!model.tyre_slip || phase.skid != Skid::kNone || phase.StepContactWheel() >= 0) return false;
  return (phase.RearTouches() && model.rear_driven) || (phase.FrontTouches() && model.front_driven);
}

double DrivenAxleSpeed(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  const BothWheels w = ComputeWheels(model, pivot, y);
  if (phase.RearTouches() && model.rear_driven) return w.rear.vx;
  if (phase.FrontTouches() && model.front_driven) return w.front.vx;
  return model.rear_driven ? w.rear.vx : w.front.vx;
}

double TractionReserve(const RigidModel& model, const Phase& phase, const Dynamics& rolling) {
  double driven_load = 0.0;
  if (phase.RearTouches() && model.rear_driven) driven_load += rolling.rear_load;
  if (phase.FrontTouches() && model.front_driven) driven_load += rolling.front_load;
  return model.tire_friction * driven_load - std::abs(rolling.traction);
}

Slip SlipFor(const Dynamics& rolling) { return rolling.traction > 0.0 ? Slip::kBackward : Slip::kForward; }

Slip SlipOfVelocity(double slip_velocity_mps, double tolerance_mps) {
  if (slip_velocity_mps > tolerance_mps) return Slip::kForward;
  if (slip_velocity_mps < -tolerance_mps) return Slip::kBackward;
  return Slip::kNone;
}

}  // namespace stepsynth
