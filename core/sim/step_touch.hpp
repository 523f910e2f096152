// How each wheel crossed the step: clear of it, over its corner, up its riser
// face, or out of the foot where the riser meets the ground. The clearance
// margins say how deep a touch went; this says which kind it was, so that a
// result (and a robust search counting sampled climbs) can tell a clear
// crossing from a graze or a climb over the corner. A pure function of the
// event log.
#pragma once

#include <vector>

#include "core/scenario/enum_names.hpp"
#include "core/sim/result.hpp"

namespace stepsynth {

/// The deepest kind of contact a wheel had with the step's corner, face or
/// foot over a run, in increasing order of depth: kClear (it never touched
/// them: it flew or rolled clear of the corner onto the top, or never got
/// there), kCorner (an impact on the corner, or rolling or sliding on it),
/// kFace (an impact on the riser face, or riding up it), kFoot (wedged between
/// the ground and the riser). The step's top and the ground are not touches.
enum class StepTouch { kClear, kCorner, kFace, kFoot };
STEPSYNTH_ENUM_NAMES(StepTouch, "clear", "corner", "face", "foot")

struct StepTouches {
  StepTouch rear = StepTouch::kClear;
  StepTouch front = StepTouch::kClear;
  /// Neither wheel touched the corner, face or foot.
  bool Clear() const { return rear == StepTouch::kClear && front == StepTouch::kClear; }
};

/// Reads the touches off the phases an event log went through (each event's
/// phase before and after: a wheel whose surface was the corner, face or foot)
/// and off the impacts on the corner and face (a wheel can bounce off the
/// corner at once, leaving no phase with it there).
StepTouches ClassifyStepTouches(const std::vector<Event>& events);

}  // namespace stepsynth
