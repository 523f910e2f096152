#include "core/model/foot_contact.hpp"

#include <cmath>

#include "core/model/impact.hpp"
#include "core/model/pitch_trig.hpp"

namespace stepsynth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector4d;

enum Coordinate { kX = 0, kZ = 1, kTheta = 2, kDelta = 3 };

Surface SurfaceOfWheel(const Phase& p, int wheel) { return wheel == 0 ? p.rear : p.front; }

/// One flat contact of a wheel: the ground or the top (normal (0, 1),
/// tangent (1, 0)) or the riser face (normal (-1, 0), tangent (0, 1)).
struct FlatContact {
  int wheel = 0;
  bool face = false;
  AxlePoint axle;
  Vector2d n, t;
  Vector4d normal_row;   // J^T n
  Vector4d tangent_row;  // J^T t
  Vector4d force_dir;    // J^T t + arm e_theta: a tangential force at the contact point
  double gap = 0.0;      // m, distance from the surface minus r
};

FlatContact MakeFlatContact(const RigidModel& model, Pivot pivot, int wheel, Surface surface, bool face,
                            const double* y) {
  FlatContact c;
  c.wheel = wheel;
  c.face = face;
  c.axle = ComputeAxlePoint(model, pivot, wheel, y);
  const double r = model.wheel_radius;
  if (face) {
    c.n = Vector2d(-1.0, 0.0), c.t = Vector2d(0.0, 1.0);
    c.gap = model.step.riser_x_m - c.axle.position.x() - r;
  } else {
    c.n = Vector2d(0.0, 1.0), c.t = Vector2d(1.0, 0.0);
    c.gap = c.axle.position.y() - r - (surface == Surface::kTop ? model.step.height_m : 0.0);
  }
  c.normal_row = c.axle.jacobian.transpose() * c.n;
  c.tangent_row = c.axle.jacobian.transpose() * c.t;
  c.force_dir = c.tangent_row;
  c.force_dir(kTheta) += model.traction_arm;
  return c;
}

/// The contacts of a foot phase: the wedged wheel's ground and face, then
/// the other wheel's flat contact if it touches (at most three). A wheel on
/// the face (not wedged) has its face contact only.
struct FootContacts {
  std::array<FlatContact, 3> c;
  int count = 0;
};
FootContacts MakeFootContacts(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  FootContacts fc;
  for (int w = 0; w < 2; ++w) {
    const Surface s = SurfaceOfWheel(phase, w);
    if (s == Surface::kNone) continue;
    if (s != Surface::kFace) fc.c[fc.count++] = MakeFlatContact(model, pivot, w, s, false, y);
    if (s == Surface::kFoot || s == Surface::kFace) fc.c[fc.count++] = MakeFlatContact(model, pivot, w, s, true, y);
  }
  return fc;
}

}  // namespace

double FootFrictionSign(const Phase& phase) {
  if (phase.corner_slip == CornerSlip::kSlideBackward) return 1.0;
  if (phase.corner_slip == CornerSlip::kSlideForward) return -1.0;
  return 0.0;
}

bool FootDriven(const RigidModel& model, const Phase& phase) {
  for (int w = 0; w < 2; ++w)
    if (SurfaceOfWheel(phase, w) != Surface::kNone && model.Driven(w == 0)) return true;
  return false;
}

CornerSlip FootSlipFor(const RigidModel& model, const Phase& phase, double rim_speed_mps, double rim_accel_mps2) {
  if (!FootDriven(model, phase)) return CornerSlip::kStick;
  const double v = rim_speed_mps != 0.0 ? rim_speed_mps : rim_accel_mps2;
  if (v > 0.0) return CornerSlip::kSlideBackward;
  if (v < 0.0) return CornerSlip::kSlideForward;
  return CornerSlip::kStick;
}

StepContactDynamics SolveFootDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y,
                                      const StepContactOptions& options) {
  StepContactDynamics d;
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const Eigen::Map<const Vector4d> qd(y + 4);
  const double sigma = FootFrictionSign(phase), mu = options.tire_friction, beta = options.stabilisation_rate;
  const FootContacts fc = MakeFootContacts(model, phase, pivot, y);
  ConstraintSet rows;
  for (int k = 0; k < fc.count; ++k) {
    const FlatContact& c = fc.c[k];
    ConstraintRow row;
    row.jacobian = row.direction = c.normal_row;
    // A driven tyre slides at its rims' speed: friction sigma mu N along t
    // rides on the normal multiplier.
    if (model.Driven(c.wheel == 0) && sigma != 0.0) row.direction += sigma * mu * c.force_dir;
    // gap'' = n . (J q'' + J' q') = -2 beta gap' - beta^2 gap (flat surfaces: no curvature).
    row.target = -c.n.dot(c.axle.velocity_product) - 2.0 * beta * c.n.dot(c.axle.velocity) - beta * beta * c.gap;
    rows.Add(row);
  }
  int stop_index = -1;
  if (phase.slider != SliderState::kFree) {
    ConstraintRow row;
    row.jacobian = row.direction = Vector4d(0, 0, 0, 1);
    stop_index = rows.Add(row);
  }
  // Coulomb rail friction as in SolveStepContactDynamics.
  const double fric_t = RailFrictionFactor(model, phase, y[4 + kDelta]);
  ConstrainedSolution sol;
  double rail_sign = 1.0;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix4d A = mb.mass;
    Vector4d h = mb.bias;
    if (fric_t != 0.0) {
      const double f = model.rail_friction * rail_sign * fric_t;
      A.row(kDelta) += f * mb.rail_normal_row.transpose();
      h(kDelta) -= f * mb.rail_normal_offset;
    }
    sol = SolveConstrained(A, h, rows);
    d.rail_normal = mb.rail_normal_row.dot(sol.x) + mb.rail_normal_offset;
    if (fric_t == 0.0 || rail_sign * d.rail_normal >= 0.0 || !sol.ok) break;
    rail_sign = -1.0;
  }
  d.ok = sol.ok && sol.x.allFinite();
  if (!d.ok) return d;
  d.qdd = sol.x;
  double slip_loss = 0.0;
  for (int k = 0; k < fc.count; ++k) {
    const FlatContact& c = fc.c[k];
    const double n = sol.multipliers[k];
    d.load[c.wheel] += n;
    if (SurfaceOfWheel(phase, c.wheel) == Surface::kFoot) (c.face ? d.foot_face_load : d.foot_ground_load) = n;
    if (!model.Driven(c.wheel == 0) || sigma == 0.0) continue;
    const double f = sigma * mu * n;
    d.tangential[c.wheel] += f;
    d.contact_power += f * c.force_dir.dot(qd);
    slip_loss += f * (options.rim_speed_mps - c.t.dot(c.axle.velocity));
  }
  for (int w = 0; w < 2; ++w) {
    if (SurfaceOfWheel(phase, w) != Surface::kNone) continue;
    const AxlePoint a = ComputeAxlePoint(model, pivot, w, y);
    d.normal_accel[w] = (a.jacobian * d.qdd + a.velocity_product).y();
  }
  const int fw = phase.FootWheel();
  if (fw >= 0 && d.tangential[fw] != 0.0) d.friction_required = mu;
  if (stop_index >= 0) d.stop_force = sol.multipliers[stop_index];
  // The motor's power: the work on the body plus the slip loss.
  d.contact_power += slip_loss;
  d.dissipation_power = model.damping * qd(kDelta) * qd(kDelta) +
                        model.rail_friction * std::abs(d.rail_normal) * fric_t * qd(kDelta) + slip_loss;
  return d;
}

void ProjectOntoFoot(const RigidModel& model, const Phase& phase, Pivot pivot, double* y) {
  const int w = phase.FootWheel();
  if (w < 0) return;
  const double r = model.wheel_radius, xs = model.step.riser_x_m, H = model.step.height_m, L = model.wheelbase;
  const bool other_touches = SurfaceOfWheel(phase, 1 - w) != Surface::kNone;
  if (other_touches) {
    // Locked: the rear wedged with the front on the top, or the front wedged
    // with the rear on the ground behind it.
    y[kTheta] = w == 0 ? std::asin(std::min(1.0, H / L)) : 0.0;
    y[4 + kTheta] = 0.0;
  }
  const bool wedged_is_pivot = (w == 0) == (pivot == Pivot::kRear);
  double c, s;
  PitchCosSin(y[kTheta], c, s);
  const double lo = model.OtherOffset(pivot);
  if (wedged_is_pivot) {
    y[kX] = xs - r, y[kZ] = r;
  } else {
    y[kX] = xs - r - lo * c, y[kZ] = r - lo * s;
  }
  // The wedged axle at rest: the pivot's velocity from theta' (zero when
  // the wedged wheel is the pivot).
  const double w_dot = y[4 + kTheta];
  y[4 + kX] = wedged_is_pivot ? 0.0 : lo * s * w_dot;
  y[4 + kZ] = wedged_is_pivot ? 0.0 : -lo * c * w_dot;
}

void EvaluateFootGuards(const RigidModel& model, const Phase& phase, const StepContactDynamics& d,
                        double rim_speed_mps, CornerGuardValues& g) {
  if (phase.FootWheel() < 0) return;
  g.value[kFootGroundLift] = d.foot_ground_load;
  g.value[kFootFaceRelease] = d.foot_face_load;
  if (!FootDriven(model, phase)) return;
  // Falling through 0 when the rims' speed changes sign; from rest (kStick),
  // when they start to turn (1 nm/s).
  constexpr double kRimAtRest_mps = 1e-9;
  const double sigma = FootFrictionSign(phase);
  g.value[kFootRimReversal] = sigma != 0.0 ? sigma * rim_speed_mps : kRimAtRest_mps - std::abs(rim_speed_mps);
}

FootImpact SolveFootImpact(const RigidModel& model, const Phase& touching, Pivot pivot, const StateVector& y,
                           double rim_speed_mps, double zeno_velocity_mps) {
  const FootContacts fc = MakeFootContacts(model, touching, pivot, y.data());
  std::vector<ImpactContact> contacts;
  for (int k = 0; k < fc.count; ++k) {
    const FlatContact& c = fc.c[k];
    ImpactContact ct;
    ct.name = c.face ? "face" : "flat";
    ct.normal = c.normal_row;
    ct.frictional = model.Driven(c.wheel == 0);
    if (ct.frictional) {
      ct.tangent_velocity = c.tangent_row;
      ct.tangent_impulse = c.force_dir;
      ct.rim_speed_mps = rim_speed_mps;
      ct.mu = model.tire_friction;
    }
    contacts.push_back(ct);
  }
  if (HeldByStopOrLock(touching.slider)) {
    ImpactContact ct;
    ct.name = "slider_stop";
    ct.normal = Vector4d(0.0, 0.0, 0.0, touching.slider == SliderState::kAtRearStop ? -1.0 : 1.0);
    ct.bilateral = touching.slider == SliderState::kLocked;
    contacts.push_back(ct);
  }
  const Eigen::Matrix4d mass = ComputeMassMatrixAndBias(model, pivot, y.data()).mass;
  const Vector4d qd(y[4], y[5], y[6], y[7]);
  FrictionalImpactResult res = SolveFrictionalImpact(mass, qd, contacts);
  // Zeno, as for the flat landings: a contact the impact opens slower than
  // zeno_velocity_mps stays closed (re-solved with it bilateral), so a
  // rocking sequence of ever smaller impacts ends in contact.
  if (res.consistent) {
    bool slow = false;
    for (size_t k = 0; k < contacts.size(); ++k) {
      const ContactImpulse& c = res.contacts[k];
      if (contacts[k].name != "slider_stop" && c.mode == ContactMode::kOpen && c.normal_velocity_after < zeno_velocity_mps)
        contacts[k].bilateral = slow = true;
    }
    if (slow) {
      const FrictionalImpactResult kept = SolveFrictionalImpact(mass, qd, contacts);
      if (kept.consistent) res = kept;
    }
  }
  FootImpact out;
  out.y = y;
  out.closed = touching;
  out.consistent = res.consistent;
  if (!res.consistent) return out;
  for (int i = 0; i < 4; ++i) out.y[4 + i] = res.qd_after(i);
  out.drive_work_j = res.drive_work_j;
  out.loss_j = res.loss_j;
  for (int k = 0; k < fc.count; ++k) out.friction_impulse += res.contacts[k].tangent_impulse_ns * fc.c[k].force_dir;
  // Which contacts stay closed: those not separating after the impact (the
  // caller's contact selection then decides at the acceleration level); a
  // wedged wheel whose face contact opens is on the ground, whose ground
  // contact opens is on the face.
  constexpr double kSeparating_mps = 1e-9;
  std::array<bool, 2> ground_open{false, false}, face_open{false, false};
  for (int k = 0; k < fc.count; ++k) {
    if (res.contacts[k].mode != ContactMode::kOpen || res.contacts[k].normal_velocity_after <= kSeparating_mps) continue;
    (fc.c[k].face ? face_open : ground_open)[fc.c[k].wheel] = true;
  }
  for (int w = 0; w < 2; ++w) {
    Surface& s = w == 0 ? out.closed.rear : out.closed.front;
    if (s == Surface::kFoot) {
      s = ground_open[w] && face_open[w] ? Surface::kNone
          : ground_open[w]               ? Surface::kFace
          : face_open[w]                 ? Surface::kGround
                                         : Surface::kFoot;
    } else if ((s == Surface::kFace && face_open[w]) || (s != Surface::kFace && s != Surface::kNone && ground_open[w])) {
      s = Surface::kNone;
    }
  }
  if (!contacts.empty() && contacts.back().name == "slider_stop" && res.contacts.back().mode == ContactMode::kOpen &&
      res.contacts.back().normal_velocity_after > kSeparating_mps)
    out.closed.slider = SliderState::kFree;
  out.closed.skid = Skid::kNone;
  out.closed.slip = Slip::kNone;
  return out;
}

ImpactSolution FootStopImpact(const RigidModel& model, const Phase& p, Pivot pivot, const StateVector& y,
                              double rim_speed_mps) {
  const FootImpact imp = SolveFootImpact(model, p, pivot, y, rim_speed_mps, 0.0);
  ImpactSolution out;
  out.ok = imp.consistent;
  out.qd_after = Vector4d(imp.y[4], imp.y[5], imp.y[6], imp.y[7]);
  out.drive_impulse = 1.0;
  out.drive_direction = imp.friction_impulse;
  return out;
}

}  // namespace stepsynth
