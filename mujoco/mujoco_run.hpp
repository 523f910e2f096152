// Runs an exported scenario in MuJoCo and reads the run the way stepsynth
// reads its own: an Outcome, the climb's event times, pitch peaks and the
// clearance margins. What MuJoCo does is reported, never tuned to agree.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "mujoco/mjcf_export.hpp"

namespace stepsynth::mujoco {

/// The first time of each stage of a climb (unset: it did not happen).
struct ClimbEventTimes {
  std::optional<double> front_liftoff_s;  ///< front tyre leaves the ground
  std::optional<double> front_on_top_s;   ///< front tyre first touches the step top (or its corner from above)
  std::optional<double> rear_liftoff_s;   ///< rear tyre leaves the ground
  std::optional<double> rear_on_top_s;    ///< rear tyre first touches the step top (or its corner from above)
};

/// Which "at rest" a MuJoCo run's `climbed` needs (docs/physics-crosscheck.md,
/// "How a MuJoCo run is read").
enum class MujocoRestTest {
  /// The rigid model's test (core/model/rest_criterion.hpp, CheckAtRest) with
  /// the scenario's simulation.rest_* thresholds: |theta|, |theta_dot|,
  /// |delta_dot| and the slider's swing about its equilibrium. The default:
  /// the two engines then call the same state at rest.
  kScenario,
  /// The reader's own looser thresholds below (rest_theta_rad and the
  /// others), no swing condition: the test of the rounds before issue 26.
  kLoose,
};

/// How a MuJoCo run is read. Defaults are those docs/physics-crosscheck.md used.
struct MujocoRunOptions {
  MjcfOptions mjcf;
  /// A tyre touches a surface while its normal force exceeds this share of (M + m) g.
  double contact_force_fraction = 0.01;
  /// Lift-off: no contact for at least this long (soft contacts chatter), s.
  double liftoff_hold_s = 0.003;
  MujocoRestTest rest_test = MujocoRestTest::kScenario;
  /// With rest_test = kLoose, "at rest": |theta|, |theta_dot| and |delta_dot| below these.
  double rest_theta_rad = 2.0 * 3.14159265358979323846 / 180.0;
  double rest_theta_dot_radps = 0.2;
  double rest_delta_dot_mps = 0.05;
  /// An axle is on the top when its height is within this of H + r, m.
  double on_top_tolerance_m = 0.005;
  double sample_rate_hz = 200.0;   ///< trajectory samples kept, Hz
  /// A diagnostic, off by default: record every step at which a tyre touches
  /// the step box (any force) with its centre before the riser line (on the
  /// corner or the face, not the top), and the steps up to
  /// contact_log_tail_s after the last such contact (MujocoRun::contact_log).
  bool contact_log = false;
  double contact_log_tail_s = 0.02;  ///< s
};

/// One MuJoCo step of the contact log (MujocoRunOptions::contact_log): the
/// base's generalised velocities and, per tyre, the step box's force on it
/// (world frame, summed over its contacts with the box), the floor's normal
/// force and the deepest sinkage into the box. SI units.
struct ContactLogSample {
  double t_s;
  double x_m, z_m, theta_rad;            ///< rear axle, pitch
  double x_dot_mps, z_dot_mps, theta_dot_radps, delta_dot_mps;
  double rear_spin_radps, front_spin_radps;  ///< hinge speeds relative to the body
  double rear_step_fx_n, rear_step_fz_n, rear_floor_n, rear_step_penetration_m;
  double front_step_fx_n, front_step_fz_n, front_floor_n, front_step_penetration_m;
};

struct MujocoSample {
  double t_s, x_m, z_m, theta_rad, theta_dot_radps, delta_m, delta_dot_mps, speed_mps;
};

struct MujocoRun {
  Outcome outcome = Outcome::kTimeout;
  std::string message;          ///< why, in words
  double end_time_s = 0.0;
  ClimbEventTimes events;
  Peaks peaks;                  ///< theta and delta extremes; friction_required_max over driven tyres in contact
  Margins margins;              ///< clearances as stepsynth defines them (StepGeometry::Clearance); traction from friction_required_max
  long steps = 0;               ///< MuJoCo steps taken
  double wall_time_s = 0.0;
  int warnings = 0;             ///< MuJoCo's warning counters, summed (0: a clean run)
  std::string warning_summary;
  TyreContact rear_contact, front_contact;
  double drive_gain = 0.0;
  std::vector<MujocoSample> trajectory;
  std::vector<ContactLogSample> contact_log;  ///< empty unless MujocoRunOptions::contact_log
};

/// Exports the scenario (ExportMjcf) and runs it for simulation.duration.
/// Throws as ExportMjcf does; a run that goes bad (NaN, MuJoCo warnings that
/// stop it) is Outcome::kSolverFailure with the warnings in the message.
MujocoRun RunMujoco(const Scenario& scenario, const MujocoRunOptions& options = {});

}  // namespace stepsynth::mujoco
