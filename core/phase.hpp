// A phase of the hybrid automaton: which wheels touch which surface, and
// whether the slider rests against an end stop.
#pragma once

#include <string>

namespace stepsynth {

enum class Surface { kNone, kGround, kTop };
enum class SliderState { kFree, kAtRearStop, kAtFrontStop, kLocked };

struct Phase {
  Surface rear = Surface::kGround;
  Surface front = Surface::kGround;
  SliderState slider = SliderState::kFree;
  /// Rear-drive zero-load contact (Filippov sliding mode): the rear wheel keeps
  /// touching at zero load and its drive passes only the force that keeps it
  /// there. See docs/model.md, "the rear-drive braking trap".
  bool rear_skid = false;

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
