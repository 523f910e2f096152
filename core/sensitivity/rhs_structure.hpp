// What the rigid run's right-hand side (RigidRun::Rhs, core/sim/rigid_run.cpp)
// reads of the state, by mode: the step-Jacobian route (trajectory_sensitivity.cpp)
// skips the columns of f_y it does not read, which are exactly 0.
// tests/core/sensitivity/rhs_structure_test.cpp holds these against the
// right-hand side itself, bit for bit, at every step point of runs through
// every phase type of the examples.
#pragma once

#include "core/model/rigid_model.hpp"
#include "core/sim/sim_state.hpp"

namespace stepsynth {

/// False if, in `mode`, the right-hand side does not read the position
/// (y[kIx], y[kIz]): every contact is on flat ground or the step's top (or
/// none), so the contact solve sees only theta, delta and the velocities (the
/// flat world and uniform gravity are invariant under a translation), and
/// the kinematic rows copy velocities. A wheel on the step's corner, face or
/// foot reads its place relative to the step. Where it is false, the
/// vertical velocity y[kIzDot] is read only by its own kinematic row,
/// f[kIz] = y[kIzDot] (0 where the pivot stands on flat ground: PivotOnFlat):
/// no force depends on it (uniform gravity, rigid tyres; the drive's and the
/// motors' speeds are horizontal).
inline bool RhsReadsPosition(const Mode& mode) { return mode.phase.StepContactWheel() >= 0; }

/// True if, in `mode`, the right-hand side sets the pitch's rows to 0
/// outright, f[theta] = f[theta'] = 0 (RigidRun::RhsAtAccel): both wheels on
/// flat surfaces, or a wheel wedged in the foot with the other touching.
inline bool RhsPinsPitch(const Mode& mode) {
  const Phase& p = mode.phase;
  return p.ContactCount() == 2 && (p.StepContactWheel() < 0 || p.FootWheel() >= 0);
}

/// True if, in `mode`, the right-hand side sets the slider's rows to 0
/// outright, f[delta] = f[delta'] = 0: the slider held at a stop.
inline bool RhsPinsSlider(const Mode& mode) { return mode.phase.slider != SliderState::kFree; }

/// False if, in `mode`, the right-hand side reads none of the body's
/// geometry: where the centre of gravity and the slider's rail sit in the
/// body (robot.cog_x, robot.cog_y, slider.rest, slider.height) and the
/// wheelbase. So with both wheels rolling on flat surfaces under the ideal
/// drive (RhsPinsPitch, no wheel on the step, no skid or slip, no speed
/// servo, motor limit or spin inertia, docs/model.md section 10): the body
/// then moves by the prescribed acceleration alone, without turning, and the
/// slider along the rail by its spring, damper and rail friction and the
/// body's acceleration, none of which depends on where in the body they
/// act; the drive's power is the total force, the masses times their
/// accelerations, times the speed. (The wheels' loads do depend on the
/// geometry, but only the guards read them.)
inline bool RhsReadsBodyGeometry(const RigidModel& model, const Mode& mode) {
  const Phase& p = mode.phase;
  const bool ideal_drive = !model.drivetrain.servo && !model.drivetrain.torque_limited &&
                           !model.drivetrain.spin_inertia && !model.tyre_slip;
  return !(RhsPinsPitch(mode) && p.StepContactWheel() < 0 && p.FootWheel() < 0 && p.skid == Skid::kNone &&
           p.slip == Slip::kNone && ideal_drive);
}

/// True if a and b have the same constants apart from the step's geometry
/// and the tyres' friction coefficient: then, in a mode where the run reads
/// time only through the drive acceleration (RigidRun::RhsReadsTimeOnlyThroughAccel:
/// no tyre slipping, no wheel on the step's corner, face or foot), their
/// right-hand sides are the same at every (t, accel, y). The coefficient
/// enters only a slipping tyre's force and a wheel on the step (and the
/// impacts, which are resets); the friction a phase requires is a guard's
/// value, not a force.
inline bool SameRhsConstantsWithoutSlip(const RigidModel& a, const RigidModel& b) {
  RigidModel c = b;
  c.tire_friction = a.tire_friction;
  return SameConstantsBesidesStep(a, c);
}

}  // namespace stepsynth
