// A drive profile made of phases that end on what the robot senses
// (profile.phases): each phase drives an acceleration level (or a short knot list, times
// relative to the phase start) and ends on a trigger, a time-out, or never
// (the last phase). The simulator side is core/sim/trigger_guards.hpp and
// core/sim/rigid_triggers.cpp; the README's scenario reference has the syntax.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/enum_names.hpp"
#include "core/scenario/profile.hpp"

namespace stepsynth {

/// What a trigger senses. Every continuous kind is a guard of the rigid
/// model's guard table (GuardId::kDriveTrigger), oriented so that it fires
/// on an increasing crossing of zero (see TriggerValue in trigger_guards.hpp).
enum class TriggerKind {
  kElapsed,         ///< time in the phase >= threshold s (an exact stop time, not a root)
  kPitchAbove,      ///< theta rises to threshold rad (theta > 0: front up)
  kPitchBelow,      ///< theta falls to threshold rad
  kPitchRateAbove,  ///< theta' rises to threshold rad/s (0: the pitch rate changes sign to +)
  kPitchRateBelow,  ///< theta' falls to threshold rad/s (0: a pitch peak)
  kRangeBelow,      ///< range sensor: riser x - foremost point of the front wheel falls to threshold m
                    ///< (negative: the front wheel is that far over the riser line)
  kEncoderDistance, ///< horizontal travel of the rear axle since the phase start reaches threshold m
  kFrontTouchdown,  ///< the front wheel lands (ground or step top): a jump in pitch rate for the IMU
  kRearTouchdown,
  kFrontLiftoff,    ///< the front wheel unloads (lift-off or zero-load skid)
  kRearLiftoff,
};
STEPSYNTH_ENUM_NAMES(TriggerKind, "elapsed", "pitch_above", "pitch_below", "pitch_rate_above", "pitch_rate_below",
                     "range_below", "encoder_distance", "front_touchdown", "rear_touchdown", "front_liftoff",
                     "rear_liftoff")
/// True for the kinds sensed from contact events, not from a continuous guard.
bool IsContactTrigger(TriggerKind kind);

/// One trigger: fires when its condition becomes true (on the crossing, found
/// by root finding; if the condition already holds when the phase starts, at
/// the phase start). Conditions are inclusive (theta' <= 0 holds at rest: for
/// "after the wheelie's peak" use a small negative pitch_rate_below). The
/// phase switch follows exactly `delay_s` later. It fires once per phase.
struct Trigger {
  TriggerKind kind = TriggerKind::kElapsed;
  double threshold = 0.0;  ///< SI unit of the kind (s, rad, rad/s, m); unused by contact kinds
  double delay_s = 0.0;    ///< sensing + acting delay: an exact time shift of the switch, >= 0
  /// Standard deviation of the sensing error, in the threshold's unit (contact
  /// kinds: s of timing jitter). Not used by the simulator, which is exact;
  /// stored for the robustness analysis, which perturbs the threshold (or the
  /// delay, for contact kinds) by it.
  double noise = 0.0;
  bool operator==(const Trigger&) const = default;
};

struct DrivePhase {
  std::string name;                ///< unique, non-empty: the trigger events carry it
  AccelerationProfile level;       ///< a(t - phase start), m/s^2; one knot for a constant level
  std::optional<Trigger> until;    ///< what ends the phase (none: only the time-out, or never)
  double timeout_s = std::numeric_limits<double>::infinity();  ///< safe fallback, s after the phase start
  bool operator==(const DrivePhase&) const = default;
  bool Ends() const { return until.has_value() || timeout_s < std::numeric_limits<double>::infinity(); }
};

/// One problem of a phase list: the key (`profile.phases[i].<field>`) and a
/// message naming the value and the allowed range.
struct DrivePhaseError {
  std::string key;
  std::string message;
};
/// Every problem, in order (empty: valid): names unique and non-empty,
/// levels given, thresholds and delays finite (delays and noise >= 0, elapsed
/// and encoder distance > 0), time-outs > 0, and the last phase open-ended
/// (no trigger, no time-out: it drives to the end of the run).
std::vector<DrivePhaseError> CheckDrivePhases(const std::vector<DrivePhase>& phases);

/// The run-time progress through the phases (part of SimState).
struct DriveProgress {
  const std::vector<DrivePhase>* phases = nullptr;  ///< the scenario's, or null
  int index = 0;                    ///< current phase
  double start_t = 0.0;             ///< s, when it began
  double start_x = 0.0;             ///< m, rear axle x then (encoder trigger)
  bool armed = false;               ///< a continuous/contact trigger is waiting
  std::optional<double> switch_at;  ///< s: the trigger fired; switch then (crossing + delay)
  bool needs_restart = false;       ///< a trigger fired inside a reset: the stop times changed

  bool Active() const { return phases != nullptr && !phases->empty(); }
  const DrivePhase& Current() const { return (*phases)[index]; }
  /// Planned drive a(t) of the current phase (m/s^2).
  double Acceleration(double t) const { return Current().level.Acceleration(t - start_t); }
  /// The next time > t at which the drive changes without a root: the pending
  /// switch, the time-out, a knot of the current level. Infinity if none.
  double NextStop(double t) const;
  /// True if the current or a later phase drives forward (a > 0 somewhere).
  bool DrivesAheadFrom() const;
  /// True if no acceleration is commanded at t or after: the current level is
  /// 0 from t on and every later phase's level is 0 (rest criterion).
  bool FinishedAt(double t) const;
};

}  // namespace stepsynth
