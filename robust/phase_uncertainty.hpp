// profile.knot_time and profile.knot_level on a phased drive profile
// (profile.phases, issue 12): the scatter a knot profile gets, in the phases'
// terms (docs/robustness.md).
//  - knot_level: the phases' level knots, taken in phase order as one
//    sequence, form plateaus (consecutive knots of equal level), each
//    scattered independently as a knot profile's plateaus are. A plateau that
//    runs on into the next phase's opening ramp (brake = [[0, a], ["1 ms", -a]]
//    after a phase at a) is one parameter, so the ramp stays continuous. It is
//    named after the phase it begins in: profile.knot_level[NAME], that phase's
//    further plateaus [NAME.1], [NAME.2], ...
//  - knot_time: every clock-timed switch: a phase's `elapsed` duration
//    (profile.knot_time[NAME]), its time-out ([NAME.timeout]) and a switch
//    inside its level, knots closer than knot_group moving together
//    ([NAME.g], g counting the phase's switches from 0, its start, which is
//    not jittered). A duration's jitter moves every later switch with it (a
//    phase timer that runs late delays what follows); durations and time-outs
//    stay > 0 (1 us at least).
// A sensed trigger's instant is not a knot time: its scatter is trigger.noise
// and trigger.delay (robust/uncertainty.hpp).
#pragma once

#include <string>
#include <vector>

#include "core/scenario/drive_phases.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// One parameter a phased profile offers a knot target.
struct PhaseSlot {
  std::string label;                  ///< the name's index: "brake", "brake.timeout", "brake.1"
  int phase = -1;                     ///< index in profile.phases of the phase it is named after
  PhaseTime time = PhaseTime::kNone;  ///< knot_time slots: which time
  std::vector<PhaseKnot> knots;       ///< level knots it moves (a plateau, or a switch inside a level)
};

/// The knot_time slots, in phase order (a phase's inner switches, then its
/// duration, then its time-out). `knot_group_s`: knots closer than this form one switch.
std::vector<PhaseSlot> PhaseTimeSlots(const std::vector<DrivePhase>& phases, double knot_group_s);

/// The knot_level slots (plateaus), in phase order. `skip_zero_levels`: leave
/// out plateaus at a = 0 (fraction mode, where they would not move).
std::vector<PhaseSlot> PhaseLevelSlots(const std::vector<DrivePhase>& phases, bool skip_zero_levels);

/// True for a knot_time / knot_level parameter of a phased profile.
bool IsPhaseKnotParameter(const Parameter& p);

/// The parameter's value in `s` (SI): a plateau's level (m/s^2), a duration,
/// a time-out or a switch's first knot time in its phase (s). Throws
/// std::invalid_argument if `s`'s phases lack what the parameter moves.
double PhaseKnotNominal(const Parameter& p, const Scenario& s);

/// The applied value of a draw already combined with the nominal: durations
/// and time-outs kept > 0.
double KeepPhaseTimePhysical(const Parameter& p, double value);

/// Collects one sample's changes to the phases' levels and writes them back
/// at the end (an AccelerationProfile is immutable and needs ordered knots).
class PhaseKnotEdits {
 public:
  /// Sets parameter `p` to `value` in `out` (a copy of `nominal`): a plateau's
  /// knots to the level, a switch's knots shifted rigidly, a duration or a
  /// time-out written at once.
  void Apply(const Parameter& p, const Scenario& nominal, double value, Scenario& out);
  /// Rebuilds the edited levels in `out`, their knots kept strictly
  /// increasing (1 us apart) when a jitter would reorder them.
  void Finish(Scenario& out);

 private:
  std::vector<AccelerationProfile::Knot>& Level(const Scenario& out, int phase);
  std::vector<std::vector<AccelerationProfile::Knot>> levels_;  ///< per phase; empty = untouched
  std::vector<bool> touched_;
};

}  // namespace stepsynth::robust
