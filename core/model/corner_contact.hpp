// The step as a contact: a wheel on the step's corner point or pressed
// against its riser face, in the rigid model's pivot coordinates
// (docs/model.md, section 9).
//
// A corner contact is the holonomic constraint |axle - corner| = r: one
// equation on (X, Z, theta) that fixes none of them outright, so the phases
// with a wheel on the step are solved with Lagrange multipliers, the KKT
// system M q'' = h + sum_k B_k lambda_k, J_k q'' = target_k, instead of by
// fixing coordinates as SolveDynamics does. Every contact of such a phase is
// a row (flat ones included), so the same solver reproduces SolveDynamics on
// flat ground (tested), and a second derivation in the polar coordinate of
// the axle about the corner checks it (SolvePolarCornerDynamics).
//
// Tangential forces: a driven wheel passes the force its speed-controlled
// axle needs (rolling without slip) while |F| <= mu N, and mu N against the
// slip otherwise (the step wheel's CornerSlip; with robot.traction = "slip"
// also the flat driven wheel's Phase::slip); an undriven wheel is massless and free on its bearing, so
// it passes no tangential force at all (only the normal, through its centre).
#pragma once

#include <array>
#include <limits>

#include <Eigen/Dense>

#include "core/model/phase.hpp"
#include "core/model/rigid_model.hpp"
#include "core/model/step_geometry.hpp"

namespace stepsynth {

/// One linear equation on the generalised rates x (accelerations, or the
/// velocities after an impulse): jacobian . x = target, enforced by a
/// multiplier lambda whose generalised force (or impulse) is lambda * direction.
/// direction == jacobian for a workless constraint; a speed-held drive or a
/// sliding contact has a different one.
struct ConstraintRow {
  Eigen::Vector4d jacobian = Eigen::Vector4d::Zero();
  Eigen::Vector4d direction = Eigen::Vector4d::Zero();
  double target = 0.0;
};

inline constexpr int kMaxConstraintRows = 6;
struct ConstraintSet {
  std::array<ConstraintRow, kMaxConstraintRows> rows{};
  int count = 0;
  /// Appends a row; returns its index.
  int Add(const ConstraintRow& row) {
    rows[count] = row;
    return count++;
  }
};

struct ConstrainedSolution {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  std::array<double, kMaxConstraintRows> multipliers{};
  bool ok = true;  ///< false: singular (e.g. contradicting constraints)
};

/// Solves mass x = rhs + sum_k direction_k lambda_k with jacobian_k . x =
/// target_k for x and the multipliers (dense LU of the bordered system).
ConstrainedSolution SolveConstrained(const Eigen::Matrix4d& mass, const Eigen::Vector4d& rhs,
                                     const ConstraintSet& rows);

/// While one is open on a thread, SolveConstrained solves the bordered
/// system through the Schur complement of its mass block (a 4 x 4 and an
/// m x m elimination with partial pivoting, instead of the (4 + m) x (4 + m)
/// full-pivoting factorisation and its slots), and keeps that solution only
/// if its residual is as small as a direct solve's; else (a pivot near 0, a
/// larger residual) it factorises as outside. The trajectory sensitivities'
/// difference columns open one: they evaluate the right-hand side at states
/// and parameters moved by 1e-7, where the rounding the two solves differ by
/// is 1e-9 of a column, and the elimination takes fewer operations than the
/// factorisation (docs/sensitivities.md, "Cost"). The simulation never opens
/// one, so its bits do not depend on it. A scope opened inside another leaves it open when it closes.
class PerturbedSolveScope {
 public:
  PerturbedSolveScope();
  ~PerturbedSolveScope();
  PerturbedSolveScope(const PerturbedSolveScope&) = delete;
  PerturbedSolveScope& operator=(const PerturbedSolveScope&) = delete;

 private:
  bool enclosing_;  ///< whether a scope was open on this thread when this one opened
};

/// An axle's world kinematics in the pivot frame (wheel 0 rear, 1 front).
struct AxlePoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();          ///< m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();          ///< m/s
  Eigen::Vector2d velocity_product = Eigen::Vector2d::Zero();  ///< (dJ/dt) q', m/s^2
  Eigen::Matrix<double, 2, 4> jacobian = Eigen::Matrix<double, 2, 4>::Zero();  ///< d(position)/dq
};
AxlePoint ComputeAxlePoint(const RigidModel& model, Pivot pivot, int wheel, const double* y);

/// The contact frame of a wheel centred at (x, z) on `surface`: ground and
/// top have the vertical normal (distance = height above the surface), the
/// corner and the face as in StepGeometry.
StepContactFrame SurfaceFrame(const StepGeometry& step, Surface surface, double x, double z);

/// Options of the step-contact solver.
struct StepContactOptions {
  double tire_friction = 0.8;         ///< mu between tyre and step (robot.tire_friction)
  double stabilisation_rate = 0.0;    ///< 1/s: Baumgarte rate beta pulling a contact's
                                      ///< drift back (gap'' = -2 beta gap' - beta^2 gap); 0 = none
  /// m/s, the driven rims' ground speed in a phase with a wheel wedged in the
  /// step's foot (foot_contact.hpp), or of the speed servo (robot.traction =
  /// "slip") in a phase with a slipping or sliding driven tyre: it splits the
  /// motor's power into the work on the body and the slip loss; it does not
  /// change the motion (the sign of the friction is the phase's).
  double rim_speed_mps = 0.0;
};

/// Everything a phase's constrained dynamics give at one instant. Forces on
/// the wheels are resolved in each wheel's contact frame.
struct StepContactDynamics {
  Eigen::Vector4d qdd = Eigen::Vector4d::Zero();
  std::array<double, 2> load{};        ///< N, normal force on the rear/front wheel (0 off contact)
  std::array<double, 2> tangential{};  ///< N, tangential force along each contact's tangent
  std::array<double, 2> normal_accel{};  ///< m/s^2: gap'' of a touching wheel; a free wheel's vertical acceleration
  double friction_required = 0.0;  ///< |tangential| / load at the wheel on the corner or face
  double arc_speed = 0.0;          ///< m/s, that wheel's centre velocity along its tangent
  double stop_force = 0.0;         ///< N, end-stop force on delta
  double rail_normal = 0.0;        ///< N
  double contact_power = 0.0;      ///< W, power of the tangential (drive or sliding) forces on the body
  double dissipation_power = 0.0;  ///< W, damper + rail friction + slip_power (>= 0)
  /// W, lost in the slip of driven tyres sliding at the speed servo's rims
  /// (robot.traction = "slip" only; >= 0). contact_power is then the motors'
  /// power F (v_rim + r theta') at those tyres.
  double slip_power = 0.0;
  int drive_wheel = -1;            ///< the wheel whose axle follows the profile, or -1
  double foot_ground_load = 0.0;   ///< N, a wheel wedged in the step's foot: the ground's push (load = ground + face)
  double foot_face_load = 0.0;     ///< N, ... and the riser face's
  bool ok = true;                  ///< false: singular system or unsupported phase (skid)
};

/// The wheel whose axle follows the profile in `phase`: a driven wheel in
/// contact, one on a flat surface first (rear first; not while its tyre
/// slips, Phase::slip), then a rolling one on the corner or face; -1 if none. With both wheels touching only one axle
/// can follow the profile (the other's motor passes no force): rigid wheels
/// make the split between two driven axles statically indeterminate.
int ProfileWheel(const RigidModel& model, const Phase& phase);

/// Solves the phase's equations (any contact set, skid phases excepted) for
/// the accelerations and contact forces. `accel` is the drive profile a(t):
/// the profile wheel's acceleration along its contact tangent (horizontal on
/// flat ground, along the arc about the corner, up the face).
StepContactDynamics SolveStepContactDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                                             const double* y, const StepContactOptions& options);

/// A plastic impulse with every contact of `after` closed (normal velocity 0)
/// and Coulomb friction at the driven wheel: the wheel `drive_wheel` (0 rear,
/// 1 front, -1 none), which was rolling under the profile, keeps its speed
/// along its contact tangent while the tangential impulse stays within mu
/// times the normal one; beyond that (or if it would need the surface to
/// pull) it slides on the cone's edge. Other wheels are free (massless,
/// undriven, or arriving from the air): normal impulses only.
struct StepImpactSolution {
  Eigen::Vector4d qd_after = Eigen::Vector4d::Zero();
  std::array<double, 2> normal_impulse{};      ///< N s
  std::array<double, 2> tangential_impulse{};  ///< N s, along each contact's tangent
  std::array<double, 2> normal_velocity{};     ///< m/s after, along each wheel's normal (vertical if free)
  double stop_impulse = 0.0;
  double drive_impulse = 0.0;                  ///< N s of the held-speed row (0 if none or slid)
  Eigen::Vector4d drive_direction = Eigen::Vector4d::Zero();
  double drive_work = 0.0;                     ///< J, work of that impulse
  bool slid = false;                           ///< the held wheel slid during the impact
  int slid_wheel = -1;                         ///< which (0 rear, 1 front)
  bool consistent = true;                      ///< false: no Coulomb-consistent slide exists; sticking returned
  bool ok = true;
};
/// `rim_speed_mps`: the held rim speed along the drive wheel's new tangent;
/// NaN (the default) holds the axle's own speed along it (a wheel rolling on
/// through the impact). A wheel rolling on the ground into the riser face
/// holds its rolling speed, now directed up the face.
/// `separation_mps[w]`: the normal velocity wheel w's contact leaves with
/// (>= 0; Newton's restitution, simulation.corner_restitution); 0, the
/// default, is the plastic impact.
StepImpactSolution SolveStepImpact(const RigidModel& model, const Phase& after, Pivot pivot, const double* y,
                                   int drive_wheel, double tire_friction,
                                   double rim_speed_mps = std::numeric_limits<double>::quiet_NaN(),
                                   const std::array<double, 2>& separation_mps = {0.0, 0.0});

/// A second derivation, for checking: the pivot axle on the corner described
/// by its polar angle psi about the corner (X = x_s - d sin psi, Z = H + d cos
/// psi), free coordinates p = (psi, theta, delta), the other wheel in the air,
/// the pivot wheel undriven (no tangential force) and the slider free without
/// rail friction. Lagrange's equations in p: mass p'' = bias.
struct PolarCornerDynamics {
  Eigen::Matrix3d mass = Eigen::Matrix3d::Zero();  ///< T^T M T (symmetric positive definite)
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< T^T (h - M dT/dt p')
  Eigen::Vector3d pdd = Eigen::Vector3d::Zero();
  Eigen::Vector4d qdd = Eigen::Vector4d::Zero();   ///< the same motion in the pivot coordinates
  double normal_force = 0.0;                       ///< N, the corner's push along the normal
};
PolarCornerDynamics SolvePolarCornerDynamics(const RigidModel& model, Pivot pivot, const double* y);

}  // namespace stepsynth
