// The drive's motors at the wheels ([drivetrain], docs/model.md section 10):
// the torque the profile needs, the torque the motors can give at the
// wheels' speed (a DC motor's torque-speed line, optionally capped by a
// current limit, through the gear), and when the axle saturates. Pure
// functions of (model, phase, state); the guards and resets that use them are
// in rigid_guards.cpp and rigid_motor_resets.cpp.
#pragma once

#include "core/model/phase.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// Speed of an axle's wheels relative to the body (rad/s, positive when they
/// drive the robot forward): v_x / r + theta', the rolling wheel's rate minus
/// the body's, which is what the motor's shaft turns at, divided by the gear.
double WheelSpeed(const RigidModel& model, Pivot pivot, const double* y, int wheel);

/// One axle's motor torque limits at the wheel (N m) at the wheel speed
/// omega (rad/s): forward min(T_s (1 - omega / W_f), T_c) and backward
/// max(-T_s (1 + omega / W_f), -T_c), T_s = G tau_stall, W_f = omega_free / G,
/// T_c = G k_t I_max: the line of a DC motor driven at its full voltage
/// either way (beyond the free speed the forward limit is a braking torque).
struct TorqueWindow {
  double forward_nm = 0.0;
  double backward_nm = 0.0;
};
TorqueWindow AxleTorqueWindow(const RigidModel& model, double wheel_speed_radps);

/// True if the drive acts on a flat surface alone in `phase`: no wheel is on
/// the step's corner, face or foot, nothing skids or slips, and the phase
/// prescribes the driven axle (both wheels down, or the only wheel down is
/// driven): the phases whose drive SolveDynamics prescribes
/// (phase_dynamics.cpp, `PhaseCase::prescribed`).
bool FlatDrivePhase(const RigidModel& model, const Phase& phase);

/// True if the motors' limit can bind in `phase` through the saturation
/// guards: a torque limit, no speed servo (with the servo the limit clips its
/// torque instead, ServoApplies), and FlatDrivePhase.
bool SaturationApplies(const RigidModel& model, const Phase& phase);

/// True if the drive's speed servo (drivetrain.servo_time_constant) gives the
/// driven axle's torque in `phase`: the servo is on and FlatDrivePhase. In
/// the other phases (a wheel on the corner, face or foot) the profile's
/// acceleration stays prescribed.
bool ServoApplies(const RigidModel& model, const Phase& phase);

/// The speed servo's torque at the wheels (N m, all driven axles touching in
/// `phase` together, before any motor limit): per axle, as MuJoCo's velocity
/// actuator with the command v_ref / r + theta' (mujoco/mujoco_run.cpp),
/// kv (v_ref / r + theta' - omega) = (M + m) r / (n_driven tau) (v_ref - v_x),
/// omega = WheelSpeed, v_x that axle's horizontal speed.
double ServoTorque(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double v_ref_mps);

/// The same per axle, as forces at the rims (N, rear then front; 0 for an
/// axle undriven or off its surface): ServoTorque is r times their sum.
void ServoAxleForces(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double v_ref_mps,
                     double force[2]);

/// The motors' window of the driven axles touching in `phase`, summed (their
/// torques act together on one rigid body): N m at the wheels.
TorqueWindow MotorWindow(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y);

/// The drive's torque at the wheels, all driven axles together (N m): r F,
/// F the drive's generalised force of the solve (Dynamics::traction).
inline double DriveTorque(const RigidModel& model, const Dynamics& d) { return model.wheel_radius * d.traction; }

/// Torque left within the window (N m): min(forward - tau, tau - backward);
/// negative when tau is outside it.
inline double TorqueHeadroom(const TorqueWindow& w, double torque_nm) {
  const double fwd = w.forward_nm - torque_nm, bwd = torque_nm - w.backward_nm;
  return fwd < bwd ? fwd : bwd;
}

/// The limit torque of a saturated phase (N m at the wheels, all driven axles).
double SaturatedTorque(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y);

}  // namespace stepsynth
