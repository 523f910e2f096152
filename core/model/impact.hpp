// The frictional impact law of the rigid model: a plastic
// impact at every contact that is closed or closing, each with a normal impulse
// (>= 0, complementary to a separating normal velocity >= 0) and, at a driven
// wheel, a tangential impulse inside the Coulomb cone (sticking: no slip after
// the impact; sliding: on the cone's edge, against the slip). The problem is
// tiny (two wheels and the slider's end stop), so it is solved exactly by
// enumerating the open / stick / slip case of every contact; see docs/model.md.
//
// The law is a pure function of the mass matrix, the pre-impact velocities and
// the contacts; WheelContacts() builds the contacts of the rigid model.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/model/phase.hpp"
#include "core/scenario/enum_names.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// One contact taking part in an impact, in the rigid model's generalised
/// coordinates q = (X, Z, theta, delta) of the pivot frame.
struct ImpactContact {
  std::string name;                  ///< "rear", "front", "slider_stop" (for messages)
  /// Normal velocity = normal . qd (m/s, > 0 separating); a unit normal impulse
  /// acts on the generalised momentum along the same row (it is a contact).
  Eigen::Vector4d normal = Eigen::Vector4d::Zero();
  /// A bilateral constraint (a locked slider) never opens and its impulse has
  /// either sign.
  bool bilateral = false;
  /// A driven wheel: a tangential impulse limited by friction. An undriven wheel
  /// is massless and rolls freely: it takes no tangential impulse at all.
  bool frictional = false;
  /// Slip velocity = tangent_velocity . qd - rim_speed (m/s): the axle's
  /// horizontal velocity minus the speed the drive spins the wheel's rim at.
  Eigen::Vector4d tangent_velocity = Eigen::Vector4d::Zero();
  /// Generalised direction of a unit horizontal impulse at the contact point:
  /// the force at the axle plus the motor's reaction torque r F on the body.
  Eigen::Vector4d tangent_impulse = Eigen::Vector4d::Zero();
  double rim_speed_mps = 0.0;        ///< commanded speed of the driven wheel's rim
  double mu = 0.0;                   ///< Coulomb coefficient of the tyre
};

/// The state of one contact in a solution.
enum class ContactMode {
  kOpen,           ///< no impulse, separating (or grazing) afterwards
  kClosed,         ///< normal impulse, normal velocity 0 after; no tangential row
  kStick,          ///< closed, and no slip after: |tangential| <= mu normal
  kSlipForward,    ///< closed, axle faster than its rim after: tangential = -mu normal
  kSlipBackward,   ///< closed, axle slower than its rim after: tangential = +mu normal
};
STEPSYNTH_ENUM_NAMES(ContactMode, "open", "closed", "stick", "slip_forward", "slip_backward")

struct ContactImpulse {
  ContactMode mode = ContactMode::kOpen;
  double normal_impulse_ns = 0.0;      ///< >= 0 (either sign when bilateral)
  double tangent_impulse_ns = 0.0;     ///< + forward, on the robot
  double normal_velocity_after = 0.0;  ///< m/s
  double slip_after = 0.0;             ///< m/s (frictional contacts)
  /// |tangential| / normal, 0 without a normal impulse.
  double FrictionUsed() const {
    return normal_impulse_ns > 0.0 ? std::abs(tangent_impulse_ns) / normal_impulse_ns : 0.0;
  }
};

struct FrictionalImpactResult {
  /// False if no case of the enumeration is consistent (the caller records a
  /// named warning; qd_after is then the pre-impact velocity, unchanged).
  bool consistent = false;
  Eigen::Vector4d qd_after = Eigen::Vector4d::Zero();
  std::vector<ContactImpulse> contacts;  ///< in the order of the input
  /// Work of the drive's impulsive torque (J): the tangential impulses' work
  /// minus their work on the slip. Mechanical energy after = before +
  /// drive_work - loss.
  double drive_work_j = 0.0;
  double loss_j = 0.0;                   ///< >= 0: normal and slip dissipation (J)
  int consistent_cases = 0;              ///< how many enumerated cases were consistent
  int cases_tried = 0;
};

/// Solves the frictional impact exactly by enumeration. Selection rule when
/// several cases are consistent (friction makes frictional impacts non-unique
/// in rare states): the one dissipating the most energy (the maximal
/// dissipation principle behind Coulomb's law); ties (the same motion, e.g. a
/// contact at zero impulse counted open or closed) go to the one with more
/// contacts closed, then more contacts sticking.
FrictionalImpactResult SolveFrictionalImpact(const Eigen::Matrix4d& mass, const Eigen::Vector4d& qd_before,
                                             const std::vector<ImpactContact>& contacts);

/// The case each SolveFrictionalImpact call picked, in call order: its
/// contacts' signature (count, frictional and bilateral flags) and the case's
/// index in the enumeration (-1: none consistent).
struct ImpactCaseTrace {
  struct Entry {
    unsigned signature = 0;
    int code = -1;
  };
  std::vector<Entry> entries;
};

/// While alive, the SolveFrictionalImpact calls on this thread either append
/// the case they pick to `trace` (kRecord), or (kReplay) solve first the case
/// the call of the same rank in `trace` picked, if its contacts have the same
/// signature, and return it if it is consistent (consistent_cases and
/// cases_tried then 1); otherwise they enumerate as always. For the
/// trajectory sensitivities (core/sensitivity/trajectory_sensitivity.cpp):
/// a reset differenced on a state moved by ~1e-7 keeps the nominal impact's
/// case, the branch whose derivative they take, and need not enumerate the
/// up to 32 cases again per key. The enumeration's own pick is the same
/// whenever that case still wins: each case is solved from the same inputs
/// by the same operations, so the replayed result has the same bits. Scopes
/// do not nest; the simulation itself never opens one.
class ImpactCaseScope {
 public:
  enum class Mode { kRecord, kReplay };
  ImpactCaseScope(Mode mode, ImpactCaseTrace* trace);
  ~ImpactCaseScope();
  ImpactCaseScope(const ImpactCaseScope&) = delete;
  ImpactCaseScope& operator=(const ImpactCaseScope&) = delete;
};

/// A wheel's part in an impact, as the simulator sees it.
struct WheelAtImpact {
  bool in_contact = false;   ///< closed or closing (touching its surface)
  bool driven = false;       ///< its axle is driven (frictional contact)
  double rim_speed_mps = 0.0;  ///< commanded ground speed of the driven rim
};

/// The contacts of the rigid model at state y (pivot frame `pivot`): each
/// wheel in contact (normal row of its axle's vertical velocity; a driven one
/// with its slip row and traction direction, mu = `mu`), and the slider's end
/// stop or lock when `slider` is not free. Order: rear, front, slider.
std::vector<ImpactContact> WheelContacts(const RigidModel& model, Pivot pivot, const double* y,
                                         const WheelAtImpact& rear, const WheelAtImpact& front,
                                         SliderState slider, double mu);

/// A landing (or any impact) of the rigid model under the frictional law:
/// the velocities after it and the contacts that stay closed.
struct FrictionalLanding {
  bool consistent = false;   ///< false: no consistent case; y unchanged (caller warns)
  bool zeno_closed = false;  ///< a wheel thrown up slower than zeno_velocity was kept closed
  StateVector y{};           ///< state after the impact, in the caller's pivot frame
  Phase closed;              ///< `touching` without the contacts that opened
  Slip slip = Slip::kNone;   ///< driven tyres still sliding after the impact
  double drive_work_j = 0.0;
  double loss_j = 0.0;
  FrictionalImpactResult detail;
};

/// Solves the impact with every contact of `touching` closed or closing (the
/// landing wheel included) at state y (pivot frame `pivot`). Driven wheels'
/// rims turn at `rim_speed_mps`, mu = robot.tire_friction. A wheel the impact
/// throws up slower than `zeno_velocity_mps` is kept closed (a rocking
/// sequence of ever smaller impacts ends in contact, docs/model.md): the
/// impact is re-solved with that contact bilateral.
FrictionalLanding SolveFrictionalLanding(const RigidModel& model, const Phase& touching, Pivot pivot,
                                         const StateVector& y, double rim_speed_mps, double zeno_velocity_mps);

}  // namespace stepsynth
