// A phase of the hybrid automaton: which wheels touch which surface, and
// whether the slider rests against an end stop.
#pragma once

#include <cstring>
#include <string>
#include <type_traits>

namespace stepsynth {

/// kCorner: the wheel rests or rolls on the step's corner point, the contact
/// normal through its centre; kFace: it presses against the riser face
/// (centre below the corner's height), a horizontal normal (docs/model.md, 9);
/// kFoot: it is wedged in the step's foot, touching the ground and the riser
/// face at once, its axle held at (riser - r, r) by the two unilateral
/// contacts (core/model/foot_contact.hpp, docs/model.md section 9).
enum class Surface { kNone, kGround, kTop, kCorner, kFace, kFoot };
/// kStuck: held on the rail by its static friction (simulation.rail_friction_model =
/// "coulomb" only): fixed like a locked slider while the holding force stays
/// within mu |N|; unlike a stop or the lock it holds no impulse (impacts act
/// on it as on a free slider, as the smoothed friction does).
enum class SliderState { kFree, kAtRearStop, kAtFrontStop, kLocked, kStuck };
/// Direction of a free slider's rail friction: kSmoothed, the sign smoothed
/// by tanh(delta' / friction_smoothing) (rail_friction_model = "smooth"); kForward
/// (delta' > 0) or kBackward (delta' < 0), the exact Coulomb friction's sign
/// held by the mode until delta' reaches 0 (rail_friction_model = "coulomb").
enum class RailSlide { kSmoothed, kForward, kBackward };

/// A stop or the lock: a constraint that also takes impulses.
inline bool HeldByStopOrLock(SliderState s) {
  return s == SliderState::kAtRearStop || s == SliderState::kAtFrontStop || s == SliderState::kLocked;
}
/// Which driven wheel, if any, is held in a zero-load sliding contact.
enum class Skid { kNone, kRear, kFront };
/// Tyre slip of the driven wheels in contact (robot.traction = "slip"): the
/// drive spins the rims at the commanded speed and the tyres pass only the
/// sliding friction mu N, against the slip. kForward: the axles move faster
/// than the rims (friction pulls back); kBackward: slower (wheelspin).
enum class Slip { kNone, kForward, kBackward };
/// The drive's motor at its torque limit (drivetrain with a stall torque or a
/// current limit, core/model/drivetrain.hpp): the profile needs more torque
/// than the motors give at the wheels' speed, so the driven axle is no
/// longer prescribed; the motors pass their limit torque (kForward: the most
/// forward torque, kBackward: the most braking torque) until the profile is
/// achievable again. Only on flat contacts (ground, top) without skid or slip.
enum class Saturation { kNone, kForward, kBackward };
/// Tangential state of the wheel on the step's corner or face: rolling
/// without slip, or sliding with its contact point moving forward (over the
/// corner / up the face) or backward relative to the step; friction mu N
/// then acts against the slip.
enum class CornerSlip { kStick, kSlideForward, kSlideBackward };
/// A wheel whose tyre is pressed against the step's corner by the finite
/// force of simulation.corner_landing = "compliant" (core/model/compliant_corner.hpp):
/// for the contact solve that wheel is in the air (its surface is kNone), the
/// tyre's force a known generalised force.
enum class CompliantCorner { kNone, kRear, kFront };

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
  /// Only meaningful while a wheel is on the corner, the face or the foot. In
  /// the foot (axles at rest) it is the sign of the rims' speed: kSlideBackward
  /// while the rims turn forward (friction +mu N along every driven contact's
  /// tangent), kSlideForward while they turn backward, kStick with the rims at
  /// rest or no driven wheel touching (no tangential force).
  CornerSlip corner_slip = CornerSlip::kStick;
  /// Only meaningful for a free slider.
  RailSlide rail = RailSlide::kSmoothed;
  Saturation saturation = Saturation::kNone;
  CompliantCorner compliant = CompliantCorner::kNone;

  bool RearTouches() const { return rear != Surface::kNone; }
  bool FrontTouches() const { return front != Surface::kNone; }
  int ContactCount() const { return RearTouches() + FrontTouches(); }
  /// The wheel on the step's corner, face or foot (0 rear, 1 front), or -1.
  int StepContactWheel() const {
    if (rear == Surface::kCorner || rear == Surface::kFace || rear == Surface::kFoot) return 0;
    if (front == Surface::kCorner || front == Surface::kFace || front == Surface::kFoot) return 1;
    return -1;
  }
  /// The wheel whose tyre is on the corner under the compliant force (0 rear, 1 front), or -1.
  int CompliantWheel() const {
    return compliant == CompliantCorner::kRear ? 0 : compliant == CompliantCorner::kFront ? 1 : -1;
  }
  /// The wheel wedged in the step's foot (0 rear, 1 front), or -1.
  int FootWheel() const {
    if (rear == Surface::kFoot) return 0;
    if (front == Surface::kFoot) return 1;
    return -1;
  }
  /// Field by field, in one comparison of the bytes: the memos of the hot
  /// path (core/model/dynamics_cache.hpp, phase_dynamics.cpp) compare phases
  /// at every call, and a phase is ten ints with no padding.
  bool operator==(const Phase& other) const { return std::memcmp(this, &other, sizeof(Phase)) == 0; }

  /// MODEL.md's names: BOTH_DOWN, REAR_PIVOT, STRADDLE, FRONT_PIVOT, AIRBORNE,
  /// TOP; a wheel on the step's corner or face names it (REAR_CORNER+FRONT_TOP,
  /// REAR_GROUND+FRONT_CORNER, REAR_CORNER, ...); with a suffix for the slider at a stop ("+REAR_STOP") or a skid.
  std::string Name() const;
  /// The contact part only (no slider suffix).
  std::string ContactName() const;
};

static_assert(std::has_unique_object_representations_v<Phase>,
              "Phase::operator== compares bytes: every field must be an int-sized enum, no padding");

}  // namespace stepsynth
