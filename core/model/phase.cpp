#include "core/model/phase.hpp"

namespace stepsynth {

namespace {
const char* SurfaceName(Surface s) {
  switch (s) {
    case Surface::kNone: return "AIR";
    case Surface::kGround: return "GROUND";
    case Surface::kTop: return "TOP";
    case Surface::kCorner: return "CORNER";
    case Surface::kFace: return "FACE";
    case Surface::kFoot: return "FOOT";
  }
  return "?";
}
}  // namespace

std::string Phase::ContactName() const {
  if (StepContactWheel() >= 0) {
    // ON_CORNER (MODEL.md): name both wheels' surfaces; a wheel in the air is left out.
    std::string name;
    if (RearTouches()) name += std::string("REAR_") + SurfaceName(rear);
    if (FrontTouches()) name += std::string(name.empty() ? "" : "+") + "FRONT_" + SurfaceName(front);
    return name;
  }
  if (RearTouches() && FrontTouches()) {
    if (rear == Surface::kTop && front == Surface::kTop) return "TOP";
    if (rear == Surface::kGround && front == Surface::kTop) return "STRADDLE";
    if (rear == Surface::kGround && front == Surface::kGround) return "BOTH_DOWN";
    return "INVALID";  // rear on top with front on the ground: cannot happen on a step up
  }
  if (RearTouches()) return "REAR_PIVOT";
  if (FrontTouches()) return "FRONT_PIVOT";
  return "AIRBORNE";
}

std::string Phase::Name() const {
  std::string name = ContactName();
  if (slider == SliderState::kAtRearStop) name += "+REAR_STOP";
  if (slider == SliderState::kAtFrontStop) name += "+FRONT_STOP";
  if (slider == SliderState::kStuck) name += "+SLIDER_STUCK";
  if (skid == Skid::kRear) name += "+REAR_SKID";
  if (skid == Skid::kFront) name += "+FRONT_SKID";
  if (slip == Slip::kForward) name += "+SLIP_FORWARD";
  if (slip == Slip::kBackward) name += "+SLIP_BACKWARD";
  if (saturation == Saturation::kForward) name += "+MOTOR_MAX";
  if (saturation == Saturation::kBackward) name += "+MOTOR_MIN";
  if (StepContactWheel() >= 0 && corner_slip == CornerSlip::kSlideForward) name += "+SLIDE_FWD";
  if (StepContactWheel() >= 0 && corner_slip == CornerSlip::kSlideBackward) name += "+SLIDE_BACK";
  if (compliant == CompliantCorner::kRear) name += "+REAR_TYRE_ON_CORNER";
  if (compliant == CompliantCorner::kFront) name += "+FRONT_TYRE_ON_CORNER";
  return name;
}

}  // namespace stepsynth
