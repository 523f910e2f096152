// A wheel wedged in the step's foot: touching the ground and the riser face
// at once, its axle held at (riser - r, r) by two unilateral contacts
// (Surface::kFoot, phase names REAR_FOOT / FRONT_FOOT; docs/model.md,
// section 9, "The wheel wedged in the step's foot").
//
// Contract of the phase:
// * the wedged axle is at rest; its ground contact pushes along (0, 1) with
//   N_g >= 0 and its face contact along (-1, 0) with N_f >= 0; the body
//   pitches about it and the slider is free, unless the other wheel touches
//   too (on the top behind a wedged rear, on the ground behind a wedged
//   front), which locks the configuration (every axle at rest);
// * tangential forces: the drive cannot move a pinned axle, so every driven
//   tyre that touches slides against the step, the ground or the top at its
//   rims' speed v_rim (RimSpeed, one speed for the drive): friction
//   sigma mu N along each contact's tangent ((1, 0) on the ground and the
//   top, (0, 1) up the face), sigma = sign(v_rim) held by the phase
//   (Phase::corner_slip: kSlideBackward for +1, kSlideForward for -1), with
//   the motor's reaction torque arm * F on the body as for the other sliding
//   contacts. An undriven wheel (massless, free bearing) passes none;
// * rims at rest (a brake hold, or a profile coasting at rim speed 0): the
//   tyres stick and, the axle being pinned by the two normal contacts, their
//   tangential forces are statically indeterminate; the model takes zero
//   (kStick: the wheel passes its normal forces only), the least-norm choice,
//   and leaves that mode as soon as the rims turn (guard kFootRimReversal);
// * energy: the motor's power is F (v_rim + arm theta') per sliding contact,
//   of which F (v_rim - t . v_axle) >= 0 is lost in the slip (dissipation),
//   so E - W + D stays constant (tests/core/model/foot_contact_test.cpp).
// Pure functions of (model, phase, state), like corner_phase.hpp.
#pragma once

#include "core/model/corner_contact.hpp"
#include "core/model/corner_phase.hpp"
#include "core/model/phase.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// sigma of the foot phase: +1 (rims forward), -1 (backward), 0 (at rest or none driven).
double FootFrictionSign(const Phase& phase);
/// True if a driven wheel touches in `phase` (its tyres slide while wedged).
bool FootDriven(const RigidModel& model, const Phase& phase);
/// The foot phase's corner_slip for rims turning at `rim_speed_mps`; at
/// exactly 0, the way they are about to turn (`rim_accel_mps2`), kStick if
/// neither (or no driven wheel touches).
CornerSlip FootSlipFor(const RigidModel& model, const Phase& phase, double rim_speed_mps, double rim_accel_mps2);

/// The foot phase's dynamics (phase.FootWheel() >= 0): accelerations, the
/// wedged wheel's ground and face loads (foot_ground_load, foot_face_load,
/// load = their sum), the other wheel's load, the sliding friction forces,
/// the motor's power and the slip loss at options.rim_speed_mps. A Baumgarte
/// term (options.stabilisation_rate) pulls a drift of the contacts back.
StepContactDynamics SolveFootDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y,
                                      const StepContactOptions& options);

/// Snaps the state onto the foot phase's contacts: the wedged axle at
/// (riser - r, r) at rest; with the other wheel touching, the locked pose
/// (theta = asin(H / L) with the front on the top, 0 with the rear on the
/// ground) at rest.
void ProjectOntoFoot(const RigidModel& model, const Phase& phase, Pivot pivot, double* y);

/// The foot guards (kFootGroundLift, kFootFaceRelease, kFootRimReversal) of
/// a foot phase, from its dynamics and the rims' speed; the others stay 1.
void EvaluateFootGuards(const RigidModel& model, const Phase& phase, const StepContactDynamics& d,
                        double rim_speed_mps, CornerGuardValues& g);

/// A plastic impact with every contact of `touching` closed or closing (the
/// wedged wheel's two contacts, or a face wheel's one, the other wheel's
/// flat one, the slider's stop; no corner contact),
/// frictional at the driven tyres (rims at `rim_speed_mps`, mu =
/// robot.tire_friction), solved by SolveFrictionalImpact (core/model/impact.hpp).
struct FootImpact {
  bool consistent = false;  ///< false: no consistent case (y unchanged)
  StateVector y{};          ///< after, in the caller's pivot frame
  Phase closed;             ///< `touching` without the contacts that opened (kFoot -> kFace / kGround / kNone)
  double drive_work_j = 0.0;
  double loss_j = 0.0;
  /// N s, the tangential impulses' generalised impulse, sum f_k (J_k^T t_k + arm e_theta):
  /// its work on the body is the mean velocity times it.
  Eigen::Vector4d friction_impulse = Eigen::Vector4d::Zero();
};
/// A contact opened slower than `zeno_velocity_mps` is kept closed
/// (simulation.zeno_velocity, as for the flat landings); a contact left at
/// zero impulse and zero normal velocity counts as closed.
FootImpact SolveFootImpact(const RigidModel& model, const Phase& touching, Pivot pivot, const StateVector& y,
                           double rim_speed_mps, double zeno_velocity_mps);
/// The slider's end-stop impact in a foot phase `p` (the slider at the stop)
/// in SolveImpact's terms: ok = consistent; drive_impulse 1 along the
/// tangential impulses' generalised direction (so its work is their work on
/// the body; their slip loss counts with the impact's loss).
ImpactSolution FootStopImpact(const RigidModel& model, const Phase& p, Pivot pivot, const StateVector& y,
                              double rim_speed_mps);

}  // namespace stepsynth
