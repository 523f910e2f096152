#include "core/sim/step_touch.hpp"

#include <algorithm>

namespace stepsynth {

namespace {

StepTouch TouchOfSurface(Surface s) {
  switch (s) {
    case Surface::kCorner: return StepTouch::kCorner;
    case Surface::kFace: return StepTouch::kFace;
    case Surface::kFoot: return StepTouch::kFoot;
    default: return StepTouch::kClear;
  }
}

/// The touch an impact event itself records (its phase after may already be
/// free of the step: a wheel that bounces off the corner).
StepTouch TouchOfImpact(EventKind kind) {
  switch (kind) {
    case EventKind::kLandingCorner: return StepTouch::kCorner;
    case EventKind::kLandingFace: return StepTouch::kFace;
    case EventKind::kWedged: return StepTouch::kFoot;
    default: return StepTouch::kClear;
  }
}

void Deepen(StepTouch& current, StepTouch seen) { current = std::max(current, seen); }

}  // namespace

StepTouches ClassifyStepTouches(const std::vector<Event>& events) {
  StepTouches t;
  for (const Event& e : events) {
    Deepen(t.rear, TouchOfSurface(e.from.rear));
    Deepen(t.rear, TouchOfSurface(e.to.rear));
    Deepen(t.front, TouchOfSurface(e.from.front));
    Deepen(t.front, TouchOfSurface(e.to.front));
    const StepTouch impact = TouchOfImpact(e.kind);
    if (e.side == Side::kRear) Deepen(t.rear, impact);
    if (e.side == Side::kFront) Deepen(t.front, impact);
  }
  return t;
}

}  // namespace stepsynth
