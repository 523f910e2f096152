#include "core/model/compliant_corner.hpp"

#include <algorithm>
#include <cmath>

#include "core/model/corner_contact.hpp"
#include "core/model/drivetrain.hpp"

namespace stepsynth {
namespace {

constexpr int kThetaCoordinate = 2;  // q = (X, Z, theta, delta)

/// The driven wheel on the ground or the top (its rims are the drive's), or
/// -1. A driven wheel in a zero-load skid counts too, its axle's speed for its
/// rims': dropping the tyre's friction when the skid starts would change the
/// very load whose zero starts and ends the skid, and the two would chatter.
int RollingDrivenFlatWheelOf(const RigidModel& model, const Phase& phase) {
  for (int w = 0; w < 2; ++w) {
    const Surface s = w == 0 ? phase.rear : phase.front;
    if ((s == Surface::kGround || s == Surface::kTop) && model.Driven(w == 0)) return w;
  }
  return -1;
}

}  // namespace

CompliantCornerForce CompliantCornerContact(const RigidModel& model, const Phase& phase, Pivot pivot,
                                            const double* y, double servo_reference_mps) {
  CompliantCornerForce f;
  const int w = phase.CompliantWheel();
  if (w < 0) return f;
  const RigidModel::CompliantTyre& tyre = model.compliant_tyre;
  const AxlePoint a = ComputeAxlePoint(model, pivot, w, y);
  const Eigen::Vector2d d(a.position.x() - model.step.riser_x_m, a.position.y() - model.step.height_m);
  const double dist = d.norm();
  if (!(dist > 0.0)) return f;
  const Eigen::Vector2d n = d / dist;              // corner -> centre
  const Eigen::Vector2d t(n.y(), -n.x());          // forward over the corner
  f.penetration_m = model.wheel_radius - dist;
  f.penetration_rate_mps = -n.dot(a.velocity);
  if (f.penetration_m <= 0.0) return f;
  const double B = tyre.damping_nspm[w];
  f.normal_n = std::max(0.0, tyre.stiffness_npm * f.penetration_m + B * f.penetration_rate_mps);
  if (f.normal_n == 0.0) {
    // The tyre recovers slower than the wheel leaves: no force, and the
    // spring's energy K pen^2 / 2 goes with the damper (the tyre's account
    // stays closed: robot + tyre + dissipated is constant).
    f.dissipation_w = -tyre.stiffness_npm * f.penetration_m * f.penetration_rate_mps;
    return f;
  }
  const int rolling = model.Driven(w == 0) ? RollingDrivenFlatWheelOf(model, phase) : -1;
  if (model.Driven(w == 0) && model.drivetrain.servo) {
    // The speed servo drives this wheel's own motor: its torque is the axle's
    // servo force g (v_ref - v_t) at the rim, v_t the centre's speed along the
    // tangent (the rolling speed of a tyre sticking to the corner), clipped to
    // the motor's window at that wheel speed, and the massless wheel passes it
    // to the corner as far as the tyre's friction allows, |F_t| <= mu N: the
    // flat ground's per-axle servo (SolveServo) with the corner's tangent for
    // the ground's. The motor does its work F_t (v_t + r theta'); no slip loss
    // is counted (the wheel's spin is not a state, as on flat ground).
    const double v_t = t.dot(a.velocity);
    double want = model.drivetrain.servo_gain * (servo_reference_mps - v_t);
    if (model.drivetrain.torque_limited) {
      const TorqueWindow win = AxleTorqueWindow(model, v_t / model.wheel_radius + y[4 + kThetaCoordinate]);
      want = std::clamp(want, win.backward_nm / model.wheel_radius, win.forward_nm / model.wheel_radius);
    }
    const double cap = model.tire_friction * f.normal_n;
    f.tangential_n = std::clamp(want, -cap, cap);
    f.servo_want_n = want;
    f.drive_power_w = f.tangential_n * (v_t + model.traction_arm * y[4 + kThetaCoordinate]);
  } else if (rolling >= 0) {
    const double rim = ComputeAxlePoint(model, pivot, rolling, y).velocity.x();
    f.slip_mps = t.dot(a.velocity) - rim;
    f.tangential_n = -model.tire_friction * f.normal_n * std::tanh(f.slip_mps / tyre.slip_smoothing_mps);
  }
  const Eigen::Vector2d force = f.normal_n * n + f.tangential_n * t;
  f.generalized = a.jacobian.transpose() * force;
  // Through the contact point: the motor holding the rims passes the
  // tangential force's moment about the axle to the body.
  f.generalized(kThetaCoordinate) += model.traction_arm * f.tangential_n;
  // The damper's power B pen'^2 (the force is not clipped here) and the
  // friction's against the slip, -F_t v_slip >= 0.
  f.dissipation_w = B * f.penetration_rate_mps * f.penetration_rate_mps - f.tangential_n * f.slip_mps;
  return f;
}

double CompliantTyreEnergy(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  const int w = phase.CompliantWheel();
  if (w < 0) return 0.0;
  const double pen = -CompliantRelease(model, pivot, w, y);
  return pen > 0.0 ? 0.5 * model.compliant_tyre.stiffness_npm * pen * pen : 0.0;
}

double CompliantRelease(const RigidModel& model, Pivot pivot, int wheel, const double* y) {
  const AxlePoint a = ComputeAxlePoint(model, pivot, wheel, y);
  return std::hypot(a.position.x() - model.step.riser_x_m, a.position.y() - model.step.height_m) -
         model.wheel_radius;
}

double CompliantRollOver(const RigidModel& model, Pivot pivot, int wheel, const double* y) {
  return ComputeAxlePoint(model, pivot, wheel, y).position.x() - model.step.riser_x_m;
}

double CompliantBelowTop(const RigidModel& model, Pivot pivot, int wheel, const double* y) {
  return ComputeAxlePoint(model, pivot, wheel, y).position.y() - model.step.height_m;
}

}  // namespace stepsynth
