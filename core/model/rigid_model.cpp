#include "core/model/rigid_model.hpp"

#include <cmath>
#include <limits>

#include "core/model/hot_path.hpp"
#include "core/model/small_linear_solve.hpp"

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector4d;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

enum Coordinate { kX = 0, kZ = 1, kTheta = 2, kDelta = 3 };

bool SliderFixed(const Phase& phase) { return phase.slider != SliderState::kFree; }

/// Body-frame geometry relative to the pivot axle.
struct PivotGeometry {
  double c, s;     // cos, sin theta
  double gx, gz;   // base COG
  double sx, sz;   // slider
};

PivotGeometry Geometry(const RigidModel& model, Pivot pivot, const double* y) {
  const double p = model.PivotOffset(pivot);
  PivotGeometry g;
  g.c = std::cos(y[kTheta]);
  g.s = std::sin(y[kTheta]);
  g.gx = model.cog_x - p;
  g.gz = model.cog_y;
  g.sx = model.slider_rest - y[kDelta] - p;
  g.sz = model.slider_height;
  return g;
}

}  // namespace

RigidModel::RigidModel(const Scenario& sc)
    : base_mass(sc.robot.mass_kg),
      slider_mass(sc.slider.mass_kg),
      total_mass(sc.robot.mass_kg + sc.slider.mass_kg),
      wheelbase(sc.robot.wheelbase_m),
      wheel_radius(sc.robot.wheel_radius_m),
      cog_x(sc.robot.cog_x_m),
      cog_y(sc.robot.cog_y_m),
      base_inertia(sc.robot.InertiaAboutCog()),
      slider_inertia(sc.slider.inertia_kgm2),
      stiffness(sc.slider.stiffness_npm),
      damping(sc.slider.damping_nspm),
      rail_friction(sc.slider.rail_friction),
      slider_rest(sc.slider.rest_m),
      slider_height(sc.slider.height_m),
      delta_rear_stop(sc.slider.DeltaAtRearStop()),
      delta_front_stop(sc.slider.DeltaAtFrontStop()),
      friction_smoothing(sc.simulation.friction_smoothing_mps),
      tire_friction(sc.robot.tire_friction),
      traction_arm(sc.simulation.traction_torque == TractionTorque::kExact ? sc.robot.wheel_radius_m : 0.0),
      simple_torque(sc.simulation.traction_torque == TractionTorque::kSimple),
      rear_driven(sc.robot.drive != DriveLayout::kFront),
      front_driven(sc.robot.drive != DriveLayout::kRear),
      tyre_slip(sc.robot.traction == Traction::kSlip),
      drive(sc.robot.drive),
      closed_form_solve(HotPath().closed_form_solve),
      step{sc.RiserX(), sc.step.height_m, sc.robot.wheel_radius_m} {}

MassMatrixAndBias ComputeMassMatrixAndBias(const RigidModel& model, Pivot pivot, const double* y) {
  const PivotGeometry g = Geometry(model, pivot, y);
  const double M = model.base_mass, m = model.slider_mass;
  const double w = y[4 + kTheta], dd = y[4 + kDelta];
  const double c = g.c, s = g.s;
  // d(position)/d(theta) of the base COG and of the slider: R(theta) (-z, x).
  const double ugx = -c * g.gz - s * g.gx, ugz = -s * g.gz + c * g.gx;
  const double usx = -c * g.sz - s * g.sx, usz = -s * g.sz + c * g.sx;

  MassMatrixAndBias out;
  Matrix4d& A = out.mass;
  A.setZero();
  A(kX, kX) = A(kZ, kZ) = M + m;
  A(kX, kTheta) = A(kTheta, kX) = M * ugx + m * usx;
  A(kZ, kTheta) = A(kTheta, kZ) = M * ugz + m * usz;
  A(kX, kDelta) = A(kDelta, kX) = -m * c;
  A(kZ, kDelta) = A(kDelta, kZ) = -m * s;
  A(kTheta, kTheta) = model.base_inertia + model.slider_inertia + M * (g.gx * g.gx + g.gz * g.gz) +
                      m * (g.sx * g.sx + g.sz * g.sz);
  A(kTheta, kDelta) = A(kDelta, kTheta) = m * g.sz;
  A(kDelta, kDelta) = m;

  // Velocity-dependent accelerations at ddq = 0: the base COG's centripetal
  // term, and the slider's centripetal plus Coriolis 2 theta' b_x' e_n with
  // b_x' = -delta' (the term the thesis's rail normal force leaves out).
  const double w2 = w * w;
  const double abgx = -w2 * (c * g.gx - s * g.gz), abgz = -w2 * (s * g.gx + c * g.gz);
  const double enx = -s, enz = c;
  const double absx = -w2 * (c * g.sx - s * g.sz) - 2.0 * w * dd * enx;
  const double absz = -w2 * (s * g.sx + c * g.sz) - 2.0 * w * dd * enz;
  const double grav = kGravity;

  Vector4d& h = out.bias;
  h(kX) = -(M * abgx + m * absx);
  h(kZ) = -(M + m) * grav - (M * abgz + m * absz);
  h(kTheta) = -M * grav * ugz - m * grav * usz - (M * (ugx * abgx + ugz * abgz) + m * (usx * absx + usz * absz));
  // Along the rail: gravity, spring, damper and the centrifugal pull m w^2 s_x.
  h(kDelta) = m * grav * s - model.stiffness * y[kDelta] - model.damping * dd - m * w2 * g.sx;

  out.rail_normal_row = Vector4d(-m * s, m * c, m * g.sx, 0.0);
  out.rail_normal_offset = m * (-w2 * g.sz - 2.0 * w * dd + grav * c);
  out.cos_theta = c, out.sin_theta = s;
  return out;
}

/// Generalised directions of the contact forces of a phase whose driven
/// tyres slip: per wheel in contact its normal plus -sigma mu times its
/// traction direction (if driven), then the end stop's. Columns; rear-pivot
/// order: pivot wheel, other wheel, stop.
Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> SlipForceDirections(const RigidModel& model, const Phase& phase,
                                                                      Pivot pivot, const double* y) {
  const double c = std::cos(y[kTheta]), s = std::sin(y[kTheta]);
  const double sigma = phase.slip == Slip::kForward ? 1.0 : -1.0;
  const double Lo = model.OtherOffset(pivot), rt = model.traction_arm;
  const bool pivot_is_rear = pivot == Pivot::kRear;
  const bool touches[2] = {pivot_is_rear ? phase.RearTouches() : phase.FrontTouches(),
                           pivot_is_rear ? phase.FrontTouches() : phase.RearTouches()};
  const bool driven[2] = {model.Driven(pivot_is_rear), model.Driven(!pivot_is_rear)};
  const double lever[2] = {0.0, Lo};
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> W(4, 0);
  for (int k = 0; k < 2; ++k) {
    if (!touches[k]) continue;
    Vector4d w(0.0, 1.0, lever[k] * c, 0.0);
    if (driven[k]) w -= sigma * model.tire_friction * Vector4d(1.0, 0.0, rt - lever[k] * s, 0.0);
    W.conservativeResize(4, W.cols() + 1);
    W.col(W.cols() - 1) = w;
  }
  if (SliderFixed(phase)) {
    W.conservativeResize(4, W.cols() + 1);
    W.col(W.cols() - 1) = Vector4d(0.0, 0.0, 0.0, 1.0);
  }
  return W;
}

Dynamics SolveDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                       const double* y, double rim_speed_mps) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const double c = mb.cos_theta, s = mb.sin_theta;
  const double L = model.wheelbase;
  const double rt = model.traction_arm;
  const int contacts = phase.ContactCount();
  const bool pivot_is_rear = pivot == Pivot::kRear;
  const bool pivot_touches = pivot_is_rear ? phase.RearTouches() : phase.FrontTouches();
  const bool pivot_driven = model.Driven(pivot_is_rear);
  const bool two = contacts == 2;
  const bool skid = phase.skid != Skid::kNone;
  const bool slipping = !skid && phase.slip != Slip::kNone && contacts > 0;
  // A driven wheel in contact whose axle follows the profile (not skidding or slipping).
  const bool prescribed = !skid && !slipping && ((two) || (contacts == 1 && pivot_touches && pivot_driven));
  const bool slider_fixed = SliderFixed(phase);

  // Which accelerations are known, and their values.
  std::array<bool, 4> known{};
  Vector4d qdd_known = Vector4d::Zero();
  known[kZ] = contacts > 0;
  known[kTheta] = two;
  known[kX] = prescribed;
  qdd_known(kX) = prescribed ? accel : 0.0;
  known[kDelta] = slider_fixed;

  // Equations: combinations of the dynamics rows in which the unknown contact
  // forces cancel. A row per free coordinate.
  int free_index[4];
  Eigen::Matrix<double, 4, 4> weights = Eigen::Matrix<double, 4, 4>::Zero();
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (!known[i]) free_index[n++] = i;
  for (int k = 0; k < n; ++k) weights(k, free_index[k]) = 1.0;
  if (contacts == 1 && prescribed) {
    // theta row minus r times X row: moment balance about the contact point.
    for (int k = 0; k < n; ++k)
      if (free_index[k] == kTheta) weights(k, kX) = -rt;
  }
  if (contacts == 1 && skid) {
    // The only (driven) wheel skids at zero load: X is free and the Z row,
    // with no normal force left in it, becomes an equation.
    for (int k = 0; k < n; ++k) {
      if (free_index[k] == kX) {
        weights.row(k).setZero();
        weights(k, kZ) = 1.0;
      }
      if (free_index[k] == kTheta) weights(k, kX) = -rt;
    }
  }
  if (two && skid) {
    // X is free; its row defines the traction. Replace it by the moment
    // balance that makes the skidding wheel's load zero.
    for (int k = 0; k < n; ++k) {
      if (free_index[k] != kX) continue;
      weights.row(k).setZero();
      weights(k, kTheta) = 1.0;
      if (phase.skid == Skid::kRear) {  // rear (pivot) load zero: all load on the front
        weights(k, kZ) = -L * c;
        weights(k, kX) = -rt;
      } else {  // front load zero: the front's traction acts a height L s above the rear contact
        weights(k, kX) = -(rt - L * s);
      }
    }
  }

  // Tyre slip: X is free and every driven contact passes -sigma mu N with its
  // normal force N. The equations are the combinations of rows orthogonal to
  // every contact force's generalised direction (the complement of their span).
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> slip_dirs;
  if (slipping) {
    slip_dirs = SlipForceDirections(model, phase, pivot, y);
    const Matrix4d Q = Eigen::HouseholderQR<Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3>>(slip_dirs).householderQ();
    for (int k = 0; k < n; ++k) weights.row(k) = Q.col(slip_dirs.cols() + k).transpose();
  }

  Vector4d h = mb.bias;
  const bool driven_contact = prescribed || skid;
  if (model.simple_torque && prescribed) h(kTheta) += model.wheel_radius * model.total_mass * accel;

  Dynamics d;
  // Coulomb rail friction -mu |N| sign(delta'), sign smoothed by tanh; N
  // depends on the accelerations, so it enters the delta row of the system.
  const double fric_t = (model.rail_friction > 0.0 && !slider_fixed)
                            ? std::tanh(y[4 + kDelta] / model.friction_smoothing)
                            : 0.0;
  double sigma = 1.0;
  Vector4d residual;
  for (int pass = 0; pass < 2; ++pass) {
    Matrix4d A = mb.mass;
    Vector4d hh = h;
    if (fric_t != 0.0) {
      const double f = model.rail_friction * sigma * fric_t;
      A.row(kDelta) += f * mb.rail_normal_row.transpose();
      hh(kDelta) -= f * mb.rail_normal_offset;
    }
    Vector4d qdd = qdd_known;
    if (n > 0) {
      const Vector4d rhs_full = hh - A * qdd_known;
      Matrix4d Ar;
      Vector4d br, sol;
      for (int i = 0; i < n; ++i) {
        br(i) = weights.row(i).dot(rhs_full);
        for (int j = 0; j < n; ++j) Ar(i, j) = weights.row(i).dot(A.col(free_index[j]));
      }
      if (model.closed_form_solve) {
        SolveSmallSystem(n, Ar, br, sol);
      } else {
        sol.head(n) = SmallMatrix(Ar.topLeftCorner(n, n)).partialPivLu().solve(SmallVector(br.head(n)));
      }
      for (int j = 0; j < n; ++j) qdd(free_index[j]) = sol(j);
      if (!sol.head(n).allFinite()) d.ok = false;
    }
    d.qdd = qdd;
    residual = A * qdd - hh;
    d.rail_normal = mb.rail_normal_row.dot(qdd) + mb.rail_normal_offset;
    if (fric_t == 0.0 || sigma * d.rail_normal >= 0.0) break;
    sigma = -1.0;
  }

  // Decode the contact forces from the residuals (generalised constraint forces).
  double pivot_load = 0.0, other_load = 0.0, pivot_traction = 0.0, other_traction = 0.0;
  double F = driven_contact ? residual(kX) : 0.0;
  if (slipping) {
    // residual = W N: the normal forces, and each driven tyre's friction.
    const Eigen::VectorXd N = slip_dirs.colPivHouseholderQr().solve(residual);
    const double sigma = phase.slip == Slip::kForward ? 1.0 : -1.0;
    const bool other_touches = pivot_is_rear ? phase.FrontTouches() : phase.RearTouches();
    int col = 0;
    if (pivot_touches) pivot_load = N(col++);
    if (other_touches) other_load = N(col++);
    if (slider_fixed) d.stop_force = N(col);
    pivot_traction = pivot_driven ? -sigma * model.tire_friction * pivot_load : 0.0;
    other_traction = model.Driven(!pivot_is_rear) ? -sigma * model.tire_friction * other_load : 0.0;
    F = pivot_traction + other_traction;
  } else if (contacts == 1) {
    if (pivot_touches) {
      pivot_load = skid ? 0.0 : residual(kZ);
      pivot_traction = F;
    }
  } else if (two) {
    const double n_total = residual(kZ);
    const double res_theta = residual(kTheta);
    const bool rear_only = model.drive == DriveLayout::kRear || phase.skid == Skid::kRear;
    const bool front_only = model.drive == DriveLayout::kFront || phase.skid == Skid::kFront;
    if (rear_only) {
      other_load = (res_theta - rt * F) / (L * c);
      pivot_traction = F;
    } else if (front_only) {
      other_load = (res_theta - (rt - L * s) * F) / (L * c);
      other_traction = F;
    } else {
      // All-wheel drive: the split between the axles is statically
      // indeterminate for rigid wheels; take equal friction utilisation.
      const double u = n_total != 0.0 ? F / n_total : 0.0;
      other_load = (res_theta - rt * F) / (L * (c - s * u));
      other_traction = u * other_load;
      pivot_traction = F - other_traction;
    }
    pivot_load = n_total - other_load;
    if (phase.skid == Skid::kRear) pivot_load = 0.0;   // exact by construction; kill round-off
    if (phase.skid == Skid::kFront) other_load = 0.0;
  }
  if (slider_fixed && !slipping) d.stop_force = residual(kDelta);

  if (pivot_is_rear) {
    d.rear_load = pivot_load, d.front_load = other_load;
    d.rear_traction = pivot_traction, d.front_traction = other_traction;
  } else {
    d.front_load = pivot_load, d.rear_load = other_load;
    d.front_traction = pivot_traction, d.rear_traction = other_traction;
  }
  d.traction = F;
  double driven_load = 0.0;
  if (model.rear_driven && phase.RearTouches()) driven_load += d.rear_load;
  if (model.front_driven && phase.FrontTouches()) driven_load += d.front_load;
  if (F == 0.0) d.friction_required = 0.0;
  else d.friction_required = driven_load > 0.0 ? std::abs(F) / driven_load : std::numeric_limits<double>::infinity();

  // Power of the drive forces: the generalised force of the traction dotted
  // with the velocities (theta' = 0 whenever both wheels touch).
  const double* qd = y + 4;
  d.drive_power = F * (qd[kX] + rt * qd[kTheta]);
  if (slipping) {
    // The motor turns the rims at rim_speed: it does F (rim + r theta'); the
    // rest of F's power, F (axle speed - rim), is lost in the slip.
    d.drive_power = F * (rim_speed_mps + rt * qd[kTheta]);
    d.slip_power = -F * (qd[kX] - rim_speed_mps);
  }
  if (model.simple_torque && prescribed) d.drive_power += model.wheel_radius * model.total_mass * accel * qd[kTheta];
  d.dissipation_power = model.damping * qd[kDelta] * qd[kDelta] +
                        model.rail_friction * std::abs(d.rail_normal) * fric_t * qd[kDelta] + d.slip_power;

  // Vertical accelerations of both axles.
  const double Lo = model.OtherOffset(pivot);
  const double zdd_pivot = d.qdd(kZ);
  const double zdd_other = d.qdd(kZ) + Lo * (c * d.qdd(kTheta) - s * qd[kTheta] * qd[kTheta]);
  d.rear_vertical_accel = pivot_is_rear ? zdd_pivot : zdd_other;
  d.front_vertical_accel = pivot_is_rear ? zdd_other : zdd_pivot;
  if (!d.ok || !d.qdd.allFinite()) d.ok = false;
  return d;
}

double MechanicalEnergy(const RigidModel& model, Pivot pivot, const double* y) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const Eigen::Map<const Vector4d> qd(y + 4);
  const PivotGeometry g = Geometry(model, pivot, y);
  const double z_cog = y[kZ] + g.s * g.gx + g.c * g.gz;
  const double z_slider = y[kZ] + g.s * g.sx + g.c * g.sz;
  return 0.5 * qd.dot(mb.mass * qd) + kGravity * (model.base_mass * z_cog + model.slider_mass * z_slider) +
         0.5 * model.stiffness * y[kDelta] * y[kDelta];
}

BothWheels ComputeWheels(const RigidModel& model, Pivot pivot, const double* y) {
  const double c = std::cos(y[kTheta]), s = std::sin(y[kTheta]);
  const double Lo = model.OtherOffset(pivot);
  const double w = y[4 + kTheta];
  WheelKinematics p{y[kX], y[kZ], y[4 + kX], y[4 + kZ]};
  WheelKinematics o{y[kX] + Lo * c, y[kZ] + Lo * s, y[4 + kX] - Lo * s * w, y[4 + kZ] + Lo * c * w};
  return pivot == Pivot::kRear ? BothWheels{p, o} : BothWheels{o, p};
}

WheelKinematics ComputeCentreOfMass(const RigidModel& model, Pivot pivot, const double* y) {
  const PivotGeometry g = Geometry(model, pivot, y);
  const double M = model.base_mass, m = model.slider_mass, Mt = model.total_mass;
  const double w = y[4 + kTheta], dd = y[4 + kDelta];
  const double gxw = g.c * g.gx - g.s * g.gz, gzw = g.s * g.gx + g.c * g.gz;
  const double sxw = g.c * g.sx - g.s * g.sz, szw = g.s * g.sx + g.c * g.sz;
  WheelKinematics com;
  com.x = y[kX] + (M * gxw + m * sxw) / Mt;
  com.z = y[kZ] + (M * gzw + m * szw) / Mt;
  // d/dt R v = w R J v; slider also moves along the rail at -dd.
  com.vx = y[4 + kX] + (M * (-w * gzw) + m * (-w * szw - dd * g.c)) / Mt;
  com.vz = y[4 + kZ] + (M * (w * gxw) + m * (w * sxw - dd * g.s)) / Mt;
  return com;
}

void ChangePivot(const RigidModel& model, Pivot from, Pivot to, double* y) {
  if (from == to) return;
  const double Lo = model.OtherOffset(from);  // body x of the new pivot relative to the old
  const double c = std::cos(y[kTheta]), s = std::sin(y[kTheta]);
  const double w = y[4 + kTheta];
  y[kX] += Lo * c;
  y[kZ] += Lo * s;
  y[4 + kX] += -Lo * s * w;
  y[4 + kZ] += Lo * c * w;
}

ImpactSolution SolveImpact(const RigidModel& model, const Phase& after, Pivot pivot, const double* y,
                           int drive_wheel) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const double c = std::cos(y[kTheta]), s = std::sin(y[kTheta]);
  const double Lo = model.OtherOffset(pivot);
  const double rt = model.traction_arm;
  const bool pivot_is_rear = pivot == Pivot::kRear;
  const bool pivot_touches = pivot_is_rear ? after.RearTouches() : after.FrontTouches();
  const bool other_touches = pivot_is_rear ? after.FrontTouches() : after.RearTouches();
  const int pivot_wheel = pivot_is_rear ? 0 : 1;

  // Impulse directions B (generalised) and constraint rows J, with targets.
  using Vec = Eigen::Vector4d;
  std::array<Vec, 4> B, J;
  std::array<double, 4> target{};
  std::array<int, 4> role{};  // 0 pivot normal, 1 other normal, 2 traction, 3 stop
  int n = 0;
  const Eigen::Map<const Vec> qd(y + 4);
  if (pivot_touches) {
    B[n] = J[n] = Vec(0, 1, 0, 0);
    target[n] = 0.0, role[n++] = 0;
  }
  if (other_touches) {
    B[n] = J[n] = Vec(0, 1, Lo * c, 0);
    target[n] = 0.0, role[n++] = 1;
  }
  // One horizontal constraint for the drive: the driven axle that was
  // rolling keeps its horizontal velocity. Undriven wheels roll freely and a
  // wheel arriving from the air has no speed to hold: no horizontal impulse.
  int drive_row = -1;
  if (after.skid == Skid::kNone && drive_wheel >= 0 && model.Driven(drive_wheel == 0)) {
    if (drive_wheel == pivot_wheel && pivot_touches) {
      B[n] = Vec(1, 0, rt, 0);
      J[n] = Vec(1, 0, 0, 0);
      target[n] = qd.dot(J[n]), drive_row = n, role[n++] = 2;
    } else if (drive_wheel != pivot_wheel && other_touches) {
      B[n] = Vec(1, 0, rt - Lo * s, 0);
      J[n] = Vec(1, 0, -Lo * s, 0);
      target[n] = qd.dot(J[n]), drive_row = n, role[n++] = 2;
    }
  }
  if (after.slider != SliderState::kFree) {
    B[n] = J[n] = Vec(0, 0, 0, 1);
    target[n] = 0.0, role[n++] = 3;
  }

  const int size = 4 + n;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8> K(size, size);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1> rhs(size);
  K.setZero();
  K.topLeftCorner<4, 4>() = mb.mass;
  rhs.head<4>() = mb.mass * qd;  // unknowns: qd_after and impulses
  for (int k = 0; k < n; ++k) {
    K.block<4, 1>(0, 4 + k) = -B[k];
    K.block<1, 4>(4 + k, 0) = J[k].transpose();
    rhs(4 + k) = target[k];
  }
  const auto sol = K.partialPivLu().solve(rhs).eval();
  ImpactSolution out;
  out.ok = sol.allFinite();
  out.qd_after = sol.head<4>();
  for (int k = 0; k < n; ++k) {
    const double impulse = sol(4 + k);
    if (role[k] == 0) (pivot_is_rear ? out.rear_impulse : out.front_impulse) = impulse;
    if (role[k] == 1) (pivot_is_rear ? out.front_impulse : out.rear_impulse) = impulse;
    if (role[k] == 3) out.stop_impulse = impulse;
  }
  // Work of an impulse: impulse times the mean of the velocities before and
  // after along its direction.
  if (drive_row >= 0) {
    out.drive_impulse = sol(4 + drive_row);
    out.drive_direction = B[drive_row];
    out.drive_work = out.drive_impulse * B[drive_row].dot(0.5 * (qd + out.qd_after));
  }
  const double vz_pivot = out.qd_after(1);
  const double vz_other = out.qd_after(1) + Lo * c * out.qd_after(2);
  out.rear_vertical_velocity = pivot_is_rear ? vz_pivot : vz_other;
  out.front_vertical_velocity = pivot_is_rear ? vz_other : vz_pivot;
  return out;
}

}  // namespace stepsynth
