#include "core/phase.hpp"

namespace stepsynth {

std::string Phase::ContactName() const {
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
  if (skid == Skid::kRear) name += "+REAR_SKID";
  if (skid == Skid::kFront) name += "+FRONT_SKID";
  if (slip == Slip::kForward) name += "+SLIP_FORWARD";
  if (slip == Slip::kBackward) name += "+SLIP_BACKWARD";
  return name;
}

}  // namespace stepsynth
