// The mutable state of one rigid-model run (MuJoCo's mjData beside the
// immutable RigidModel, its mjModel): time, state vector with named
// coordinates, mode, flags and counters. Everything the step and event
// functions of rigid_run.hpp read and write, and nothing else.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/corner_phase.hpp"
#include "core/model/phase.hpp"
#include "core/model/rest_criterion.hpp"
#include "core/model/rigid_model.hpp"
#include "core/scenario/drive_phases.hpp"
#include "core/sim/run_tracker.hpp"

namespace stepsynth {

/// Indices into the rigid model's StateVector (rigid_model.hpp).
enum StateIndex : int {
  kIx = 0, kIz, kItheta, kIdelta,            // q: pivot axle X, Z (m), theta (rad), delta (m)
  kIxDot, kIzDot, kIthetaDot, kIdeltaDot,    // dq/dt
  kIdriveWork, kIdissipated,                 // J, integrated
};

enum Wheel : int { kRearWheel = 0, kFrontWheel = 1 };
inline Side SideOf(int wheel) { return wheel == kRearWheel ? Side::kRear : Side::kFront; }
inline const char* WheelName(int wheel) { return wheel == kRearWheel ? "rear" : "front"; }
inline Surface& SurfaceOf(Phase& p, int wheel) { return wheel == kRearWheel ? p.rear : p.front; }
inline Surface SurfaceOf(const Phase& p, int wheel) { return wheel == kRearWheel ? p.rear : p.front; }

/// Which contacts hold, and in which frame the coordinates are.
struct Mode {
  Phase phase;
  Pivot pivot = Pivot::kRear;
};

struct SimState {
  double t = 0.0;              ///< s
  StateVector y{};             ///< see StateIndex
  Mode mode;

  bool held = false;           ///< the brake holds the driven axle at rest
  bool finished = false;       ///< terminal: nothing more to record
  bool stopped = false;        ///< reached the end of the run (duration or settle time)
  std::optional<double> top_time;   ///< first time both wheels stood on the top
  std::optional<double> rest_since; ///< start of the current at-rest interval on the top (rest_criterion.hpp)
  std::optional<RestQuery> rest_unmet;  ///< the last rest check that failed (its words: CheckAtRest)
  std::optional<double> halt_since; ///< start of the current interval halted before the step (RigidRun::HaltedBeforeStep)
  std::optional<double> wedge_rest_since; ///< start of the current interval wedged in the step's foot at rest (RigidRun::CheckWedgedAtRest)
  bool rear_rose_above_top = false; ///< rear wheel bottom above the step top during a pop-up

  RimSpeed step_rim;           ///< rim speed of a driven wheel sliding on the step (core/model/corner_phase.hpp)
  RimSpeed slip_rim;           ///< the drive's rim speed reference, robot.traction = "slip" (core/model/tyre_slip.hpp)
  RunTracker tracker;          ///< peaks, clearance and travel minima
  double friction_max = 0.0;   ///< peak friction requirement (capped)
  double impact_loss = 0.0;    ///< J, energy removed by impacts so far
  DriveProgress drive;         ///< phased profile (profile.phases): current phase, armed trigger
  /// (t, friction required) at each guard evaluation since the last accepted
  /// step: the integrators evaluate the guards past a root too (the end of
  /// the step in which they locate it); those states are the old phase
  /// continued beyond its event, not the robot's, and must not set the peak
  /// (RigidRun::CommitFriction keeps those up to the accepted time).
  std::vector<std::pair<double, double>> friction_seen;
  /// The same for the motors' torque headroom (N m, drivetrain torque limit
  /// only; core/model/drivetrain.hpp), and its least value over the run.
  std::vector<std::pair<double, double>> torque_seen;
  double torque_headroom_min = std::numeric_limits<double>::infinity();
  /// What the motors do at each guard evaluation since the last accepted
  /// step (as friction_seen): t, each axle's drive torque at the wheel (N m)
  /// and wheel speed relative to the body (rad/s); Result::peaks keeps the largest.
  struct DriveSeen {
    double t, rear_torque, front_torque, rear_speed, front_speed;
  };
  std::vector<DriveSeen> drive_seen;

  double x() const { return y[kIx]; }
  double z() const { return y[kIz]; }
  double theta() const { return y[kItheta]; }
  double delta() const { return y[kIdelta]; }
  double x_dot() const { return y[kIxDot]; }
  double theta_dot() const { return y[kIthetaDot]; }
  double delta_dot() const { return y[kIdeltaDot]; }
};

}  // namespace stepsynth
