// The compliant corner landing (simulation.corner_landing = "compliant",
// docs/model.md section 9, "A compliant corner landing"): a wheel that meets
// the step's corner from the air is not stopped by an impulse; its tyre is a
// penalty spring-damper against the corner point, and the force it carries is
// a known generalised force in the rigid dynamics of the phase with that
// wheel in the air (the other wheels keep their rigid contacts and the drive
// keeps acting). MuJoCo's tyre is the same kind of contact (mujoco/mjcf_export.hpp).
// Pure functions of (model, phase, state): the force, and the values of the
// guards that end the contact (one event table entry each, core/sim/rigid_guards.cpp).
#pragma once

#include <Eigen/Dense>

#include "core/model/phase.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The tyre's contact with the corner at one state.
struct CompliantCornerForce {
  double penetration_m = 0.0;        ///< pen = r - |centre - corner| (> 0 pressed in)
  double penetration_rate_mps = 0.0; ///< pen'
  double normal_n = 0.0;             ///< N = max(0, K pen + B pen'), along the corner -> centre line
  double tangential_n = 0.0;         ///< F_t along the tangent (n_z, -n_x): > 0 forward over the corner
  double slip_mps = 0.0;             ///< contact point's speed along the tangent minus the rims' (driven), else 0
  Eigen::Vector4d generalized = Eigen::Vector4d::Zero();  ///< its generalised force on q, in the pivot frame
  /// W, the power the tyre's damper and friction take out of the robot and
  /// the tyre (>= 0): B pen'^2 while the force acts, -K pen pen' while it is
  /// clipped at 0 (the tyre's energy lost), and -F_t v_slip.
  double dissipation_w = 0.0;
  /// With the speed servo (drivetrain.servo_time_constant) on a driven wheel:
  /// the axle's servo force g (v_ref - v_t) the motor asks (N, after its
  /// torque window), of which the tyre passes tangential_n = clamp(it, -mu N,
  /// mu N); and the motor's power through the tyre, F_t (v_t + r theta') (W,
  /// part of the drive's work). 0 otherwise.
  double servo_want_n = 0.0;
  double drive_power_w = 0.0;
};

/// The force on the wheel phase.CompliantWheel() (none: everything zero).
/// Normal: max(0, K pen + B pen') along the line from the corner to the
/// centre, so it passes through the axle. Tangential: an undriven wheel is
/// massless and free on its bearing and passes none (as everywhere in the
/// rigid model); a driven wheel's rims turn at the rolling driven axle's speed
/// (the drive's: the other driven wheel rolls on the ground or the top, the
/// axles are one body), and the tyre passes Coulomb friction against that
/// slip, -mu N tanh(v_slip / slip_smoothing), through the contact point (the
/// motor passes its torque to the body, traction_arm as for the ground's
/// traction). With no driven wheel rolling the rims' speed is not modelled (a
/// wheel in the air), and the driven tyre too passes none.
/// With the speed servo (model.drivetrain.servo) a driven wheel's rims are its
/// own motor's instead, in every phase (the other wheel on the ground or not):
/// the tyre passes that axle's servo force g (v_ref - v_t), v_t = t . v_centre,
/// as far as friction allows, F_t = clamp(g (v_ref - v_t), -mu N, mu N), the
/// flat ground's per-axle servo law (SolveServo in phase_dynamics.cpp) at the
/// corner. `servo_reference_mps` is then the servo's v_ref
/// (RigidRun::ServoReference, SolveDynamics's rim_speed_mps), which every
/// caller that reads the friction must pass; it is read nowhere else.
CompliantCornerForce CompliantCornerContact(const RigidModel& model, const Phase& phase, Pivot pivot,
                                            const double* y, double servo_reference_mps = 0.0);

/// The elastic energy stored in the tyre, K pen^2 / 2 (J; 0 without a compliant contact).
double CompliantTyreEnergy(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y);

/// Guard values of a compliant contact of wheel `wheel` (one entry each in the guard table):
/// the tyre's gap |centre - corner| - r, whose rising zero is the release;
double CompliantRelease(const RigidModel& model, Pivot pivot, int wheel, const double* y);
/// the centre's x minus the riser's, whose rising zero is the roll onto the top;
double CompliantRollOver(const RigidModel& model, Pivot pivot, int wheel, const double* y);
/// the centre's height minus the corner's, whose falling zero is the drop to the face.
double CompliantBelowTop(const RigidModel& model, Pivot pivot, int wheel, const double* y);

}  // namespace stepsynth
