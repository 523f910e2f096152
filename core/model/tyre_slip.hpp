// Tyre slip of the driven wheels on flat surfaces (robot.traction = "slip",
// docs/model.md section 3): when the profile would need more horizontal force
// than the friction mu N of the driven tyres, they slide. The speed-controlled
// motor keeps turning the rims at the profile's speed; the axle is then free
// horizontally and each driven tyre passes mu N against the slip (the
// Phase::slip path of SolveDynamics). The slip ends when the axle's speed
// meets the rims' again. Pure functions of (model, phase, state); the guards
// and resets that use them are in rigid_guards.cpp and rigid_slip_resets.cpp.
#pragma once

#include "core/model/phase.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The driven wheel standing on the ground or the top in `phase` (0 rear, 1
/// front, the rear first), or -1.
int FlatDrivenWheel(const RigidModel& model, const Phase& phase);

/// True if `phase` can slip: the option is on, a driven wheel stands on the
/// ground or the top, no wheel skids at zero load and none is wedged in the
/// step's foot (foot_contact.hpp: its driven tyres slide at the rims' speed
/// by construction). A wheel on the step's corner or face has its own slide
/// (corner_phase.hpp, CornerSlip); with one there, the slip is the other,
/// flat driven wheel's (docs/model.md section 3).
bool TyreSlipApplies(const RigidModel& model, const Phase& phase);

/// Horizontal speed (m/s) of the driven axle that touches in `phase` (the rear
/// first; with a wheel on the step's corner or face, the flat driven one's),
/// or of the first driven axle if none touches (its rim then spins at its own
/// ground speed).
double DrivenAxleSpeed(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y);

/// Friction left at the driven tyres of a rolling phase: mu N_driven - |F|
/// (N), with N_driven the loads of the driven wheels in contact and F their
/// traction (with a wheel on the step's corner or face: the flat driven
/// wheel's own load and force). Negative: the profile needs more than
/// friction gives.
double TractionReserve(const RigidModel& model, const Phase& phase, const Dynamics& rolling);

/// The slide a rolling phase short of friction enters: a drive pushing forward
/// (F > 0) spins the rims faster than the axle (kBackward: the axle lags its
/// rims); a brake (F < 0) lets the axle run ahead of them (kForward).
Slip SlipFor(const Dynamics& rolling);
/// The same by the force of the wheel that slips: with a wheel on the step's
/// corner or face, the flat driven wheel's own (FlatDrivenWheel).
Slip SlipFor(const RigidModel& model, const Phase& phase, const Dynamics& rolling);

/// The slip that a slip velocity v_axle - v_rim (m/s) declares: kForward if
/// positive beyond `tolerance`, kBackward if negative beyond it, else kNone.
Slip SlipOfVelocity(double slip_velocity_mps, double tolerance_mps);

}  // namespace stepsynth
