// The hybrid integrator of the rigid model: continuous phases integrated by
// CVODE (or fixed-step Euler, the thesis's method), separated by events found
// by root finding on a fixed set of direction-aware guards, with reset maps at
// impacts and a consistent-contact selection after every event.
#include "core/hybrid_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "core/cvode_integrator.hpp"
#include "core/rigid_model.hpp"
#include "core/thesis_model.hpp"

namespace stepsynth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFrictionCap = 100.0;  // reported when driven wheels carry drive force at zero load

/// The fixed guard set: CVODE keeps one root function per entry; guards that
/// do not apply in the current mode return a constant and never fire.
enum Guard : int {
  kRearLoad,          // load on the rear wheels reaches zero (lift); in a rear skid: driven-phase load back to >= 0
  kFrontLoad,
  kSkidLift,          // in a skid: the skidding wheel would accelerate away once released
  kStopRelease,       // slider at a stop: the stop force would have to pull
  kRearStopHit,       // slider reaches its rear stop
  kFrontStopHit,
  kRearGround,        // rear wheel (not touching) reaches the ground
  kFrontGround,
  kRearStep,          // rear wheel reaches the step block: top face (landing) or riser/corner (blocked)
  kFrontStep,
  kRearEdge,          // rear wheel on the top rolls back past the riser line
  kFrontEdge,
  kTip,               // theta reaches the backward tip limit
  kNose,              // -theta reaches the forward limit
  kStall,             // braking brings the driven axle to rest: the brake holds it
  kThetaExtremum,     // theta' = 0: exact theta peaks
  kDeltaExtremum,     // delta' = 0: exact delta peaks
  kRearClearanceMin,  // local minimum of the rear clearance
  kFrontClearanceMin,
  kRearCross,         // rear wheel centre crosses the riser line
  kFrontCross,
  kGuardCount
};

enum Wheel { kRear = 0, kFront = 1 };
const char* WheelName(int w) { return w == kRear ? "rear" : "front"; }

Surface& SurfaceOf(Phase& p, int w) { return w == kRear ? p.rear : p.front; }
Surface SurfaceOf(const Phase& p, int w) { return w == kRear ? p.rear : p.front; }

struct Mode {
  Phase phase;
  Pivot pivot = Pivot::kRear;
};

Pivot PivotFor(const Phase& phase, Pivot current) {
  if (phase.RearTouches()) return Pivot::kRear;
  if (phase.FrontTouches()) return Pivot::kFront;
  return current;
}

class HybridRun final : public OdeSystem {
 public:
  explicit HybridRun(const Scenario& scenario)
      : sc_(scenario), model_(scenario), profile_(scenario.profile) {}

  Result Execute();

  int Rhs(double t, const double* y, double* ydot) override {
    const Dynamics d = SolveDynamics(model_, mode_.phase, mode_.pivot, DriveAccel(t), y);
    if (!d.ok) return 1;
    for (int i = 0; i < 4; ++i) ydot[i] = y[4 + i];
    for (int i = 0; i < 4; ++i) ydot[4 + i] = d.qdd(i);
    if (mode_.phase.ContactCount() > 0) ydot[1] = ydot[5] = 0.0;
    if (mode_.phase.ContactCount() == 2) ydot[2] = ydot[6] = 0.0;
    if (mode_.phase.slider != SliderState::kFree) ydot[3] = ydot[7] = 0.0;
    ydot[8] = d.drive_power;
    ydot[9] = d.dissipation_power;
    ++rhs_count_;
    return 0;
  }

  int Guards(double t, const double* y, double* g) override {
    EvaluateGuards(t, y, g);
    ++guard_count_;
    return 0;
  }

 private:
  // ---- guards ----------------------------------------------------------
  void EvaluateGuards(double t, const double* y, double* g) const;
  std::vector<int> Directions() const;

  // ---- events ----------------------------------------------------------
  /// Returns true if the mode changed (the integrator must restart).
  bool HandleFired(double t, StateVector& y, const std::vector<int>& fired);
  bool Land(double t, StateVector& y, int wheel, Surface surface, const char* kind);
  bool Lift(double t, StateVector& y, int wheel);
  bool SelectConsistentMode(StateVector& y, const Phase& candidate, int exclude_wheel, bool allow_skid);
  bool LoadsConsistent(const Phase& phase, const Dynamics& d) const;
  int SkidWheel(const Phase& candidate) const;
  int RollingDrivenWheel(const Phase& phase) const;
  /// The profile's acceleration, or 0 while the brake holds the driven axle at rest.
  double DriveAccel(double t) const { return held_ ? 0.0 : profile_.Acceleration(t); }
  /// True if the profile commands a forward acceleration at some time after t.
  bool DriveAheadAfter(double t) const {
    for (const auto& k : profile_.knots())
      if (k.time_s >= t && k.accel_mps2 > 0.0) return true;
    return !profile_.knots().empty() && profile_.knots().back().accel_mps2 > 0.0;
  }
  /// Releases the brake hold when the profile drives forward again or no driven wheel touches.
  void UpdateHold(double t, StateVector& y) {
    if (!held_) return;
    if (profile_.Acceleration(t) > 0.0 || RollingDrivenWheel(mode_.phase) < 0) {
      held_ = false;
      LogEvent(t, "brake_release", mode_.phase.Name(), mode_.phase.Name());
    } else if (mode_.phase.ContactCount() > 0) {
      y[4] = 0.0;
    }
  }
  void SetMode(StateVector& y, const Mode& next);
  void LogEvent(double t, const std::string& kind, const std::string& from, const std::string& to,
                double energy_loss = 0.0);
  void Terminate(Outcome outcome, const std::string& message) {
    if (!finished_) {
      if (!decided_) result_.outcome = outcome, result_.message = message;
      finished_ = true;
    }
  }
  void Decide(Outcome outcome, const std::string& message) {
    if (!decided_) result_.outcome = outcome, result_.message = message, decided_ = true;
  }

  // ---- bookkeeping -----------------------------------------------------
  void Track(double t, const StateVector& y);
  void TakeSamples(double t_from, double t_to, const std::function<void(double, StateVector&)>& at);
  Sample MakeSample(double t, const StateVector& y) const;
  double NextStop(double t) const;
  void Finish(double t, const StateVector& y);

  void RunCvode(StateVector& y);
  void RunEuler(StateVector& y);

  const Scenario& sc_;
  const RigidModel model_;
  const AccelerationProfile& profile_;
  Mode mode_;
  double t_ = 0.0;
  Result result_;
  bool finished_ = false;
  bool decided_ = false;             // outcome fixed (a failure seen), run may continue (ghost)
  bool ghost_[2] = {false, false};   // wheel passing through the step after being blocked
  std::optional<double> top_time_;   // first time both wheels stood on the top
  double next_sample_ = 0.0;
  mutable double friction_max_ = 0.0;  // peak friction requirement, updated by EvaluateGuards
  double clearance_min_[2] = {kInf, kInf};
  double travel_min_ = kInf;
  double impact_loss_ = 0.0;
  bool rear_rose_above_top_ = false;
  bool held_ = false;                 // the brake holds the driven axle at rest  // rear wheel bottom above the step top during a pop-up
  long rhs_count_ = 0, guard_count_ = 0;
  int events_ = 0;
};

// ---------------------------------------------------------------------------
void HybridRun::EvaluateGuards(double t, const double* y, double* g) const {
  for (int i = 0; i < kGuardCount; ++i) g[i] = 1.0;
  const Phase& ph = mode_.phase;
  const double a = DriveAccel(t);
  const BothWheels wheels = ComputeWheels(model_, mode_.pivot, y);
  const WheelKinematics* wk[2] = {&wheels.rear, &wheels.front};
  const StepGeometry& step = model_.step;
  const double r = model_.wheel_radius;

  if (ph.ContactCount() > 0 || ph.slider != SliderState::kFree) {
    const Dynamics d = SolveDynamics(model_, ph, mode_.pivot, a, y);
    // The integrator evaluates the guards at every step's end (and at points
    // inside steps while locating roots): track the friction peak here rather
    // than solving the dynamics once more per step.
    friction_max_ = std::max(friction_max_, std::min(d.friction_required, kFrictionCap));
    if (ph.RearTouches() && ph.skid != Skid::kRear) g[kRearLoad] = d.rear_load;
    if (ph.FrontTouches() && ph.skid != Skid::kFront) g[kFrontLoad] = d.front_load;
    if (ph.slider == SliderState::kAtRearStop) g[kStopRelease] = -d.stop_force;
    if (ph.slider == SliderState::kAtFrontStop) g[kStopRelease] = d.stop_force;
  }
  if (ph.skid != Skid::kNone) {
    const int w = ph.skid == Skid::kRear ? kRear : kFront;
    Phase driven = ph;
    driven.skid = Skid::kNone;
    const Dynamics dd = SolveDynamics(model_, driven, mode_.pivot, a, y);
    g[w == kRear ? kRearLoad : kFrontLoad] = w == kRear ? dd.rear_load : dd.front_load;
    Phase lifted = ph;
    lifted.skid = Skid::kNone;
    SurfaceOf(lifted, w) = Surface::kNone;
    StateVector yl;
    std::copy(y, y + kStateSize, yl.begin());
    const Pivot pl = PivotFor(lifted, mode_.pivot);
    ChangePivot(model_, mode_.pivot, pl, yl.data());
    const Dynamics dl = SolveDynamics(model_, lifted, pl, a, yl.data());
    g[kSkidLift] = w == kRear ? dl.rear_vertical_accel : dl.front_vertical_accel;
  }
  if (ph.slider == SliderState::kFree) {
    g[kRearStopHit] = model_.delta_rear_stop - y[3];
    g[kFrontStopHit] = y[3] - model_.delta_front_stop;
    g[kDeltaExtremum] = y[7];
  }
  for (int w = 0; w < 2; ++w) {
    const Surface s = SurfaceOf(ph, w);
    const WheelKinematics& k = *wk[w];
    if (s == Surface::kNone) g[kRearGround + w] = k.z - r;
    if (step.HasStep()) {
      if (s != Surface::kTop && !ghost_[w]) g[kRearStep + w] = step.GapToStep(k.x, k.z);
      if (s == Surface::kTop) g[kRearEdge + w] = k.x - step.riser_x_m;
      if (k.x < step.riser_x_m) {
        g[kRearClearanceMin + w] = step.ClearanceRate(k.x, k.z, k.vx, k.vz);
        g[kRearCross + w] = k.x - step.riser_x_m;
      }
    }
  }
  g[kTip] = sc_.simulation.tip_limit_rad - y[2];
  g[kNose] = sc_.simulation.nose_limit_rad + y[2];
  // A brake stops the driven axle but does not drive it backwards.
  if (!held_ && RollingDrivenWheel(ph) >= 0 && a < 0.0) g[kStall] = y[4];
  if (ph.ContactCount() < 2) g[kThetaExtremum] = y[6];
}

std::vector<int> HybridRun::Directions() const {
  std::vector<int> dir(kGuardCount, -1);
  if (mode_.phase.skid == Skid::kRear) dir[kRearLoad] = +1;
  if (mode_.phase.skid == Skid::kFront) dir[kFrontLoad] = +1;
  dir[kSkidLift] = +1;
  dir[kThetaExtremum] = 0;
  dir[kDeltaExtremum] = 0;
  dir[kRearClearanceMin] = dir[kFrontClearanceMin] = +1;
  dir[kRearCross] = dir[kFrontCross] = +1;
  return dir;
}

// ---------------------------------------------------------------------------
void HybridRun::LogEvent(double t, const std::string& kind, const std::string& from, const std::string& to,
                         double energy_loss) {
  result_.events.push_back(Event{t, kind, from, to, energy_loss});
}

void HybridRun::SetMode(StateVector& y, const Mode& next) {
  ChangePivot(model_, mode_.pivot, next.pivot, y.data());
  mode_ = next;
  // Make the constrained coordinates exact so no guard drifts.
  if (mode_.phase.ContactCount() > 0) {
    const bool pivot_rear = mode_.pivot == Pivot::kRear;
    const Surface s = pivot_rear ? mode_.phase.rear : mode_.phase.front;
    y[1] = model_.wheel_radius + (s == Surface::kTop ? model_.step.height_m : 0.0);
    y[5] = 0.0;
  }
  if (mode_.phase.ContactCount() == 2) {
    y[2] = mode_.phase.front == mode_.phase.rear ? 0.0 : std::asin(model_.step.height_m / model_.wheelbase);
    y[6] = 0.0;
  }
  if (mode_.phase.slider == SliderState::kAtRearStop) y[3] = model_.delta_rear_stop, y[7] = 0.0;
  if (mode_.phase.slider == SliderState::kAtFrontStop) y[3] = model_.delta_front_stop, y[7] = 0.0;
  if (mode_.phase.slider == SliderState::kLocked) y[7] = 0.0;
  if (mode_.phase.ContactCount() == 2 && mode_.phase.rear == Surface::kTop && !top_time_) top_time_ = t_;
}

/// The wheel that would skid in the drive trap of this contact set: the only
/// driven wheel among the touching ones, if releasing it leaves no drive.
int HybridRun::SkidWheel(const Phase& candidate) const {
  const bool touch[2] = {candidate.RearTouches(), candidate.FrontTouches()};
  const bool driven[2] = {touch[kRear] && model_.rear_driven, touch[kFront] && model_.front_driven};
  if (driven[kRear] && driven[kFront]) return -1;  // the other axle keeps driving
  if (driven[kRear]) return kRear;
  if (driven[kFront]) return kFront;
  return -1;
}

/// A driven wheel touching in `phase` (the rear first), or -1.
int HybridRun::RollingDrivenWheel(const Phase& phase) const {
  if (phase.skid != Skid::kNone) return -1;
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(phase, w) != Surface::kNone && model_.Driven(w == kRear)) return w;
  return -1;
}

/// True if the contact and stop forces of `d` (dynamics of `phase`) all push.
bool HybridRun::LoadsConsistent(const Phase& phase, const Dynamics& d) const {
  if (!d.ok) return false;
  const double tol_force = 1e-9 * model_.total_mass * kGravity;
  if (phase.RearTouches() && phase.skid != Skid::kRear && d.rear_load < -tol_force) return false;
  if (phase.FrontTouches() && phase.skid != Skid::kFront && d.front_load < -tol_force) return false;
  if (phase.slider == SliderState::kAtRearStop && d.stop_force > tol_force) return false;
  if (phase.slider == SliderState::kAtFrontStop && d.stop_force < -tol_force) return false;
  return true;
}

/// Picks, among the contact sets that keep only touching wheels (those of
/// `candidate`), the largest one whose loads are all non-negative and whose
/// released wheels accelerate away; likewise for a slider at a stop. A wheel
/// in `exclude_wheel` must be released (it just lifted). If no set is
/// consistent and exactly one driven wheel is involved, that wheel skids at
/// zero load (the Filippov sliding mode). Returns true if the mode changed.
bool HybridRun::SelectConsistentMode(StateVector& y, const Phase& candidate, int exclude_wheel, bool allow_skid) {
  const double a = DriveAccel(t_);
  const double tol_accel = 1e-9 * kGravity;
  std::vector<Phase> options;
  const bool touch[2] = {candidate.RearTouches(), candidate.FrontTouches()};
  std::vector<SliderState> slider_options{candidate.slider};
  if (candidate.slider == SliderState::kAtRearStop || candidate.slider == SliderState::kAtFrontStop)
    slider_options.push_back(SliderState::kFree);
  // Contact subsets, largest first.
  const int masks[4] = {3, 1, 2, 0};
  for (int mask : masks) {
    bool valid = true;
    for (int w = 0; w < 2; ++w) {
      const bool in = mask & (1 << w);
      if (in && !touch[w]) valid = false;
      if (in && w == exclude_wheel) valid = false;
    }
    if (!valid) continue;
    for (SliderState ss : slider_options) {
      Phase p;
      p.rear = (mask & 1) ? candidate.rear : Surface::kNone;
      p.front = (mask & 2) ? candidate.front : Surface::kNone;
      p.slider = ss;
      options.push_back(p);
    }
  }
  const Phase before = mode_.phase;
  for (const Phase& p : options) {
    StateVector yp = y;
    const Pivot pp = PivotFor(p, mode_.pivot);
    ChangePivot(model_, mode_.pivot, pp, yp.data());
    const Dynamics d = SolveDynamics(model_, p, pp, a, yp.data());
    if (!LoadsConsistent(p, d)) continue;
    // Released wheels must not accelerate into their surface.
    bool ok = true;
    for (int w = 0; w < 2; ++w) {
      if (touch[w] && SurfaceOf(p, w) == Surface::kNone && w != exclude_wheel) {
        const double acc = w == kRear ? d.rear_vertical_accel : d.front_vertical_accel;
        if (acc < -tol_accel) ok = false;
      }
    }
    if (candidate.slider == SliderState::kAtRearStop && p.slider == SliderState::kFree && d.qdd(3) > tol_accel) ok = false;
    if (candidate.slider == SliderState::kAtFrontStop && p.slider == SliderState::kFree && d.qdd(3) < -tol_accel) ok = false;
    if (exclude_wheel >= 0 && touch[exclude_wheel]) {
      const double acc = exclude_wheel == kRear ? d.rear_vertical_accel : d.front_vertical_accel;
      if (acc < -tol_accel && allow_skid && SkidWheel(candidate) == exclude_wheel) {
        ok = false;  // releasing the driven wheel removes its drive and it would fall back: skid instead
      }
    }
    if (!ok) continue;
    SetMode(y, Mode{p, pp});
    return !(mode_.phase == before);
  }
  // No consistent set: a driven wheel at zero load that can neither push nor
  // lift (the rear-drive braking trap) skids.
  if (allow_skid && SkidWheel(candidate) >= 0) {
    Phase p = candidate;
    p.skid = SkidWheel(candidate) == kRear ? Skid::kRear : Skid::kFront;
    SetMode(y, Mode{p, PivotFor(p, mode_.pivot)});
    return !(mode_.phase == before);
  }
  // Fall back to the largest admissible set (reported as an event).
  if (!options.empty()) {
    SetMode(y, Mode{options.front(), PivotFor(options.front(), mode_.pivot)});
    LogEvent(t_, "inconsistent_contact", before.Name(), mode_.phase.Name());
  }
  return !(mode_.phase == before);
}

bool HybridRun::Land(double t, StateVector& y, int wheel, Surface surface, const char* kind) {
  const Phase before = mode_.phase;
  const double e_before = MechanicalEnergy(model_, mode_.pivot, y.data());
  Phase all = mode_.phase;
  all.skid = Skid::kNone;
  SurfaceOf(all, wheel) = surface;
  const bool simple = sc_.simulation.impact == ImpactModel::kSimple;
  const double tol = 1e-9;
  // The driven wheel that was already rolling keeps its speed through the impact.
  const int rolling_driven = RollingDrivenWheel(before);
  struct Trial {
    ImpactSolution impulse;
    StateVector y;
    bool valid = false;
  };
  // Solves the impulse with the contacts of p closed; valid if every closed
  // contact pushes and every open touching wheel separates (complementarity).
  auto trial = [&](const Phase& p) {
    Trial tr;
    tr.y = y;
    const Pivot pp = PivotFor(p, mode_.pivot);
    ChangePivot(model_, mode_.pivot, pp, tr.y.data());
    const int drive_wheel = rolling_driven >= 0 && SurfaceOf(p, rolling_driven) != Surface::kNone ? rolling_driven : -1;
    tr.impulse = SolveImpact(model_, p, pp, tr.y.data(), drive_wheel);
    if (!tr.impulse.ok) return tr;
    for (int i = 0; i < 4; ++i) tr.y[4 + i] = tr.impulse.qd_after(i);
    ChangePivot(model_, pp, mode_.pivot, tr.y.data());
    tr.valid = true;
    if (p.RearTouches() && tr.impulse.rear_impulse < -tol) tr.valid = false;
    if (p.FrontTouches() && tr.impulse.front_impulse < -tol) tr.valid = false;
    for (int w = 0; w < 2; ++w) {
      if (SurfaceOf(all, w) != Surface::kNone && SurfaceOf(p, w) == Surface::kNone) {
        const double v = w == kRear ? tr.impulse.rear_vertical_velocity : tr.impulse.front_vertical_velocity;
        if (v < -tol) tr.valid = false;
      }
    }
    return tr;
  };
  // Every touching contact closed first (also the thesis's simple rule), then
  // the landing wheel alone (a hard landing throws the other wheel up), then
  // the other wheel alone (its impulse lifts the landing wheel clear).
  const Trial closed_all = trial(all);
  const Trial* chosen = (simple || closed_all.valid) ? &closed_all : nullptr;
  Trial landing_alone, other_alone;
  if (!chosen && all.ContactCount() == 2) {
    Phase p = all;
    SurfaceOf(p, 1 - wheel) = Surface::kNone;
    landing_alone = trial(p);
    if (landing_alone.valid) {
      // The other wheel is thrown up. If only slowly, a rocking sequence of
      // ever smaller impacts would follow (Zeno): end it with both closed.
      const double v = wheel == kRear ? landing_alone.impulse.front_vertical_velocity
                                      : landing_alone.impulse.rear_vertical_velocity;
      chosen = (v < sc_.simulation.zeno_velocity_mps && closed_all.impulse.ok) ? &closed_all : &landing_alone;
    } else {
      Phase q = all;
      SurfaceOf(q, wheel) = Surface::kNone;
      other_alone = trial(q);
      if (other_alone.valid) chosen = &other_alone;
    }
  }
  if (!chosen && closed_all.impulse.ok) chosen = &closed_all;  // no complementary set found: simple rule
  if (!chosen) return false;
  y = chosen->y;
  const double drive_work = chosen->impulse.drive_work;
  // Which contacts are closed after the impulse: a wheel the impulse sends
  // upwards (the other one, or the landing one itself) is open.
  Phase closed = all;
  const BothWheels wh = ComputeWheels(model_, mode_.pivot, y.data());
  const double vz[2] = {wh.rear.vz, wh.front.vz};
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(closed, w) != Surface::kNone && vz[w] > 1e-9) SurfaceOf(closed, w) = Surface::kNone;
  SelectConsistentMode(y, closed, -1, true);
  const double e_after = MechanicalEnergy(model_, mode_.pivot, y.data());
  // E_after = E_before + drive impulse work - loss.
  y[8] += drive_work;
  impact_loss_ += e_before + drive_work - e_after;
  LogEvent(t, kind, before.Name(), mode_.phase.Name(), e_before + drive_work - e_after);
  return true;
}

bool HybridRun::Lift(double t, StateVector& y, int wheel) {
  const Phase before = mode_.phase;
  Phase candidate = mode_.phase;
  candidate.skid = Skid::kNone;
  SelectConsistentMode(y, candidate, wheel, true);
  const std::string kind = mode_.phase.skid != Skid::kNone ? std::string(WheelName(wheel)) + "_skid_start"
                                                           : std::string(WheelName(wheel)) + "_liftoff";
  LogEvent(t, kind, before.Name(), mode_.phase.Name());
  return !(mode_.phase == before);
}

bool HybridRun::HandleFired(double t, StateVector& y, const std::vector<int>& fired) {
  t_ = t;
  const BothWheels wh = ComputeWheels(model_, mode_.pivot, y.data());
  const WheelKinematics* wk[2] = {&wh.rear, &wh.front};
  const StepGeometry& step = model_.step;
  // Non-resetting records first.
  for (int w = 0; w < 2; ++w) {
    if (fired[kRearClearanceMin + w] || fired[kRearCross + w]) {
      clearance_min_[w] = std::min(clearance_min_[w], step.Clearance(wk[w]->x, wk[w]->z));
      if (ghost_[w]) {
        Terminate(w == kRear ? Outcome::kRearBlocked : Outcome::kFrontBlocked, "");
        return false;
      }
      if (fired[kRearCross + w]) LogEvent(t, std::string(WheelName(w)) + "_over_riser", mode_.phase.Name(), mode_.phase.Name());
    }
  }
  if (fired[kTip]) {
    LogEvent(t, "tip_limit", mode_.phase.Name(), mode_.phase.Name());
    Terminate(Outcome::kFlippedBackward, fmt::format("theta reached the tip limit {:.1f} deg", sc_.simulation.tip_limit_rad * 180 / std::numbers::pi));
    return false;
  }
  if (fired[kNose]) {
    LogEvent(t, "nose_limit", mode_.phase.Name(), mode_.phase.Name());
    Terminate(Outcome::kFlippedForward, fmt::format("-theta reached the nose limit {:.1f} deg", sc_.simulation.nose_limit_rad * 180 / std::numbers::pi));
    return false;
  }
  // Contacts with the step block.
  for (int w = 0; w < 2; ++w) {
    if (!fired[kRearStep + w]) continue;
    if (wk[w]->x >= step.riser_x_m) {
      return Land(t, y, w, Surface::kTop, w == kRear ? "rear_landing_top" : "front_landing_top");
    }
    ghost_[w] = true;
    LogEvent(t, std::string(WheelName(w)) + "_blocked", mode_.phase.Name(), mode_.phase.Name());
    Decide(w == kRear ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
           fmt::format("{} wheel met the step's {} at x = {:.4f} m", WheelName(w),
                       wk[w]->z > step.height_m ? "corner" : "riser", wk[w]->x));
    clearance_min_[w] = std::min(clearance_min_[w], step.Clearance(wk[w]->x, wk[w]->z));
    return true;  // keep integrating through it (restart: its guard is now off) for a continuous margin
  }
  for (int w = 0; w < 2; ++w) {
    if (!fired[kRearGround + w]) continue;
    if (w == kRear && mode_.phase.front == Surface::kTop && rear_rose_above_top_) {
      // The pop-up lifted the rear wheel clear of the step height and it
      // dropped back below it: the attempt is over.
      Land(t, y, w, Surface::kGround, "rear_landing_ground");
      Terminate(Outcome::kFellBack, "the rear wheels rose above the step top but dropped back to the ground");
      return false;
    }
    return Land(t, y, w, Surface::kGround, w == kRear ? "rear_landing_ground" : "front_landing_ground");
  }
  for (int w = 0; w < 2; ++w) {
    if (!fired[kRearEdge + w]) continue;
    LogEvent(t, std::string(WheelName(w)) + "_off_edge", mode_.phase.Name(), mode_.phase.Name());
    Terminate(Outcome::kFellBack, fmt::format("the {} wheel rolled back off the step's edge", WheelName(w)));
    return false;
  }
  if (fired[kStall]) {
    held_ = true;
    y[4] = 0.0;
    LogEvent(t, "brake_hold", mode_.phase.Name(), mode_.phase.Name());
    // Standing on both wheels with no forward drive left in the profile: it
    // will not move again.
    if (mode_.phase.ContactCount() == 2 && !top_time_ && !DriveAheadAfter(t)) {
      Terminate(Outcome::kStalled, "braking stopped the robot before it climbed, and the profile never drives again");
      return false;
    }
    return true;
  }
  if (fired[kRearStopHit] || fired[kFrontStopHit]) {
    const bool rear_stop = fired[kRearStopHit];
    const Phase before = mode_.phase;
    const double e_before = MechanicalEnergy(model_, mode_.pivot, y.data());
    const double speed = std::abs(y[7]);
    Phase p = mode_.phase;
    p.slider = rear_stop ? SliderState::kAtRearStop : SliderState::kAtFrontStop;
    const ImpactSolution imp = SolveImpact(model_, p, mode_.pivot, y.data(), RollingDrivenWheel(p));
    double drive_work = 0.0;
    if (imp.ok) {
      const double e = sc_.slider.stop_restitution;
      const Eigen::Vector4d before_qd(y[4], y[5], y[6], y[7]);
      for (int i = 0; i < 4; ++i) y[4 + i] += (1.0 + e) * (imp.qd_after(i) - y[4 + i]);
      // With restitution the impulses scale by (1 + e); work = impulse times
      // the mean velocity along it.
      const Eigen::Vector4d after_qd(y[4], y[5], y[6], y[7]);
      drive_work = (1.0 + e) * imp.drive_impulse * imp.drive_direction.dot(0.5 * (before_qd + after_qd));
    }
    const double overtravel = sc_.slider.stiffness_npm > 0
                                  ? speed * std::sqrt(sc_.slider.mass_kg / sc_.slider.stiffness_npm)
                                  : speed * 1.0;
    travel_min_ = std::min(travel_min_, -overtravel);
    if (sc_.slider.stop_restitution > 0.0 && std::abs(y[7]) > 1e-9) {
      mode_.phase.slider = SliderState::kFree;
    } else {
      SelectConsistentMode(y, p, -1, true);
    }
    const double e_after = MechanicalEnergy(model_, mode_.pivot, y.data());
    y[8] += drive_work;
    impact_loss_ += e_before + drive_work - e_after;
    LogEvent(t, rear_stop ? "rear_stop_impact" : "front_stop_impact", before.Name(), mode_.phase.Name(),
             e_before + drive_work - e_after);
    return true;
  }
  if (fired[kRearLoad] || fired[kFrontLoad]) {
    const int w = fired[kRearLoad] ? kRear : kFront;
    if (mode_.phase.skid != Skid::kNone && (w == kRear) == (mode_.phase.skid == Skid::kRear)) {
      const Phase before = mode_.phase;
      Phase p = mode_.phase;
      p.skid = Skid::kNone;
      SetMode(y, Mode{p, PivotFor(p, mode_.pivot)});
      LogEvent(t, std::string(WheelName(w)) + "_skid_end", before.Name(), mode_.phase.Name());
      return true;
    }
    return Lift(t, y, w);
  }
  if (fired[kSkidLift]) {
    const int w = mode_.phase.skid == Skid::kRear ? kRear : kFront;
    const Phase before = mode_.phase;
    Phase p = mode_.phase;
    p.skid = Skid::kNone;
    SurfaceOf(p, w) = Surface::kNone;
    SetMode(y, Mode{p, PivotFor(p, mode_.pivot)});
    LogEvent(t, std::string(WheelName(w)) + "_liftoff", before.Name(), mode_.phase.Name());
    return true;
  }
  if (fired[kStopRelease]) {
    const Phase before = mode_.phase;
    Phase p = mode_.phase;
    p.slider = SliderState::kFree;
    SetMode(y, Mode{p, mode_.pivot});
    LogEvent(t, "slider_release", before.Name(), mode_.phase.Name());
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------
void HybridRun::Track(double t, const StateVector& y) {
  Peaks& pk = result_.peaks;
  if (y[2] > pk.theta_max_rad) pk.theta_max_rad = y[2], pk.theta_max_time_s = t;
  if (y[2] < pk.theta_min_rad) pk.theta_min_rad = y[2], pk.theta_min_time_s = t;
  pk.delta_max_m = std::max(pk.delta_max_m, y[3]);
  pk.delta_min_m = std::min(pk.delta_min_m, y[3]);
  travel_min_ = std::min(travel_min_, std::min(model_.delta_rear_stop - y[3], y[3] - model_.delta_front_stop));
  if (model_.step.HasStep()) {
    const BothWheels wh = ComputeWheels(model_, mode_.pivot, y.data());
    const WheelKinematics* wk[2] = {&wh.rear, &wh.front};
    for (int w = 0; w < 2; ++w)
      if (wk[w]->x <= model_.step.riser_x_m)
        clearance_min_[w] = std::min(clearance_min_[w], model_.step.Clearance(wk[w]->x, wk[w]->z));
    if (mode_.phase.front == Surface::kTop && !mode_.phase.RearTouches() &&
        wh.rear.z - model_.wheel_radius > model_.step.height_m)
      rear_rose_above_top_ = true;
  }
}

Sample HybridRun::MakeSample(double t, const StateVector& y) const {
  StateVector yr = y;
  ChangePivot(model_, mode_.pivot, Pivot::kRear, yr.data());
  const double a = DriveAccel(t);
  const Dynamics d = SolveDynamics(model_, mode_.phase, mode_.pivot, a, y.data());
  const BothWheels wh = ComputeWheels(model_, mode_.pivot, y.data());
  Sample s;
  s.t_s = t;
  s.x_m = yr[0], s.z_m = yr[1], s.theta_rad = yr[2], s.theta_dot_radps = yr[6];
  s.delta_m = yr[3], s.delta_dot_mps = yr[7], s.speed_mps = yr[4];
  s.drive_accel_mps2 = a;
  s.phase = mode_.phase.Name();
  s.rear_load_n = d.rear_load, s.front_load_n = d.front_load;
  s.traction_n = d.traction;
  s.friction_required = std::min(d.friction_required, kFrictionCap);
  s.front_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.front.x, wh.front.z) : kInf;
  s.rear_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.rear.x, wh.rear.z) : kInf;
  s.energy_j = MechanicalEnergy(model_, mode_.pivot, y.data());
  s.drive_work_j = y[8];
  s.dissipated_j = y[9] + impact_loss_;
  return s;
}

void HybridRun::TakeSamples(double t_from, double t_to, const std::function<void(double, StateVector&)>& at) {
  const double rate = sc_.simulation.sample_rate_hz;
  if (rate <= 0.0) return;
  while (next_sample_ <= t_to + 1e-12) {
    if (next_sample_ >= t_from - 1e-12) {
      StateVector ys;
      at(next_sample_, ys);
      result_.trajectory.push_back(MakeSample(next_sample_, ys));
    }
    next_sample_ = (std::floor(next_sample_ * rate + 0.5) + 1.0) / rate;
  }
}

double HybridRun::NextStop(double t) const {
  double stop = sc_.simulation.duration_s;
  if (top_time_) stop = std::min(stop, *top_time_ + sc_.simulation.settle_time_s);
  for (double k : profile_.BreakpointsBetween(t, stop)) {
    if (k > t + 1e-12) return std::min(stop, k);
  }
  return stop;
}

void HybridRun::Finish(double t, const StateVector& y) {
  result_.end_time_s = t;
  if (!finished_) {
    finished_ = true;
    if (!decided_) {
      const BothWheels wh = ComputeWheels(model_, mode_.pivot, y.data());
      const bool over = wh.rear.x >= model_.step.riser_x_m && wh.front.x >= model_.step.riser_x_m;
      if (top_time_ && over) {
        result_.outcome = Outcome::kClimbed;
        result_.message = t >= *top_time_ + sc_.simulation.settle_time_s - 1e-9
                              ? fmt::format("on the step top since t = {:.3f} s and settled", *top_time_)
                              : fmt::format("on the step top since t = {:.3f} s (run ended before the settle time)", *top_time_);
      } else if (held_) {
        result_.outcome = Outcome::kStalled, result_.message = "the brake holds the robot at rest before the step";
      } else if (mode_.phase.ContactCount() == 0) {
        result_.outcome = Outcome::kAirborne, result_.message = "no wheel touches at the end of the run";
      } else {
        result_.outcome = Outcome::kTimeout, result_.message = "the run ended without climbing or failing";
      }
    }
  }
  if (result_.trajectory.empty() || result_.trajectory.back().t_s < t) result_.trajectory.push_back(MakeSample(t, y));
  Margins& mg = result_.margins;
  mg.front_clearance_m = clearance_min_[kFront];
  mg.rear_clearance_m = clearance_min_[kRear];
  mg.climb_margin_m = std::min(mg.front_clearance_m, mg.rear_clearance_m);
  mg.tip_margin_rad = sc_.simulation.tip_limit_rad - result_.peaks.theta_max_rad;
  mg.nose_margin_rad = sc_.simulation.nose_limit_rad + result_.peaks.theta_min_rad;
  mg.travel_margin_m = travel_min_;
  result_.peaks.friction_required_max = friction_max_;
  mg.traction_margin = sc_.robot.tire_friction - friction_max_;
}

// ---------------------------------------------------------------------------
void HybridRun::RunCvode(StateVector& y) {
  CvodeOptions opt;
  opt.method = sc_.simulation.method;
  opt.rtol = sc_.simulation.rtol;
  opt.atol = sc_.simulation.atol;
  opt.max_step = sc_.simulation.max_step_s;
  CvodeIntegrator cv(kStateSize, kGuardCount, this, opt);
  auto restart = [&]() {
    UpdateHold(t_, y);
    cv.Restart(t_, y.data());
    cv.SetGuardDirections(Directions());
    cv.SetStopTime(NextStop(t_));
  };
  restart();
  while (!finished_) {
    double t_new = t_;
    StateVector y_new = y;
    const auto status = cv.Step(&t_new, y_new.data());
    if (status == CvodeIntegrator::StepStatus::kFailed) {
      result_.outcome = Outcome::kSolverFailure;
      result_.message = cv.error();
      finished_ = decided_ = true;
      break;
    }
    TakeSamples(t_, t_new, [&](double ts, StateVector& ys) {
      if (ts >= t_new) ys = y_new;
      else cv.Interpolate(ts, ys.data());
    });
    t_ = t_new;
    y = y_new;
    Track(t_, y);
    bool reset = false;
    if (status == CvodeIntegrator::StepStatus::kRoot) {
      const std::vector<int> fired = cv.FiredGuards();
      reset = HandleFired(t_, y, fired);
      if (++events_ > sc_.simulation.max_events) {
        result_.outcome = Outcome::kSolverFailure;
        result_.message = fmt::format("more than {} events: chattering contact (Zeno) suspected", sc_.simulation.max_events);
        finished_ = decided_ = true;
      }
      if (reset) {
        Track(t_, y);
        result_.trajectory.push_back(MakeSample(t_, y));
      }
    }
    if (finished_) break;
    if (status == CvodeIntegrator::StepStatus::kReachedStop) {
      if (t_ >= sc_.simulation.duration_s - 1e-12) break;
      if (top_time_ && t_ >= *top_time_ + sc_.simulation.settle_time_s - 1e-12) break;
      reset = true;  // a profile knot: a(t) has a kink
    }
    if (reset) restart();
  }
  result_.solver = cv.Stats();
}

void HybridRun::RunEuler(StateVector& y) {
  const double dt = sc_.simulation.dt_s;
  std::array<double, kGuardCount> g_old{}, g_new{};
  std::vector<int> dir = Directions();
  EvaluateGuards(t_, y.data(), g_old.data());
  ++guard_count_;
  long steps = 0;
  while (!finished_) {
    const double stop = NextStop(t_);
    const double h = std::min(dt, stop - t_);
    StateVector f{};
    if (Rhs(t_, y.data(), f.data()) != 0) {
      result_.outcome = Outcome::kSolverFailure;
      result_.message = "singular dynamics in the Euler step";
      finished_ = decided_ = true;
      break;
    }
    StateVector y_new;
    for (int i = 0; i < kStateSize; ++i) y_new[i] = y[i] + h * f[i];
    double t_new = (stop - t_ <= dt) ? stop : t_ + h;
    EvaluateGuards(t_new, y_new.data(), g_new.data());
    ++guard_count_;
    ++steps;
    // Earliest direction-aware sign change, located by linear interpolation.
    double first = 2.0;
    for (int i = 0; i < kGuardCount; ++i) {
      const double a = g_old[i], b = g_new[i];
      if (a == 0.0) continue;
      const bool up = a < 0.0 && b >= 0.0, down = a > 0.0 && b <= 0.0;
      if ((up && dir[i] >= 0) || (down && dir[i] <= 0)) first = std::min(first, a / (a - b));
    }
    std::vector<int> fired(kGuardCount, 0);
    if (first <= 1.0) {
      for (int i = 0; i < kGuardCount; ++i) {
        const double a = g_old[i], b = g_new[i];
        if (a == 0.0) continue;
        const bool up = a < 0.0 && b >= 0.0, down = a > 0.0 && b <= 0.0;
        if (((up && dir[i] >= 0) || (down && dir[i] <= 0)) && a / (a - b) <= first + 1e-9) fired[i] = up ? 1 : -1;
      }
      t_new = t_ + first * h;
      for (int i = 0; i < kStateSize; ++i) y_new[i] = y[i] + first * h * f[i];
    }
    TakeSamples(t_, t_new, [&](double ts, StateVector& ys) {
      const double frac = t_new > t_ ? (ts - t_) / (t_new - t_) : 1.0;
      for (int i = 0; i < kStateSize; ++i) ys[i] = y[i] + frac * (y_new[i] - y[i]);
    });
    t_ = t_new;
    y = y_new;
    Track(t_, y);
    bool reset = false;
    if (first <= 1.0) {
      reset = HandleFired(t_, y, fired);
      if (++events_ > sc_.simulation.max_events) {
        result_.outcome = Outcome::kSolverFailure;
        result_.message = fmt::format("more than {} events: chattering contact (Zeno) suspected", sc_.simulation.max_events);
        finished_ = decided_ = true;
      }
      if (reset) result_.trajectory.push_back(MakeSample(t_, y));
    }
    if (finished_) break;
    if (t_ >= sc_.simulation.duration_s - 1e-12) break;
    if (top_time_ && t_ >= *top_time_ + sc_.simulation.settle_time_s - 1e-12) break;
    if (reset || first > 1.0) UpdateHold(t_, y);
    if (reset) dir = Directions();
    EvaluateGuards(t_, y.data(), g_old.data());
    ++guard_count_;
    // A guard that fired sits at zero now: like CVODE, do not report it again
    // until it has moved away.
    for (int i = 0; i < kGuardCount; ++i)
      if (fired[i] && !reset) g_old[i] = 0.0;
  }
  result_.solver.steps = steps;
  result_.solver.rhs_evals = rhs_count_;
  result_.solver.root_evals = guard_count_;
}

Result HybridRun::Execute() {
  // Initial state.
  StateVector y{};
  const InitialState& ini = sc_.initial;
  Phase phase;
  phase.slider = sc_.slider.locked ? SliderState::kLocked : SliderState::kFree;
  if (!sc_.slider.locked) {
    if (ini.delta_m >= model_.delta_rear_stop) phase.slider = SliderState::kAtRearStop;
    if (ini.delta_m <= model_.delta_front_stop) phase.slider = SliderState::kAtFrontStop;
  }
  Pivot pivot = Pivot::kRear;
  const double r = model_.wheel_radius;
  if (ini.theta_rad == 0.0 && ini.theta_dot_radps == 0.0) {
    phase.rear = phase.front = Surface::kGround;
  } else if (ini.theta_rad > 0.0 || (ini.theta_rad == 0.0 && ini.theta_dot_radps > 0.0)) {
    phase.rear = Surface::kGround, phase.front = Surface::kNone;
  } else {
    phase.rear = Surface::kNone, phase.front = Surface::kGround;
    pivot = Pivot::kFront;
  }
  y[0] = pivot == Pivot::kRear ? 0.0 : model_.wheelbase * std::cos(ini.theta_rad);
  y[1] = r;
  y[2] = ini.theta_rad;
  y[3] = ini.delta_m;
  y[4] = sc_.start_speed_mps;
  y[6] = ini.theta_dot_radps;
  y[7] = ini.delta_dot_mps;
  mode_ = Mode{phase, pivot};
  SetMode(y, mode_);
  result_.peaks.theta_max_rad = result_.peaks.theta_min_rad = y[2];
  result_.peaks.delta_max_m = result_.peaks.delta_min_m = y[3];
  // A start that is already inconsistent (e.g. a wheelie at t = 0).
  Phase start = mode_.phase;
  SelectConsistentMode(y, start, -1, true);
  if (!(mode_.phase == start)) LogEvent(0.0, "initial_contact", start.Name(), mode_.phase.Name());
  Track(0.0, y);

  if (sc_.simulation.integrator == IntegratorKind::kCvode) RunCvode(y);
  else RunEuler(y);
  Finish(t_, y);
  return result_;
}

}  // namespace

Result Simulate(const Scenario& scenario) {
  Validate(scenario);
  // The thesis family (Appendix B's equations) lives in core/thesis_model.cpp.
  if (scenario.simulation.model == ModelFamily::kThesis) return SimulateThesis(scenario);
  HybridRun run(scenario);
  try {
    return run.Execute();
  } catch (const std::exception& e) {
    Result r;
    r.outcome = Outcome::kSolverFailure;
    r.message = e.what();
    return r;
  }
}

}  // namespace stepsynth
