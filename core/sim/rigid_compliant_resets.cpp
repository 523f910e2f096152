// The resets of the compliant corner landing (simulation.corner_landing =
// "compliant"; the guards' entries in rigid_guards.cpp, the force in
// core/model/compliant_corner.hpp; docs/model.md section 9, "A compliant
// corner landing"): the tyre's contact begins where the plastic impact would
// have been, and ends when the tyre leaves the corner, rolls over onto the
// top or drops to the riser face, handing over to the rigid model's own
// handling there.
#include <fmt/format.h>

#include "core/model/compliant_corner.hpp"
#include "core/model/corner_phase.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {

CompliantCorner CompliantOf(int wheel) { return wheel == kRearWheel ? CompliantCorner::kRear : CompliantCorner::kFront; }

}  // namespace

/// A wheel in the air meeting the corner, with no other wheel on the step or
/// under the compliant force: no impulse; the tyre's force takes over. Its
/// clearance is the touch margin, as for the impact (the same reading).
bool RigidRun::BeginCompliantLanding(double t, StateVector& y, int wheel) {
  const Phase before = state_.mode.phase;
  if (!model_.compliant_tyre.on || SurfaceOf(before, wheel) != Surface::kNone || before.StepContactWheel() >= 0 ||
      before.compliant != CompliantCorner::kNone)
    return false;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const WheelKinematics& k = wheel == kRearWheel ? wh.rear : wh.front;
  state_.tracker.Clearance(wheel, model_.step.TouchMargin(k.x, k.z, k.vx, k.vz));
  Phase p = before;
  p.compliant = CompliantOf(wheel);
  SetMode(y, Mode{p, state_.mode.pivot});
  // The tyre's force jumps from 0 to B times the approach speed at the touch
  // (its damper): the other wheels' loads jump with it, and a wheel whose
  // load it would make negative leaves its surface now.
  SelectConsistentMode(y, state_.mode.phase, -1, true);
  log_.Event(t, EventKind::kLandingCorner, SideOf(wheel), before, state_.mode.phase, 0.0);
  return true;
}

int RigidRun::EndCompliantContact(StateVector& y) {
  const int w = state_.mode.phase.CompliantWheel();
  if (w < 0) return -1;
  Phase p = state_.mode.phase;
  p.compliant = CompliantCorner::kNone;
  SetMode(y, Mode{p, state_.mode.pivot});
  return w;
}

/// The tyre's gap rose back to 0: the wheel leaves the corner and flies on.
/// It is put on the corner's circle exactly (positions only, the located root
/// is a hair inside), so that its step guard starts at +slack and a return
/// onto the corner is seen.
ResetResult RigidRun::ReleaseCompliantCorner(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = EndCompliantContact(y);
  if (w < 0) return ResetResult::kPass;
  // The force is continuous here (0 at pen = 0 while separating), so are the
  // loads; the choice only guards against round-off at the root.
  SelectConsistentMode(y, state_.mode.phase, -1, true);
  Phase on_corner = state_.mode.phase;
  SurfaceOf(on_corner, w) = Surface::kCorner;
  PlaceReleasedWheel(y, w, on_corner);
  log_.Event(t, EventKind::kCornerRelease, SideOf(w), before, state_.mode.phase, 0.0);
  return ResetResult::kHandledRestart;
}

/// The centre reached the riser line with the tyre still pressed in: the
/// wheel is over the top. The rigid model's landing on the top takes over, a
/// plastic impact on the normal velocity the wheel still has into the top,
/// with the tyre's remaining penetration projected out (SetMode).
ResetResult RigidRun::CompliantOntoTop(double t, StateVector& y, int) {
  const int w = EndCompliantContact(y);
  if (w < 0) return ResetResult::kPass;
  // As MeetStep's landing on the top (rigid_resets.cpp).
  return Land(t, y, w, Surface::kTop, EventKind::kLandingTop) ? ResetResult::kHandledRestart : ResetResult::kHandled;
}

/// The centre came down to the corner's height: the tyre now meets the riser
/// face. The rigid model's landing on the face takes over (an impact on the
/// normal velocity into the face); a face landing that does not send the
/// wheel up the face blocks it, as a wheel meeting the face from the air.
ResetResult RigidRun::CompliantOntoFace(double t, StateVector& y, int) {
  const int w = EndCompliantContact(y);
  if (w < 0) return ResetResult::kPass;
  if (LandOnStepReset(t, y, w, Surface::kFace)) return ResetResult::kHandledRestart;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const WheelKinematics& k = w == kRearWheel ? wh.rear : wh.front;
  log_.Event(t, EventKind::kBlocked, SideOf(w), state_.mode.phase, state_.mode.phase);
  state_.tracker.Clearance(w, model_.step.TouchMargin(k.x, k.z, k.vx, k.vz));
  log_.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
                 fmt::format("{} wheel's tyre slid off the step's corner onto the riser at x = {:.4f} m",
                             WheelName(w), k.x));
  return ResetResult::kHandled;  // the run ends (as MeetStep's blocked wheel)
}

}  // namespace stepsynth
