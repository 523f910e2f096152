#include "core/model/rigid_model.hpp"

#include <cmath>
#include <tuple>
#include <limits>

#include "core/model/pitch_trig.hpp"

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector4d;

enum Coordinate { kX = 0, kZ = 1, kTheta = 2, kDelta = 3 };

/// cos and sin of theta: glibc's sincos, which the compiler calls for a
/// std::cos and std::sin of one angle anyway (the same values as the two),
/// the thread's last angle's kept (pitch_trig.hpp).
void CosSin(const RigidModel&, double theta, double& c, double& s) { PitchCosSin(theta, c, s); }

/// Body-frame geometry relative to the pivot axle.
struct PivotGeometry {
  double c, s;     // cos, sin theta
  double gx, gz;   // base COG
  double sx, sz;   // slider
  double rc, rs;   // the rail's direction in the world: cos, sin (theta + phi)
  double along;    // the slider's position along the rail, (s_x, s_z) . (cos phi, sin phi)
  double across;   // and across it, (s_x, s_z) . (-sin phi, cos phi)
};

PivotGeometry GeometryWith(const RigidModel& model, Pivot pivot, const double* y, double c, double s) {
  const double p = model.PivotOffset(pivot);
  PivotGeometry g;
  g.c = c, g.s = s;
  g.gx = model.cog_x - p;
  g.gz = model.cog_y;
  // Along the rail e = (cos phi, sin phi) from its rest point (b_x0, b_y).
  const double cp = model.rail_cos, sp = model.rail_sin;
  g.sx = model.slider_rest - y[kDelta] * cp - p;
  g.sz = model.slider_height - y[kDelta] * sp;
  // R(theta) e; with phi = 0, c * 1 - s * 0 is c exactly (and s likewise).
  g.rc = c * cp - s * sp;
  g.rs = s * cp + c * sp;
  g.along = g.sx * cp + g.sz * sp;
  g.across = g.sz * cp - g.sx * sp;
  return g;
}

PivotGeometry Geometry(const RigidModel& model, Pivot pivot, const double* y) {
  double c, s;
  CosSin(model, y[kTheta], c, s);
  return GeometryWith(model, pivot, y, c, s);
}

/// Adds T_k = 1/2 I (b . q')^2 to the mass matrix and bias, for a row b(theta)
/// whose derivative d b / d theta has only its theta component, db_theta:
/// Lagrange's equations give I b b^T q'' + I b (db . q') theta' on the left
/// (the d/dq term cancels the part of d/dt(b) along theta), so
/// h -= I db_theta theta'^2 b (docs/model.md section 10).
void AddRollingTerm(double inertia, const Vector4d& b, double db_theta, double theta_dot,
                    MassMatrixAndBias& out) {
  if (inertia == 0.0) return;
  out.mass += inertia * b * b.transpose();
  out.bias -= inertia * db_theta * theta_dot * theta_dot * b;
}

/// The wheels' and rotors' spin energy under rolling (docs/model.md section
/// 10): each axle's wheels turn at -v_x / r (v_x its horizontal speed, rigid
/// wheels rolling without slip), and a driven axle's rotor at
/// theta' + G (wheel rate - theta') (the motor is fixed to the body). Rows in
/// q' of the pivot frame: the pivot axle's v_x is X', the other's
/// X' - Lo sin(theta) theta'.
void AddSpinInertia(const RigidModel& model, Pivot pivot, double c, double s, double theta_dot,
                    MassMatrixAndBias& out) {
  const RigidModel::DrivetrainTerms& dt = model.drivetrain;
  const double r = model.wheel_radius, G = dt.gear_ratio;
  for (int axle = 0; axle < 2; ++axle) {
    const bool is_pivot = (axle == 0) == (pivot == Pivot::kRear);
    const double Lo = is_pivot ? 0.0 : model.OtherOffset(pivot);
    const Vector4d vx(1.0, 0.0, -Lo * s, 0.0);  // d v_x / d q'
    const double dvx = -Lo * c;                  // its theta derivative's theta component
    // Wheel rate -v_x / r (the sign of b does not matter to the quadratic form).
    AddRollingTerm(dt.wheel_inertia, vx / r, dvx / r, theta_dot, out);
    // Rotor rate -(G / r) v_x - (G - 1) theta', negated.
    const Vector4d rotor = (G / r) * vx + Vector4d(0.0, 0.0, G - 1.0, 0.0);
    AddRollingTerm(dt.rotor_inertia[axle], rotor, (G / r) * dvx, theta_dot, out);
  }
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
      rail_cos(std::cos(sc.slider.inclination_rad)),
      rail_sin(std::sin(sc.slider.inclination_rad)),
      delta_rear_stop(sc.slider.DeltaAtRearStop()),
      delta_front_stop(sc.slider.DeltaAtFrontStop()),
      friction_smoothing(sc.simulation.friction_smoothing_mps),
      coulomb_rail(sc.simulation.rail_friction_model == RailFriction::kCoulomb),
      corner_landing_held(sc.simulation.corner_landing_drive == CornerLandingDrive::kHeld),
      tire_friction(sc.robot.tire_friction),
      corner_restitution(sc.simulation.corner_restitution),
      traction_arm(sc.simulation.traction_torque == TractionTorque::kExact ? sc.robot.wheel_radius_m : 0.0),
      simple_torque(sc.simulation.traction_torque == TractionTorque::kSimple),
      rear_driven(sc.robot.drive != DriveLayout::kFront),
      front_driven(sc.robot.drive != DriveLayout::kRear),
      tyre_slip(sc.robot.traction == Traction::kSlip),
      drive(sc.robot.drive),
      step{sc.RiserX(), sc.step.height_m, sc.robot.wheel_radius_m} {
  const double M = base_mass, m = slider_mass;
  for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
    const double gx = cog_x - PivotOffset(pivot), gz = cog_y;
    mass_terms.inertia_about_pivot[static_cast<int>(pivot)] = base_inertia + slider_inertia + M * (gx * gx + gz * gz);
  }
  mass_terms.base_weight_neg = -M * kGravity;
  mass_terms.slider_weight = m * kGravity;
  mass_terms.total_weight_neg = -(M + m) * kGravity;

  const Drivetrain& dt = sc.drivetrain;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  DrivetrainTerms& t = drivetrain;
  t.wheel_inertia = dt.WheelInertia(wheel_radius);
  t.gear_ratio = dt.gear_ratio;
  t.rotor_inertia[0] = rear_driven ? dt.rotor_inertia_kgm2 : 0.0;
  t.rotor_inertia[1] = front_driven ? dt.rotor_inertia_kgm2 : 0.0;
  t.spin_inertia = t.wheel_inertia != 0.0 || dt.rotor_inertia_kgm2 != 0.0;
  t.torque_limited = dt.TorqueLimited();
  t.stall_torque_wheel = dt.stall_torque_nm ? dt.gear_ratio * *dt.stall_torque_nm : kNone;
  t.free_speed_wheel = dt.free_speed_radps ? *dt.free_speed_radps / dt.gear_ratio : kNone;
  t.current_torque_wheel =
      dt.current_limit_a ? dt.gear_ratio * *dt.torque_constant_nmpa * *dt.current_limit_a : kNone;
  t.servo = dt.Servo();
  const int driven_axles = (rear_driven ? 1 : 0) + (front_driven ? 1 : 0);
  t.servo_gain = t.servo ? (sc.robot.mass_kg + sc.slider.mass_kg) / (driven_axles * *dt.servo_time_constant_s) : 0.0;

  if (sc.simulation.corner_landing == CornerLandingLaw::kCompliant) {
    CompliantTyre& tyre = compliant_tyre;
    tyre.on = true;
    tyre.stiffness_npm = sc.simulation.corner_tyre_stiffness_npm;
    tyre.slip_smoothing_mps = sc.simulation.corner_tyre_slip_smoothing_mps;
    // The wheel's effective mass along the vertical, 1 / (j M^-1 j^T), of the
    // free robot at the start pose: MuJoCo's tyres are calibrated on the
    // floor contact at its start (mujoco/mjcf_export.cpp, Calibrated), so a
    // damping ratio means the same damping in both engines' terms.
    StateVector y0{};
    y0[kZ] = wheel_radius;
    const MassMatrixAndBias mb = ComputeMassMatrixAndBias(*this, Pivot::kRear, y0.data());
    const Eigen::Matrix4d inverse = mb.mass.inverse();
    for (int w = 0; w < 2; ++w) {
      // The axle's height in the rear-pivot frame: Z, or Z + L sin(theta) for the front.
      const Eigen::Vector4d j(0.0, 1.0, w == 0 ? 0.0 : wheelbase, 0.0);
      const double m_eff = 1.0 / j.dot(inverse * j);
      tyre.damping_nspm[w] = sc.simulation.corner_tyre_damping_ratio * 2.0 * std::sqrt(tyre.stiffness_npm * m_eff);
    }
  }
}

namespace {

/// Every constant of the model but the step's geometry, for SameConstantsBesidesStep.
auto ConstantsBesidesStep(const RigidModel& m) {
  const RigidModel::DrivetrainTerms& d = m.drivetrain;
  const RigidModel::MassTerms& t = m.mass_terms;
  return std::tie(m.base_mass, m.slider_mass, m.total_mass, m.wheelbase, m.wheel_radius, m.cog_x, m.cog_y,
                  m.base_inertia, m.slider_inertia, m.stiffness, m.damping, m.rail_friction, m.slider_rest,
                  m.slider_height, m.rail_cos, m.rail_sin, m.delta_rear_stop, m.delta_front_stop,
                  m.friction_smoothing, m.coulomb_rail, m.tire_friction, m.traction_arm, m.simple_torque,
                  m.rear_driven, m.front_driven, m.tyre_slip, m.corner_landing_held, m.corner_restitution, m.compliant_tyre.on, m.compliant_tyre.stiffness_npm,
                  m.compliant_tyre.damping_nspm[0], m.compliant_tyre.damping_nspm[1], m.compliant_tyre.slip_smoothing_mps, m.drive, d.spin_inertia, d.torque_limited, d.servo, d.servo_gain,
                  d.wheel_inertia, d.rotor_inertia[0], d.rotor_inertia[1], d.gear_ratio, d.stall_torque_wheel,
                  d.free_speed_wheel, d.current_torque_wheel, t.inertia_about_pivot[0], t.inertia_about_pivot[1],
                  t.base_weight_neg, t.slider_weight, t.total_weight_neg);
}

}  // namespace

bool SameConstantsBesidesStep(const RigidModel& a, const RigidModel& b) {
  // 320 bytes: the fields compared above and `step`. A new field changes the
  // size: add it to ConstantsBesidesStep (or to the step's exception), then here.
  static_assert(sizeof(RigidModel) == 368 && sizeof(StepGeometry) == 24 && sizeof(RigidModel::DrivetrainTerms) == 72,
                "RigidModel changed: update ConstantsBesidesStep");
  return ConstantsBesidesStep(a) == ConstantsBesidesStep(b);
}

MassMatrixAndBias ComputeMassMatrixAndBias(const RigidModel& model, Pivot pivot, const double* y) {
  double c, s;
  CosSin(model, y[kTheta], c, s);
  return ComputeMassMatrixAndBias(model, pivot, y, c, s);
}

MassMatrixAndBias ComputeMassMatrixAndBias(const RigidModel& model, Pivot pivot, const double* y, double cos_theta,
                                           double sin_theta) {
  const PivotGeometry g = GeometryWith(model, pivot, y, cos_theta, sin_theta);
  const double M = model.base_mass, m = model.slider_mass;
  const double w = y[4 + kTheta], dd = y[4 + kDelta];
  const double c = g.c, s = g.s;
  // d(position)/d(theta) of the base COG and of the slider: R(theta) (-z, x).
  const double ugx = -c * g.gz - s * g.gx, ugz = -s * g.gz + c * g.gx;
  const double usx = -c * g.sz - s * g.sx, usz = -s * g.sz + c * g.sx;

  MassMatrixAndBias out;
  Matrix4d& A = out.mass;  // every entry is set below
  A(kX, kZ) = A(kZ, kX) = 0.0;
  A(kX, kX) = A(kZ, kZ) = M + m;
  A(kX, kTheta) = A(kTheta, kX) = M * ugx + m * usx;
  A(kZ, kTheta) = A(kTheta, kZ) = M * ugz + m * usz;
  // dS/d(delta) = -R(theta) e, e the rail's body-frame direction.
  A(kX, kDelta) = A(kDelta, kX) = -m * g.rc;
  A(kZ, kDelta) = A(kDelta, kZ) = -m * g.rs;
  const RigidModel::MassTerms& terms = model.mass_terms;
  A(kTheta, kTheta) = terms.inertia_about_pivot[static_cast<int>(pivot)] + m * (g.sx * g.sx + g.sz * g.sz);
  // dS/d(theta) . dS/d(delta) = -(J s) . e: the slider's offset across the rail.
  A(kTheta, kDelta) = A(kDelta, kTheta) = m * g.across;
  A(kDelta, kDelta) = m;

  // Velocity-dependent accelerations at ddq = 0: the base COG's centripetal
  // term, and the slider's centripetal plus Coriolis 2 theta' b_x' e_n with
  // b_x' = -delta' (the term the thesis's rail normal force leaves out) and
  // e_n = R(theta) J e the rail's normal.
  const double w2 = w * w;
  const double abgx = -w2 * (c * g.gx - s * g.gz), abgz = -w2 * (s * g.gx + c * g.gz);
  const double enx = -g.rs, enz = g.rc;
  const double absx = -w2 * (c * g.sx - s * g.sz) - 2.0 * w * dd * enx;
  const double absz = -w2 * (s * g.sx + c * g.sz) - 2.0 * w * dd * enz;
  const double grav = kGravity;

  Vector4d& h = out.bias;
  h(kX) = -(M * abgx + m * absx);
  h(kZ) = terms.total_weight_neg - (M * abgz + m * absz);
  h(kTheta) = terms.base_weight_neg * ugz - terms.slider_weight * usz -
              (M * (ugx * abgx + ugz * abgz) + m * (usx * absx + usz * absz));
  // Along the rail: gravity m g sin(theta + phi), spring, damper and the
  // centrifugal pull m w^2 (s . e) outward along the rail.
  h(kDelta) = terms.slider_weight * g.rs - model.stiffness * y[kDelta] - model.damping * dd - m * w2 * g.along;

  // Newton across the rail: N = m (S'' . e_n + g e_n,z).
  out.rail_normal_row = Vector4d(-m * g.rs, m * g.rc, m * g.along, 0.0);
  out.rail_normal_offset = m * (-w2 * g.across - 2.0 * w * dd + grav * g.rc);
  out.cos_theta = c, out.sin_theta = s;
  if (model.drivetrain.spin_inertia) AddSpinInertia(model, pivot, c, s, w, out);
  return out;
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
  double c, s;
  CosSin(model, y[kTheta], c, s);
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
  com.vx = y[4 + kX] + (M * (-w * gzw) + m * (-w * szw - dd * g.rc)) / Mt;
  com.vz = y[4 + kZ] + (M * (w * gxw) + m * (w * sxw - dd * g.rs)) / Mt;
  return com;
}

void ChangePivot(const RigidModel& model, Pivot from, Pivot to, double* y) {
  if (from == to) return;
  const double Lo = model.OtherOffset(from);  // body x of the new pivot relative to the old
  double c, s;
  CosSin(model, y[kTheta], c, s);
  const double w = y[4 + kTheta];
  y[kX] += Lo * c;
  y[kZ] += Lo * s;
  y[4 + kX] += -Lo * s * w;
  y[4 + kZ] += Lo * c * w;
}

ImpactSolution SolveImpact(const RigidModel& model, const Phase& after, Pivot pivot, const double* y,
                           int drive_wheel) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  double c, s;
  CosSin(model, y[kTheta], c, s);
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
  if (HeldByStopOrLock(after.slider)) {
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
