#include "core/model/drivetrain.hpp"

#include <algorithm>

namespace stepsynth {
namespace {
bool Flat(Surface s) { return s == Surface::kGround || s == Surface::kTop; }
}  // namespace

double WheelSpeed(const RigidModel& model, Pivot pivot, const double* y, int wheel) {
  const BothWheels wh = ComputeWheels(model, pivot, y);
  const double vx = wheel == 0 ? wh.rear.vx : wh.front.vx;
  return vx / model.wheel_radius + y[6];
}

TorqueWindow AxleTorqueWindow(const RigidModel& model, double omega) {
  const RigidModel::DrivetrainTerms& dt = model.drivetrain;
  const double ratio = omega / dt.free_speed_wheel;  // 0 without a free speed (infinite)
  TorqueWindow w;
  w.forward_nm = std::min(dt.stall_torque_wheel * (1.0 - ratio), dt.current_torque_wheel);
  w.backward_nm = std::max(-dt.stall_torque_wheel * (1.0 + ratio), -dt.current_torque_wheel);
  return w;
}

bool SaturationApplies(const RigidModel& model, const Phase& phase) {
  return model.drivetrain.torque_limited && !model.drivetrain.servo && FlatDrivePhase(model, phase);
}

bool ServoApplies(const RigidModel& model, const Phase& phase) {
  return model.drivetrain.servo && FlatDrivePhase(model, phase);
}

void ServoAxleForces(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double v_ref_mps,
                     double force[2]) {
  const BothWheels wh = ComputeWheels(model, pivot, y);
  const double g = model.drivetrain.servo_gain;
  force[0] = model.rear_driven && phase.rear != Surface::kNone ? g * (v_ref_mps - wh.rear.vx) : 0.0;
  force[1] = model.front_driven && phase.front != Surface::kNone ? g * (v_ref_mps - wh.front.vx) : 0.0;
}

double ServoTorque(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double v_ref_mps) {
  double force[2];
  ServoAxleForces(model, phase, pivot, y, v_ref_mps, force);
  return model.wheel_radius * (force[0] + force[1]);
}

bool FlatDrivePhase(const RigidModel& model, const Phase& phase) {
  if (phase.skid != Skid::kNone || phase.slip != Slip::kNone || phase.StepContactWheel() >= 0) return false;
  const bool rear = Flat(phase.rear), front = Flat(phase.front);
  if (rear && front) return true;
  return (rear && !phase.FrontTouches() && model.rear_driven) || (front && !phase.RearTouches() && model.front_driven);
}

TorqueWindow MotorWindow(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  TorqueWindow total;
  for (int wheel = 0; wheel < 2; ++wheel) {
    if (!model.Driven(wheel == 0) || (wheel == 0 ? phase.rear : phase.front) == Surface::kNone) continue;
    const TorqueWindow w = AxleTorqueWindow(model, WheelSpeed(model, pivot, y, wheel));
    total.forward_nm += w.forward_nm;
    total.backward_nm += w.backward_nm;
  }
  return total;
}

double SaturatedTorque(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  const TorqueWindow w = MotorWindow(model, phase, pivot, y);
  return phase.saturation == Saturation::kForward ? w.forward_nm : w.backward_nm;
}

}  // namespace stepsynth
