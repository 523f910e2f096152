#include "core/model/tyre_slip.hpp"

#include <cmath>

namespace stepsynth {
namespace {
Surface SurfaceOfWheel(const Phase& p, int wheel) { return wheel == 0 ? p.rear : p.front; }
bool Flat(Surface s) { return s == Surface::kGround || s == Surface::kTop; }
}  // namespace

int FlatDrivenWheel(const RigidModel& model, const Phase& phase) {
  for (int w = 0; w < 2; ++w)
    if (Flat(SurfaceOfWheel(phase, w)) && model.Driven(w == 0)) return w;
  return -1;
}

bool TyreSlipApplies(const RigidModel& model, const Phase& phase) {
  if (!model.tyre_slip || phase.skid != Skid::kNone || phase.FootWheel() >= 0) return false;
  // With a wheel on the step's corner or face, the driven wheel on the ground
  // or the top slips (the step wheel has its own slide, corner_phase.hpp).
  if (phase.StepContactWheel() >= 0) return FlatDrivenWheel(model, phase) >= 0;
  return (phase.RearTouches() && model.rear_driven) || (phase.FrontTouches() && model.front_driven);
}

double DrivenAxleSpeed(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  const BothWheels w = ComputeWheels(model, pivot, y);
  if (phase.StepContactWheel() >= 0) {
    const int fw = FlatDrivenWheel(model, phase);
    if (fw >= 0) return fw == 0 ? w.rear.vx : w.front.vx;
  }
  if (phase.RearTouches() && model.rear_driven) return w.rear.vx;
  if (phase.FrontTouches() && model.front_driven) return w.front.vx;
  return model.rear_driven ? w.rear.vx : w.front.vx;
}

double TractionReserve(const RigidModel& model, const Phase& phase, const Dynamics& rolling) {
  if (phase.StepContactWheel() >= 0) {
    // Only the flat driven wheel's own force: the step wheel's is its slide's.
    const int fw = FlatDrivenWheel(model, phase);
    if (fw < 0) return 0.0;
    const double load = fw == 0 ? rolling.rear_load : rolling.front_load;
    const double force = fw == 0 ? rolling.rear_traction : rolling.front_traction;
    return model.tire_friction * load - std::abs(force);
  }
  double driven_load = 0.0;
  if (phase.RearTouches() && model.rear_driven) driven_load += rolling.rear_load;
  if (phase.FrontTouches() && model.front_driven) driven_load += rolling.front_load;
  return model.tire_friction * driven_load - std::abs(rolling.traction);
}

Slip SlipFor(const Dynamics& rolling) { return rolling.traction > 0.0 ? Slip::kBackward : Slip::kForward; }

Slip SlipFor(const RigidModel& model, const Phase& phase, const Dynamics& rolling) {
  if (phase.StepContactWheel() < 0) return SlipFor(rolling);
  const int fw = FlatDrivenWheel(model, phase);
  const double force = fw == 0 ? rolling.rear_traction : rolling.front_traction;
  return force > 0.0 ? Slip::kBackward : Slip::kForward;
}

Slip SlipOfVelocity(double slip_velocity_mps, double tolerance_mps) {
  if (slip_velocity_mps > tolerance_mps) return Slip::kForward;
  if (slip_velocity_mps < -tolerance_mps) return Slip::kBackward;
  return Slip::kNone;
}

}  // namespace stepsynth
