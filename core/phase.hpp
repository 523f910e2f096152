// A phase of the hybrid automaton: which wheels touch which surface, and
// whether the slider rests against an end stop.
#pragma once

#include <string>

namespace stepsynth {

enum class Surface { kNone, kGround, kTop };
enum class SliderState { kFree, kAtRearStop, kAtFrontStop, kLocked };
/// Which driven wheel, if any, is held in a zero-load sliding contact.
enum class Skid { kNone, kRear, kFront };
/// Tyre slip of the driven wheels in contact (robot.traction = "slip"): the
/// drive spins the rims at the commanded speed and the tyres pass only the
/// sliding friction mu N, against the slip. kForward: the axles move faster
/// than the rims (friction pulls back); kBackward: slower (wheelspin).
enum class Slip { kNone, kForward, kBackward };

struct Phase {
  Surface rear = Surface::kGround;
  Surface front = Surface::kGround;
  SliderState slider = SliderState::kFree;
  /// Zero-load contact of the only driven wheel (a Filippov sliding mode): the
  /// wheel keeps touching at zero load and its drive passes only the force
  /// that keeps it there, instead of the profile's. Resolves the rear-drive
  /// braking trap of MODEL.md (and the front-drive wheelie one); see
  /// docs/model.md.
  Skid skid = Skid::kNone;
  Slip slip = Slip::kNone;

  bool RearTouches() const { return rear != Surface::kNone; }
  bool FrontTouches() const { return front != Surface::kNone; }
  int ContactCount() const { return RearTouches() + FrontTouches(); }
  bool operator==(const Phase&) const = default;

  /// MODEL.md's names: BOTH_DOWN, REAR_PIVOT, STRADDLE, FRONT_PIVOT, AIRBORNE,
  /// TOP; with a suffix for the slider at a stop ("+REAR_STOP") or a skid.
  std::string Name() const;
  /// The contact part only (no slider suffix).
  std::string ContactName() const;
};

}  // namespace stepsynth
