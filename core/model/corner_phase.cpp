#include "core/model/corner_phase.hpp"

#include "core/model/foot_contact.hpp"
#include "core/model/pitch_trig.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stepsynth {
namespace {

Surface& SurfaceOf(Phase& p, int w) { return w == 0 ? p.rear : p.front; }
Surface SurfaceOf(const Phase& p, int w) { return w == 0 ? p.rear : p.front; }

Pivot PivotOf(const Phase& p, Pivot current) {
  if (p.RearTouches()) return Pivot::kRear;
  if (p.FrontTouches()) return Pivot::kFront;
  return current;
}

/// The wheel's centre velocity along the normal of `surface` (m/s, > 0 separating).
double NormalVelocity(const RigidModel& model, Pivot pivot, int wheel, Surface surface, const double* y) {
  const AxlePoint a = ComputeAxlePoint(model, pivot, wheel, y);
  const StepContactFrame f = SurfaceFrame(model.step, surface, a.position.x(), a.position.y());
  return f.normal_x * a.velocity.x() + f.normal_z * a.velocity.y();
}

}  // namespace

StepContactOptions StepContactOptionsFor(const RigidModel& model) {
  StepContactOptions o;
  o.tire_friction = model.tire_friction;
  o.stabilisation_rate = 50.0;
  return o;
}

Dynamics SolvePhaseDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                            const StepContactOptions& options, SolveWorkspace* workspace) {
  if (phase.StepContactWheel() < 0) {
    // Flat phases: the rim speed is the speed servo's reference (0 without it).
    if (!workspace) return SolveDynamics(model, phase, pivot, accel, y, options.rim_speed_mps);
    Dynamics d;
    SolveDynamics(model, phase, pivot, accel, y, options.rim_speed_mps, *workspace, d);
    return d;
  }
  return AsDynamics(SolveStepContactDynamics(model, phase, pivot, accel, y, options));
}

Dynamics AsDynamics(const StepContactDynamics& s) {
  Dynamics d;
  d.ok = s.ok;
  d.qdd = s.qdd;
  d.rear_load = s.load[0], d.front_load = s.load[1];
  d.rear_traction = s.tangential[0], d.front_traction = s.tangential[1];
  d.traction = s.tangential[0] + s.tangential[1];
  for (int w = 0; w < 2; ++w) {
    if (s.tangential[w] == 0.0) continue;
    const double ratio = s.load[w] > 0.0 ? std::abs(s.tangential[w]) / s.load[w] : std::numeric_limits<double>::infinity();
    d.friction_required = std::max(d.friction_required, ratio);
  }
  d.stop_force = s.stop_force;
  d.rail_normal = s.rail_normal;
  d.drive_power = s.contact_power;
  d.dissipation_power = s.dissipation_power;
  d.slip_power = s.slip_power;
  d.rear_vertical_accel = s.normal_accel[0];
  d.front_vertical_accel = s.normal_accel[1];
  return d;
}

double GapAcceleration(const RigidModel& model, Surface surface, Pivot pivot, int wheel, const double* y,
                       const Eigen::Vector4d& qdd) {
  const AxlePoint a = ComputeAxlePoint(model, pivot, wheel, y);
  const StepContactFrame f = SurfaceFrame(model.step, surface, a.position.x(), a.position.y());
  const Eigen::Vector2d acc = a.jacobian * qdd + a.velocity_product;
  const double vt = f.tangent_x * a.velocity.x() + f.tangent_z * a.velocity.y();
  return f.normal_x * acc.x() + f.normal_z * acc.y() + f.curvature_per_m * vt * vt;
}

void ProjectOntoStepContact(const RigidModel& model, const Phase& phase, Pivot pivot, double* y) {
  if (phase.FootWheel() >= 0) return ProjectOntoFoot(model, phase, pivot, y);
  const int w = phase.StepContactWheel();
  if (w < 0) return;
  const double r = model.wheel_radius, xs = model.step.riser_x_m, H = model.step.height_m;
  const Surface s = SurfaceOf(phase, w);
  const double lo = model.OtherOffset(pivot);
  if ((w == 0) == (pivot == Pivot::kRear)) {
    // The step wheel is the pivot: its centre on the circle (or the face line).
    if (s == Surface::kCorner) {
      const StepContactFrame f = model.step.CornerFrame(y[0], y[1]);
      y[0] = xs + r * f.normal_x, y[1] = H + r * f.normal_z;
      const double vn = f.normal_x * y[4] + f.normal_z * y[5];
      y[4] -= vn * f.normal_x, y[5] -= vn * f.normal_z;
    } else {
      y[0] = xs - r;
      y[4] = 0.0;
    }
    // The other wheel on a flat surface: theta from Z + lo sin theta = level + r.
    const Surface so = SurfaceOf(phase, 1 - w);
    if (so == Surface::kGround || so == Surface::kTop) {
      const double level = so == Surface::kTop ? H : 0.0;
      const double sn = (level + r - y[1]) / lo;
      if (std::abs(sn) < 1.0) {
        y[2] = std::asin(sn);
        y[6] = -y[5] / (lo * std::cos(y[2]));
      }
    }
    return;
  }
  // The step wheel is the other one; the pivot stands on a flat surface (its
  // Z is exact): shift X to put the step wheel on the step, then take theta'
  // from the normal velocity keeping the pivot's X' (a driven axle's speed).
  double c, sn;
  PitchCosSin(y[2], c, sn);
  if (s == Surface::kCorner) {
    const double dz = y[1] + lo * sn - H;
    if (std::abs(dz) >= r) return;
    y[0] = xs - std::sqrt(r * r - dz * dz) - lo * c;
    const StepContactFrame f = model.step.CornerFrame(y[0] + lo * c, y[1] + lo * sn);
    const double den = lo * (f.normal_x * sn - f.normal_z * c);
    if (std::abs(den) > 1e-12) y[6] = f.normal_x * y[4] / den;
  } else {
    y[0] = xs - r - lo * c;
    if (std::abs(sn) > 1e-12) y[6] = y[4] / (lo * sn);
  }
}

double StepSlipVelocity(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double rim_speed) {
  const int w = phase.StepContactWheel();
  if (w < 0) return 0.0;
  const AxlePoint a = ComputeAxlePoint(model, pivot, w, y);
  const StepContactFrame f = SurfaceFrame(model.step, SurfaceOf(phase, w), a.position.x(), a.position.y());
  return f.tangent_x * a.velocity.x() + f.tangent_z * a.velocity.y() - rim_speed;
}

CornerGuardValues EvaluateCornerGuards(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y,
                                       const StepContactDynamics& d, double rim_speed, double tire_friction) {
  CornerGuardValues g;
  if (phase.FootWheel() >= 0) {
    EvaluateFootGuards(model, phase, d, rim_speed, g);
    return g;
  }
  const int w = phase.StepContactWheel();
  if (w < 0) return g;
  const AxlePoint a = ComputeAxlePoint(model, pivot, w, y);
  const Surface s = SurfaceOf(phase, w);
  const StepContactFrame f = SurfaceFrame(model.step, s, a.position.x(), a.position.y());
  const double arc = f.tangent_x * a.velocity.x() + f.tangent_z * a.velocity.y();
  if (s == Surface::kCorner) {
    g.value[kCornerRollOver] = a.position.x() - model.step.riser_x_m;
    g.value[kCornerArcStop] = arc;
    g.value[kCornerBelowTop] = a.position.y() - model.step.height_m;
  } else {
    // On the face, reaching the corner's height moving up puts it on the corner;
    // coming down to the ground's height, it lands in the step's foot.
    g.value[kCornerRollOver] = a.position.y() - model.step.height_m;
    g.value[kCornerArcStop] = arc;
    g.value[kFaceDescent] = a.position.y() - model.wheel_radius;
  }
  if (model.Driven(w == 0) && d.drive_wheel == w) {
    g.value[kCornerSlideStart] = tire_friction * d.load[w] - std::abs(d.tangential[w]);
  } else if (model.Driven(w == 0) && phase.corner_slip != CornerSlip::kStick) {
    const double sigma = phase.corner_slip == CornerSlip::kSlideForward ? 1.0 : -1.0;
    g.value[kCornerSlipEnd] = sigma * (arc - rim_speed);
  }
  return g;
}

CornerSlip SlideFor(const StepContactDynamics& d, int step_wheel) {
  return d.tangential[step_wheel] > 0.0 ? CornerSlip::kSlideBackward : CornerSlip::kSlideForward;
}

Phase RollOntoTop(const Phase& phase) {
  Phase p = phase;
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(p, w) == Surface::kCorner) SurfaceOf(p, w) = Surface::kTop;
  p.corner_slip = CornerSlip::kStick;
  return p;
}

CornerLanding LandOnStep(const RigidModel& model, const Phase& before, Pivot pivot, const double* y, int wheel,
                         Surface surface, int drive_wheel, double tire_friction, double rim_speed_mps,
                         double min_rebound_mps, double landing_rim_mps) {
  Phase all = before;
  all.skid = Skid::kNone;
  all.corner_slip = CornerSlip::kStick;
  SurfaceOf(all, wheel) = surface;
  const double tol = 1e-9;
  struct Trial {
    CornerLanding landing;
    bool valid = false;
  };
  auto trial = [&](const Phase& p) {
    Trial tr;
    CornerLanding& l = tr.landing;
    l.phase = p;
    l.pivot = PivotOf(p, pivot);
    std::copy(y, y + kStateSize, l.y_after.begin());
    ChangePivot(model, pivot, l.pivot, l.y_after.data());
    int dw = drive_wheel >= 0 && SurfaceOf(p, drive_wheel) != Surface::kNone ? drive_wheel : -1;
    double rim = rim_speed_mps;
    // simulation.corner_landing_drive = "held": a driven wheel landing on the
    // corner from the air, with no rolling driven wheel closed, holds its rims.
    if (dw < 0 && std::isfinite(landing_rim_mps) && surface == Surface::kCorner &&
        SurfaceOf(p, wheel) == Surface::kCorner && model.Driven(wheel == 0)) {
      dw = wheel;
      rim = landing_rim_mps;
      l.landing_held = true;
    }
    // Restitution at the corner: the landing wheel leaves at e times its
    // approach speed along the normal (a rebound below min_rebound_mps is
    // plastic: a rocking sequence of ever smaller bounces ends in contact).
    std::array<double, 2> separation{0.0, 0.0};
    if (model.corner_restitution > 0.0 && surface == Surface::kCorner && SurfaceOf(p, wheel) == Surface::kCorner) {
      const double approach = -NormalVelocity(model, l.pivot, wheel, surface, l.y_after.data());
      const double rebound = model.corner_restitution * approach;
      if (approach > 0.0 && rebound >= min_rebound_mps) {
        separation[wheel] = rebound;
        l.bounced = true, l.rebound_mps = rebound;
      }
    }
    const StepImpactSolution imp = SolveStepImpact(model, p, l.pivot, l.y_after.data(), dw, tire_friction,
                                                   dw >= 0 ? rim : NAN, separation);
    l.ok = imp.ok;
    if (!imp.ok) return tr;
    for (int i = 0; i < 4; ++i) l.y_after[4 + i] = imp.qd_after(i);
    l.drive_work = imp.drive_work;
    l.slid = imp.slid;
    if (imp.slid && imp.slid_wheel == p.StepContactWheel())
      l.phase.corner_slip = imp.tangential_impulse[imp.slid_wheel] > 0.0 ? CornerSlip::kSlideBackward
                                                                         : CornerSlip::kSlideForward;
    tr.valid = imp.consistent;
    for (int w = 0; w < 2; ++w) {
      const Surface sw = SurfaceOf(all, w);
      if (sw == Surface::kNone) continue;
      if (SurfaceOf(p, w) != Surface::kNone && imp.normal_impulse[w] < -tol) tr.valid = false;
      if (SurfaceOf(p, w) == Surface::kNone && NormalVelocity(model, l.pivot, w, sw, l.y_after.data()) < -tol)
        tr.valid = false;
    }
    // On the face a wheel that rolled in on the ground has left it: it must
    // move up (else it is wedged in the step's foot, foot_contact.hpp). One
    // that arrives from the air, above the ground, may slide down the face.
    if (surface == Surface::kFace && SurfaceOf(p, wheel) == Surface::kFace &&
        SurfaceOf(before, wheel) == Surface::kGround) {
      const AxlePoint a = ComputeAxlePoint(model, l.pivot, wheel, l.y_after.data());
      if (a.velocity.y() <= tol) tr.valid = false;
    }
    return tr;
  };
  Trial chosen = trial(all);
  if (!chosen.valid && all.ContactCount() == 2) {
    for (int open : {1 - wheel, wheel}) {
      Phase p = all;
      SurfaceOf(p, open) = Surface::kNone;
      const Trial t = trial(p);
      if (t.valid) {
        chosen = t;
        // Zeno (docs/model.md section 4): the other wheel, standing before
        // the landing, that the impact would throw up slower than
        // min_rebound_mps (simulation.zeno_velocity) is not released by the
        // impact; the consistent-contact selection that follows decides at
        // the acceleration level whether it stays. Released at ~1e-8 m/s it
        // came back at once, an endless series of events (the "slip" drive's
        // rear landing on the corner beside a slipping front tyre).
        if (open == 1 - wheel && SurfaceOf(before, open) != Surface::kNone &&
            NormalVelocity(model, t.landing.pivot, open, SurfaceOf(all, open), t.landing.y_after.data()) <
                min_rebound_mps) {
          // Kept closed by a frictionless plastic impulse on top of the
          // impact's (both normal velocities 0): small, of the order of the
          // opening speed, and it takes energy out (a projection in the
          // mass metric, not a reset of coordinates).
          CornerLanding& l = chosen.landing;
          SurfaceOf(l.phase, open) = SurfaceOf(all, open);
          const Pivot kept = PivotOf(l.phase, l.pivot);
          ChangePivot(model, l.pivot, kept, l.y_after.data());
          l.pivot = kept;
          const StepImpactSolution close = SolveStepImpact(model, l.phase, l.pivot, l.y_after.data(), -1, tire_friction);
          if (close.ok)
            for (int i = 0; i < 4; ++i) l.y_after[4 + i] = close.qd_after(i);
        }
        break;
      }
    }
  }
  if (!chosen.valid) {
    chosen = trial(all);
    chosen.landing.consistent = false;
  }
  return chosen.landing;
}

}  // namespace stepsynth
