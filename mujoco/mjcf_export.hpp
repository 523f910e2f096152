// A scenario as an MJCF model for MuJoCo 2.2.2: the design (base, wheels,
// slider on its rail), the floor and the step, near-rigid tyre contacts and the
// drive's velocity actuators. docs/physics-crosscheck.md explains the model.
//
// Planar slice: the base moves on slide-x, slide-z (and a free slide-y that
// nothing loads, see the exporter) and a pitch hinge whose
// axis is -y, so that its joint angle is stepsynth's theta (front up > 0) and
// the base body's origin is the rear axle (the body frame of MODEL.md). The
// wheels are spheres of radius r on spin hinges (a sphere in the x-z plane
// meets the floor, the step top, its corner and its riser as a disk does).
#pragma once

#include <string>

#include "core/scenario/scenario.hpp"

namespace stepsynth::mujoco {

/// Names in the exported model (the runner finds its objects by them).
namespace names {
inline constexpr const char* kBase = "base";
inline constexpr const char* kJointX = "x";
inline constexpr const char* kJointZ = "z";
inline constexpr const char* kJointY = "y";
inline constexpr const char* kJointPitch = "pitch";
inline constexpr const char* kJointRearSpin = "rear_spin";
inline constexpr const char* kJointFrontSpin = "front_spin";
inline constexpr const char* kJointSlider = "slider";
inline constexpr const char* kRearTyre = "rear_tyre";
inline constexpr const char* kFrontTyre = "front_tyre";
inline constexpr const char* kFloor = "floor";
inline constexpr const char* kStep = "step";
inline constexpr const char* kRearDrive = "rear_drive";
inline constexpr const char* kFrontDrive = "front_drive";
inline constexpr const char* kInitialKey = "initial";
}  // namespace names

/// How the MuJoCo model approximates the rigid one. Every default is what
/// docs/physics-crosscheck.md measured with.
struct MjcfOptions {
  double tyre_stiffness_npm = 1e5;      ///< K of each tyre's normal contact, N/m (near-rigid)
  double tyre_damping_ratio = 1.0;      ///< tyre damping / critical 2 sqrt(K m_eff), m_eff from efc_diagApprox
  double contact_impedance = 0.01;      ///< solimp d: small, so the contact is a penalty spring-damper (0.001 was unstable)
  double timestep_s = 1e-4;             ///< MuJoCo's step, s (implicit integrator)
  int noslip_iterations = 20;           ///< rigid (not viscous) friction of soft contacts
  /// Frictional-to-normal impedance ratio. The friction rows' reference is
  /// -B v_t scaled up by 1 / d; a tyre is light tangentially (its wheel spins
  /// freely), where the solver follows that reference and an explicit step
  /// goes unstable. A small ratio softens the friction rows (R / impratio)
  /// so it stays stable; noslip then makes the friction rigid again.
  double impratio = 0.01;
  /// Velocity loop of each driven wheel: kv = (M + m) r^2 / (n_driven * this), s.
  /// A scenario that declares its drive's servo (drivetrain.servo_time_constant)
  /// overrides it: both engines then model that drive (DriveTimeConstant).
  double drive_time_constant_s = 0.005;
  /// Share of the ideal drive's acceleration fed forward into each velocity
  /// servo's command (0: none, the default; 1: full). A pure velocity loop
  /// lags a ramp: at a constant acceleration a its hinge speed trails the
  /// command by a tau / r (tau = drive_time_constant). Leading the command by
  /// a tau / r makes the servo's force kv (v_ref / r - omega) + (M + m) r a /
  /// n_driven on flat ground: the ideal drive's torque plus a feedback.
  /// Measured on the agreement benchmark's 192 border designs (issue 26,
  /// docs/physics-crosscheck.md "What makes the engines differ"): it moves 14
  /// MuJoCo verdicts, leaves the agreement at 51.6 % and the climb-margin
  /// difference at 3.6 against 3.9 mm; the servo's stiffness, not its lag, is
  /// what the margins differ by. So it stays off: an experiment's switch.
  double drive_feedforward = 0.0;
  double wheel_mass_fraction = 0.005;   ///< each wheel's share of M (taken out of the base: totals kept)
  /// Least length of the step's top, m: the export makes it longer when the
  /// drive can take the robot further within simulation.duration.
  double step_length_m = 50.0;
  /// Drop-test fixture (thesis Table 3.1): the rear axle pinned in the air at
  /// z = 1 m, only the pitch hinge and the slider free.
  bool pin_rear_axle = false;

  /// False with a message naming the option and its allowed range.
  bool IsValid(std::string* error) const;
};

/// The contact constants written for one tyre (both of its pairs).
struct TyreContact {
  double diag_approx = 0.0;   ///< efc_diagApprox of its floor contact's normal row at t = 0, 1/kg
  double stiffness_npm = 0.0; ///< K
  double damping_nspm = 0.0;  ///< B
  double solref[2] = {0.0, 0.0};  ///< direct (negative) solref: -(1 - d) diagApprox (K, B)
};

struct MjcfExport {
  std::string xml;            ///< the MJCF document
  TyreContact rear, front;
  double drive_gain = 0.0;    ///< kv of each velocity actuator, N m s/rad
};

/// The motor's largest torque at one wheel, N m (gear ratio times the lesser
/// of the stall torque and the current-limited torque; infinite without a
/// limit): the drive actuators' force range.
double WheelTorqueEnvelope(const Drivetrain& drivetrain);

/// Writes the model for the given tyre contacts (pure; no MuJoCo call).
/// Throws std::invalid_argument for a scenario or options it cannot express.
std::string WriteMjcf(const Scenario& scenario, const MjcfOptions& options, const TyreContact& rear,
                      const TyreContact& front);

/// The full export: validates the scenario and the options, compiles a first
/// model, reads each tyre's efc_diagApprox and writes the final model with
/// solref = -(1 - d) diagApprox (K, B) (the STYLE.md derivation). Throws
/// std::invalid_argument for bad input and std::runtime_error if MuJoCo
/// rejects the model.
MjcfExport ExportMjcf(const Scenario& scenario, const MjcfOptions& options = {});

/// The velocity servo's time constant, s: the scenario's declared drive
/// (drivetrain.servo_time_constant, the same servo the rigid model then
/// has) if set, else options.drive_time_constant_s.
double DriveTimeConstant(const Scenario& scenario, const MjcfOptions& options);

/// kv of each driven wheel's velocity actuator, N m s/rad:
/// (M + m) r^2 / (n_driven DriveTimeConstant).
double DriveGain(const Scenario& scenario, const MjcfOptions& options);

}  // namespace stepsynth::mujoco
