// The `rigid` model: body + slider with rigid wheels, derived from Lagrange's
// equations (docs/model.md). Pure functions of (model constants, phase, state).
//
// Generalised coordinates are taken in a *pivot frame*: q = (X, Z, theta,
// delta) where (X, Z) is the world position of the pivot axle (the rear axle,
// or the front axle while only the front wheel touches). A contact then fixes
// coordinates outright (Z, and theta when both wheels touch), so constraints
// cannot drift. State vector y (kStateSize):
//   y[0..3] = q, y[4..7] = dq/dt, y[8] = drive work (J), y[9] = dissipated (J).
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "core/model/phase.hpp"
#include "core/scenario/scenario.hpp"
#include "core/model/step_geometry.hpp"

namespace stepsynth {

enum class Pivot { kRear, kFront };
inline constexpr int kStateSize = 10;
using StateVector = std::array<double, kStateSize>;
inline constexpr double kGravity = 9.80665;  ///< m/s^2

struct SolveWorkspace;  // phase_equations.hpp

/// Constants of the rigid model, derived once from a validated Scenario.
struct RigidModel {
  explicit RigidModel(const Scenario& scenario);

  double base_mass, slider_mass, total_mass;   ///< M, m, M + m (kg)
  double wheelbase, wheel_radius;              ///< L, r (m)
  double cog_x, cog_y;                         ///< a_x, a_y (m)
  double base_inertia, slider_inertia;         ///< I_G, I_m (kg m^2)
  double stiffness, damping, rail_friction;    ///< k (N/m), b (N s/m), mu
  double slider_rest, slider_height;           ///< b_x0, b_y (m): the slider at delta = 0, body frame
  /// cos and sin of the rail's inclination phi (slider.inclination): the
  /// slider sits at (b_x0, b_y) - delta (rail_cos, rail_sin) in the body frame.
  /// Exactly 1 and 0 for a horizontal rail, so that every term reduces to the
  /// horizontal rail's bit for bit (docs/model.md section 11).
  double rail_cos, rail_sin;
  double delta_rear_stop, delta_front_stop;    ///< delta at the end stops (m)
  double friction_smoothing;                   ///< m/s
  bool coulomb_rail;                           ///< simulation.rail_friction_model = "coulomb"
  bool corner_landing_held;                    ///< simulation.corner_landing_drive = "held"
  double tire_friction;                        ///< mu of the tyres on the ground and the step
  double corner_restitution;                   ///< simulation.corner_restitution (0: plastic corner landings)
  /// simulation.corner_landing = "compliant" and its tyre (core/model/compliant_corner.hpp).
  struct CompliantTyre {
    bool on = false;
    double stiffness_npm = 0.0;        ///< K, N/m
    /// B per wheel (0 rear, 1 front), N s/m: zeta 2 sqrt(K m_eff), m_eff the
    /// wheel's effective mass along the vertical at the start pose (theta = 0,
    /// delta = 0, no contact), as the MuJoCo export calibrates its tyres.
    double damping_nspm[2] = {0.0, 0.0};
    double slip_smoothing_mps = 0.0;   ///< friction mu N tanh(v_slip / this)
  } compliant_tyre;
  double traction_arm;                         ///< r (exact torque) or 0 (simple)
  bool simple_torque;
  bool rear_driven, front_driven;
  bool tyre_slip;                              ///< robot.traction = "slip" (core/model/tyre_slip.hpp)
  DriveLayout drive;
  StepGeometry step;
  /// The drivetrain ([drivetrain], docs/model.md section 10), at the wheels.
  /// With every default (Drivetrain::IsIdeal) both flags are false and no
  /// function of the model reads the rest: the ideal drive, bit for bit.
  struct DrivetrainTerms {
    /// Wheel or rotor spin inertia: the rolling terms of the mass matrix
    /// (ComputeMassMatrixAndBias) are added.
    bool spin_inertia = false;
    /// A motor torque limit: the saturation guards apply (core/model/drivetrain.hpp).
    bool torque_limited = false;
    /// The speed servo (drivetrain.servo_time_constant): in the flat drive
    /// phases X is free under the servo's torque (ServoApplies).
    bool servo = false;
    double wheel_inertia = 0.0;              ///< I_w, kg m^2, both wheels of one axle
    double rotor_inertia[2] = {0.0, 0.0};    ///< I_rotor of the rear / front axle's motor (0 undriven), kg m^2
    double gear_ratio = 1.0;                 ///< G, motor turns per wheel turn
    double stall_torque_wheel = 0.0;         ///< G tau_stall per axle, N m at the wheel (inf: none)
    double free_speed_wheel = 0.0;           ///< omega_free / G, rad/s of the wheel (inf: none)
    double current_torque_wheel = 0.0;       ///< G k_t I_max per axle, N m at the wheel (inf: none)
    /// The servo's force gain per driven axle at the rim, (M + m) / (n_driven tau), N s/m
    /// (MuJoCo's kv / r^2, mujoco/mjcf_export.cpp DriveGain); 0 without the servo.
    double servo_gain = 0.0;
  } drivetrain;
  /// Terms of the mass matrix and bias that depend on the design alone
  /// (ComputeMassMatrixAndBias), computed here once in the order that
  /// function sums them, so that it gives the same values bit for bit.
  struct MassTerms {
    double inertia_about_pivot[2];  ///< I_G + I_m + M |base COG - pivot|^2 (kg m^2), per Pivot
    double base_weight_neg;         ///< -M g (N)
    double slider_weight;           ///< m g (N)
    double total_weight_neg;        ///< -(M + m) g (N)
  } mass_terms;

  /// Body-frame x of the pivot axle and of the other axle relative to it.
  double PivotOffset(Pivot p) const { return p == Pivot::kRear ? 0.0 : wheelbase; }
  double OtherOffset(Pivot p) const { return p == Pivot::kRear ? wheelbase : -wheelbase; }
  bool Driven(bool rear_wheel) const { return rear_wheel ? rear_driven : front_driven; }
};

/// True if a and b have the same constants apart from the step's geometry
/// (`step`): then SolveDynamics, which reads no step geometry (only a wheel
/// on the step's corner or face does: corner_phase.hpp, foot_contact.hpp),
/// gives the same values for both at every (phase, pivot, accel, y). For the
/// sensitivities' chain rule through the drive acceleration
/// (core/sensitivity/trajectory_sensitivity.cpp); a field added to
/// RigidModel must be added to the comparison (a static_assert on the
/// struct's size holds that).
bool SameConstantsBesidesStep(const RigidModel& a, const RigidModel& b);

/// M(q) (symmetric positive definite) and h(q, dq) = generalised forces minus
/// Coriolis/centripetal terms, so that free motion is M ddq = h.
struct MassMatrixAndBias {
  Eigen::Matrix4d mass;
  Eigen::Vector4d bias;
  /// Normal force of the rail on the slider is rail_normal_row . ddq + rail_normal_offset.
  Eigen::Vector4d rail_normal_row;
  double rail_normal_offset;
  double cos_theta, sin_theta;  ///< of y[2], for callers that need them too
};
MassMatrixAndBias ComputeMassMatrixAndBias(const RigidModel& model, Pivot pivot, const double* y);
/// The same with cos and sin of y[2] given (the same values as sincos's).
MassMatrixAndBias ComputeMassMatrixAndBias(const RigidModel& model, Pivot pivot, const double* y, double cos_theta,
                                           double sin_theta);

/// Everything the phase's constrained dynamics give at one instant.
struct Dynamics {
  Eigen::Vector4d qdd = Eigen::Vector4d::Zero();
  double rear_load = 0.0;        ///< N, normal force on the rear wheels (0 off contact)
  double front_load = 0.0;
  double rear_traction = 0.0;    ///< N, horizontal ground force on the rear wheels (+ forward)
  double front_traction = 0.0;
  double traction = 0.0;         ///< total
  double friction_required = 0.0;  ///< |traction| / load on driven wheels in contact
  double stop_force = 0.0;       ///< generalised force of an end stop on delta (N)
  double rail_normal = 0.0;      ///< N
  double drive_power = 0.0;      ///< W, power of the drive forces on the body
  double dissipation_power = 0.0;  ///< W, damper + rail friction + tyre slip (>= 0)
  double slip_power = 0.0;       ///< W, lost in the driven tyres' slip (>= 0; phases with Slip)
  double rear_vertical_accel = 0.0;   ///< m/s^2 of each axle (separation checks)
  double front_vertical_accel = 0.0;
  bool ok = true;                ///< false: singular system (reported, not propagated)
};

/// Solves the phase's equations for accelerations and contact forces.
/// `accel` is the drive profile a(t). `rim_speed_mps`, the speed the drive
/// turns the rims at, matters only while the tyres slip (phase.slip): the
/// axles then move freely under the sliding friction mu N, and the motor's
/// power and the slip loss follow from the rims' speed; and where the speed
/// servo gives the drive (drivetrain.servo_time_constant, ServoApplies in
/// core/model/drivetrain.hpp): it is then the servo's reference speed v_ref,
/// which every caller must pass (RigidRun::ServoReference).
Dynamics SolveDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                       const double* y, double rim_speed_mps = 0.0);
/// The same into `out`, keeping the phase's set-up in
/// `workspace` for the next call (phase_equations.hpp): the same values as a
/// fresh set-up. For the contact-solve cache (dynamics_cache.hpp), which
/// keeps the result and owns the workspace.
void SolveDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                   double rim_speed_mps, SolveWorkspace& workspace, Dynamics& out);

/// The rail friction's factor f in the friction force -mu |N| f on delta: 0
/// for a slider held (stop, lock, stuck) or without friction; for a free
/// slider tanh(delta' / friction_smoothing) (RailSlide::kSmoothed) or the
/// sliding direction, +1 or -1, that the mode holds (exact Coulomb).
inline double RailFrictionFactor(const RigidModel& model, const Phase& phase, double delta_dot) {
  if (!(model.rail_friction > 0.0) || phase.slider != SliderState::kFree) return 0.0;
  switch (phase.rail) {
    case RailSlide::kForward: return 1.0;
    case RailSlide::kBackward: return -1.0;
    case RailSlide::kSmoothed: break;
  }
  return std::tanh(delta_dot / model.friction_smoothing);
}

/// Kinetic + gravitational + spring energy (J).
double MechanicalEnergy(const RigidModel& model, Pivot pivot, const double* y);

/// Centre (x, z) and velocity (vx, vz) of the rear and front wheels in the world.
struct WheelKinematics {
  double x, z, vx, vz;
};
struct BothWheels {
  WheelKinematics rear, front;
};
BothWheels ComputeWheels(const RigidModel& model, Pivot pivot, const double* y);

/// World position and velocity of the system's centre of mass (x, z, vx, vz).
WheelKinematics ComputeCentreOfMass(const RigidModel& model, Pivot pivot, const double* y);

/// Rewrites y from one pivot frame to the other (same physical state).
void ChangePivot(const RigidModel& model, Pivot from, Pivot to, double* y);

/// An impulsive reset: velocities after a plastic impact with the contacts of
/// `after` closed (normal velocity 0), a stopped slider keeping zero rail
/// velocity, and the driven wheel `drive_wheel` (0 rear, 1 front, -1 none),
/// which was already rolling under the profile, keeping its axle's horizontal
/// velocity (its acceleration is prescribed, so its speed cannot jump). Other
/// wheels take no horizontal impulse.
struct ImpactSolution {
  Eigen::Vector4d qd_after;
  double rear_impulse = 0.0;    ///< N s, normal impulse on each wheel (0 if not closed)
  double front_impulse = 0.0;
  double stop_impulse = 0.0;
  double rear_vertical_velocity = 0.0;   ///< after, m/s (for open contacts)
  double front_vertical_velocity = 0.0;
  double drive_work = 0.0;      ///< J, work of the drive's horizontal impulse (motor holding speed)
  double drive_impulse = 0.0;   ///< N s, that impulse
  Eigen::Vector4d drive_direction = Eigen::Vector4d::Zero();  ///< its generalised direction
  bool ok = true;
};
ImpactSolution SolveImpact(const RigidModel& model, const Phase& after, Pivot pivot, const double* y,
                           int drive_wheel);

}  // namespace stepsynth
