// Specification of the step as a contact (core/model/corner_contact.*): a rigid
// disk at a step's corner against its closed form, and the robot's
// constrained dynamics and impacts on the corner checked by balance laws, by
// a second derivation in a polar coordinate and against SolveDynamics on
// flat ground.
#include "core/model/corner_contact.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector4d;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// ---------------------------------------------------------------------------
// A single rigid disk (mass m, inertia I about its centre, radius r) meeting
// the corner of a step of height h < r. Coordinates q = (x, z, phi, unused),
// phi counter-clockwise, so rolling forward on flat ground is x' = -r phi'.
// The corner is at (0, h).

struct Disk {
  double mass = 1.3, inertia = 0.5 * 1.3 * 0.05 * 0.05, radius = 0.05, step = 0.3 * 0.05;
  double mu = 10.0;
  StepGeometry Step() const { return StepGeometry{0.0, step, radius}; }
  Matrix4d Mass() const { return Vector4d(mass, mass, inertia, 1.0).asDiagonal(); }
  Vector4d Gravity() const { return Vector4d(0.0, -mass * kGravity, 0.0, 0.0); }
};

/// Rows of the disk on the corner: contact normal, and either rolling (the
/// contact point's tangential velocity P'.t + r phi' held) or sliding with
/// friction mu N against the slip sign `slide` (+1 slipping forward).
struct DiskRows {
  ConstraintSet set;
  StepContactFrame frame;
  Vector4d tangent_row;
};
DiskRows CornerRows(const Disk& disk, const double* s, bool accel_level, double slide) {
  DiskRows out;
  out.frame = disk.Step().CornerFrame(s[0], s[1]);
  const StepContactFrame& f = out.frame;
  const Vector2d n(f.normal_x, f.normal_z), t(f.tangent_x, f.tangent_z), v(s[4], s[5]);
  out.tangent_row = Vector4d(t.x(), t.y(), disk.radius, 0.0);
  ConstraintRow normal;
  normal.jacobian = normal.direction = Vector4d(n.x(), n.y(), 0.0, 0.0);
  // gap'' = n.P'' + (t.v)^2 / d = 0 (the normal turns as the disk rolls).
  if (accel_level) normal.target = -f.curvature_per_m * t.dot(v) * t.dot(v);
  if (slide != 0.0) normal.direction -= slide * disk.mu * out.tangent_row;
  out.set.Add(normal);
  if (slide == 0.0) {
    ConstraintRow roll;
    roll.jacobian = roll.direction = out.tangent_row;  // rolling is workless
    // d/dt of the tangent: -kappa (t.v) n, so d/dt(t.v) = t.P'' - kappa (t.v)(n.v).
    if (accel_level) roll.target = f.curvature_per_m * t.dot(v) * n.dot(v);
    out.set.Add(roll);
  }
  ConstraintRow unused;
  unused.jacobian = unused.direction = Vector4d(0, 0, 0, 1);
  out.set.Add(unused);
  return out;
}

/// Velocities after the disk, rolling at v on the ground, meets the corner:
/// plastic in the normal, sticking if the impulse ratio allows, else sliding.
struct DiskImpact {
  std::array<double, 8> state{};
  double normal_impulse = 0.0, tangential_impulse = 0.0;
  bool slid = false;
};
DiskImpact HitCorner(const Disk& disk, double v) {
  const double r = disk.radius, h = disk.step;
  DiskImpact out;
  double* s = out.state.data();
  s[0] = -std::sqrt(r * r - (r - h) * (r - h));
  s[1] = r;
  s[4] = v;
  s[6] = -v / r;
  const Vector4d qd(s[4], s[5], s[6], s[7]);
  DiskRows rows = CornerRows(disk, s, false, 0.0);
  ConstrainedSolution sol = SolveConstrained(disk.Mass(), disk.Mass() * qd, rows.set);
  out.normal_impulse = sol.multipliers[0];
  out.tangential_impulse = sol.multipliers[1];
  if (std::abs(out.tangential_impulse) > disk.mu * out.normal_impulse) {
    const double sign = out.tangential_impulse > 0.0 ? 1.0 : -1.0;
    rows = CornerRows(disk, s, false, -sign);  // friction along sign: the slip is the other way
    sol = SolveConstrained(disk.Mass(), disk.Mass() * qd, rows.set);
    out.normal_impulse = sol.multipliers[0];
    out.tangential_impulse = sign * disk.mu * out.normal_impulse;
    out.slid = true;
  }
  for (int i = 0; i < 4; ++i) s[4 + i] = sol.x(i);
  return out;
}

enum class DiskFate { kRolledOver, kFellBack, kLostContact, kUndecided };
const char* Name(DiskFate f) {
  switch (f) {
    case DiskFate::kRolledOver: return "rolled over";
    case DiskFate::kFellBack: return "fell back";
    case DiskFate::kLostContact: return "lost contact";
    case DiskFate::kUndecided: return "undecided";
  }
  return "?";
}

struct DiskRun {
  DiskFate fate = DiskFate::kUndecided;
  int slides = 0;                 // stick -> slide transitions
  double max_friction_ratio = 0;  // |F| / N while rolling
  double max_energy_error = 0;    // J, while rolling (conserved: rolling is workless)
};

/// Integrates the disk on the corner (RK4, 10 us steps) from the state after
/// the impact, switching between rolling and sliding by Coulomb's law, until
/// it rolls over (centre above the corner), falls back (arc speed reverses)
/// or loses contact (normal force reaches zero).
DiskRun RollOnCorner(const Disk& disk, std::array<double, 8> s, bool sliding_at_start) {
  const double dt = 1e-5;
  double slide = 0.0;
  auto slip_of = [&](const std::array<double, 8>& y) {
    const StepContactFrame f = disk.Step().CornerFrame(y[0], y[1]);
    return f.tangent_x * y[4] + f.tangent_z * y[5] + disk.radius * y[6];
  };
  if (sliding_at_start) slide = slip_of(s) > 0.0 ? 1.0 : -1.0;
  auto energy = [&](const std::array<double, 8>& y) {
    return 0.5 * disk.mass * (y[4] * y[4] + y[5] * y[5]) + 0.5 * disk.inertia * y[6] * y[6] +
           disk.mass * kGravity * y[1];
  };
  struct Eval {
    std::array<double, 8> ydot{};
    double normal = 0.0, tangential = 0.0;
  };
  auto rhs = [&](const std::array<double, 8>& y) {
    const DiskRows rows = CornerRows(disk, y.data(), true, slide);
    const ConstrainedSolution sol = SolveConstrained(disk.Mass(), disk.Gravity(), rows.set);
    Eval e;
    for (int i = 0; i < 4; ++i) e.ydot[i] = y[4 + i], e.ydot[4 + i] = sol.x(i);
    e.normal = sol.multipliers[0];
    e.tangential = slide == 0.0 ? sol.multipliers[1] : -slide * disk.mu * e.normal;
    return e;
  };
  DiskRun run;
  double e_ref = energy(s);
  for (int step = 0; step < 200000; ++step) {
    const Eval e0 = rhs(s);
    if (e0.normal <= 0.0) {
      run.fate = DiskFate::kLostContact;
      return run;
    }
    if (slide == 0.0) {
      run.max_friction_ratio = std::max(run.max_friction_ratio, std::abs(e0.tangential) / e0.normal);
      run.max_energy_error = std::max(run.max_energy_error, std::abs(energy(s) - e_ref));
      if (std::abs(e0.tangential) > disk.mu * e0.normal) {
        slide = e0.tangential > 0.0 ? -1.0 : 1.0;  // it starts slipping against the force it lacks
        ++run.slides;
        continue;
      }
    }
    std::array<double, 8> k[4], tmp;
    k[0] = e0.ydot;
    for (int stage = 1; stage < 4; ++stage) {
      const double c = stage == 3 ? 1.0 : 0.5;
      for (int i = 0; i < 8; ++i) tmp[i] = s[i] + c * dt * k[stage - 1][i];
      k[stage] = rhs(tmp).ydot;
    }
    const double slip_before = slip_of(s);
    for (int i = 0; i < 8; ++i) s[i] += dt / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    if (slide != 0.0 && slip_of(s) * slip_before <= 0.0) {
      // The slip stopped: roll again (the rim speed is made exact).
      const StepContactFrame f = disk.Step().CornerFrame(s[0], s[1]);
      s[6] = -(f.tangent_x * s[4] + f.tangent_z * s[5]) / disk.radius;
      slide = 0.0;
      e_ref = energy(s);
    }
    const StepContactFrame f = disk.Step().CornerFrame(s[0], s[1]);
    if (f.corner_angle_rad <= 0.0) {
      run.fate = DiskFate::kRolledOver;
      return run;
    }
    if (f.tangent_x * s[4] + f.tangent_z * s[5] <= 0.0) {
      run.fate = DiskFate::kFellBack;
      return run;
    }
  }
  return run;
}

/// Closed form: angular momentum about the corner is kept by the sticking
/// impact, m v (r - h) + I v / r = (I + m r^2) w'; the disk then climbs if
/// 1/2 (I + m r^2) w'^2 exceeds m g h.
double StickingThresholdSpeed(const Disk& d) {
  const double j = d.inertia + d.mass * d.radius * d.radius;
  const double w_needed = std::sqrt(2.0 * d.mass * kGravity * d.step / j);
  return w_needed * j / (d.mass * (d.radius - d.step) + d.inertia / d.radius);
}
/// Closed form without friction: the spin plays no part, the centre keeps
/// only its velocity along the tangent, v cos psi0, and must rise h.
double FrictionlessThresholdSpeed(const Disk& d) {
  const double cos_psi0 = (d.radius - d.step) / d.radius;
  return std::sqrt(2.0 * kGravity * d.step) / cos_psi0;
}

TEST(CornerDisk, StickingImpactKeepsAngularMomentumAboutTheCorner) {
  const Disk disk;
  const double v = 0.4, r = disk.radius, h = disk.step;
  const DiskImpact hit = HitCorner(disk, v);
  ASSERT_FALSE(hit.slid);
  const double j = disk.inertia + disk.mass * r * r;
  const double w_expected = (disk.mass * v * (r - h) + disk.inertia * v / r) / j;  // clockwise
  EXPECT_NEAR(-hit.state[6], w_expected, 1e-12);
  const StepContactFrame f = disk.Step().CornerFrame(hit.state[0], hit.state[1]);
  EXPECT_NEAR(f.normal_x * hit.state[4] + f.normal_z * hit.state[5], 0.0, 1e-12);  // plastic
  EXPECT_NEAR(f.tangent_x * hit.state[4] + f.tangent_z * hit.state[5], r * w_expected, 1e-12);
  // Normal impulse m v sin psi0 stops the approach.
  const double sin_psi0 = std::sqrt(1.0 - std::pow((r - h) / r, 2));
  EXPECT_NEAR(hit.normal_impulse, disk.mass * v * sin_psi0, 1e-12);
}

TEST(CornerDisk, ClimbsExactlyWhenItsKineticEnergyAllows) {
  const Disk disk;  // mu = 10: friction never limits
  const double v_star = StickingThresholdSpeed(disk);
  for (double factor : {0.98, 0.995, 1.005, 1.02, 1.1}) {
    const DiskImpact hit = HitCorner(disk, factor * v_star);
    ASSERT_FALSE(hit.slid);
    const DiskRun run = RollOnCorner(disk, hit.state, false);
    EXPECT_EQ(std::string(Name(run.fate)), factor > 1.0 ? "rolled over" : "fell back") << "v/v* = " << factor;
    EXPECT_EQ(run.slides, 0);
    EXPECT_LT(run.max_energy_error, 1e-9);  // rolling on the corner is workless
  }
}

TEST(CornerDisk, WithoutFrictionOnlyTheTangentialVelocityClimbs) {
  Disk disk;
  disk.mu = 0.0;
  const double v0 = FrictionlessThresholdSpeed(disk);
  ASSERT_GT(v0, StickingThresholdSpeed(disk));  // friction helps: the spin pushes it up
  for (double factor : {0.995, 1.005}) {
    const DiskImpact hit = HitCorner(disk, factor * v0);
    ASSERT_TRUE(hit.slid);
    EXPECT_EQ(hit.tangential_impulse, 0.0);
    const DiskRun run = RollOnCorner(disk, hit.state, true);
    EXPECT_EQ(std::string(Name(run.fate)), factor > 1.0 ? "rolled over" : "fell back") << "v/v0 = " << factor;
  }
  // Between the two thresholds friction decides.
  const double between = 0.5 * (v0 + StickingThresholdSpeed(disk));
  const DiskImpact hit = HitCorner(disk, between);
  EXPECT_EQ(RollOnCorner(disk, hit.state, true).fate, DiskFate::kFellBack);
  Disk grippy;
  const DiskImpact hit2 = HitCorner(grippy, between);
  EXPECT_EQ(RollOnCorner(grippy, hit2.state, false).fate, DiskFate::kRolledOver);
}

TEST(CornerDisk, FrictionRequiredMatchesTheClosedFormAndLimitsTheClimb) {
  Disk disk;
  const double v = 1.05 * StickingThresholdSpeed(disk);
  const double r = disk.radius, h = disk.step, m = disk.mass, I = disk.inertia, j = I + m * r * r;
  // Closed form along the roll: psi from psi0 to 0, psi'^2 from energy,
  // F_t = I m g sin psi / (m r^2 + I) (the corner decelerates the spin),
  // N = m g cos psi - m r psi'^2.
  const double cos_psi0 = (r - h) / r, psi0 = std::acos(cos_psi0);
  const double w0 = (m * v * (r - h) + I * v / r) / j;
  double ratio_max = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double psi = psi0 * i / 2000.0;
    const double w2 = w0 * w0 + 2.0 * m * kGravity * r / j * (cos_psi0 - std::cos(psi));
    const double ft = I * m * kGravity * std::sin(psi) / (m * r * r + I);
    const double n = m * kGravity * std::cos(psi) - m * r * w2;
    ratio_max = std::max(ratio_max, ft / n);
  }
  const DiskImpact hit = HitCorner(disk, v);
  const double impact_ratio = std::abs(hit.tangential_impulse) / hit.normal_impulse;
  const DiskRun run = RollOnCorner(disk, hit.state, false);
  EXPECT_NEAR(run.max_friction_ratio, ratio_max, 1e-3 * ratio_max);
  // Just enough friction: it rolls over without slipping.
  disk.mu = 1.01 * std::max(ratio_max, impact_ratio);
  const DiskImpact hit_enough = HitCorner(disk, v);
  EXPECT_FALSE(hit_enough.slid);
  const DiskRun enough = RollOnCorner(disk, hit_enough.state, false);
  EXPECT_EQ(enough.fate, DiskFate::kRolledOver);
  EXPECT_EQ(enough.slides, 0);
  // Below the impact's ratio the impact slides on the cone's edge.
  disk.mu = 0.9 * impact_ratio;
  const DiskImpact hit_slides = HitCorner(disk, v);
  EXPECT_TRUE(hit_slides.slid);
  EXPECT_NEAR(std::abs(hit_slides.tangential_impulse), disk.mu * hit_slides.normal_impulse, 1e-12);
}

TEST(CornerDisk, TooFastItLeavesTheCorner) {
  const Disk disk;
  const double r = disk.radius, h = disk.step, m = disk.mass, I = disk.inertia, j = I + m * r * r;
  // Contact is lost at once when r w'^2 > g cos psi0.
  const double w_fly = std::sqrt(kGravity * (r - h) / r / r);
  const double v_fly = w_fly * j / (m * (r - h) + I / r);
  EXPECT_EQ(RollOnCorner(disk, HitCorner(disk, 1.01 * v_fly).state, false).fate, DiskFate::kLostContact);
  EXPECT_NE(RollOnCorner(disk, HitCorner(disk, 0.99 * v_fly).state, false).fate, DiskFate::kLostContact);
}

// ---------------------------------------------------------------------------
// The robot.

Scenario Robot(DriveLayout drive) {
  Scenario sc;  // the thesis's final robot
  sc.robot.drive = drive;
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  return sc;
}

struct Points {
  Vector2d g, s, vg, vs;
};
Points WorldPoints(const RigidModel& m, Pivot pivot, const double* y) {
  const double p = m.PivotOffset(pivot);
  const double c = std::cos(y[2]), sn = std::sin(y[2]);
  Eigen::Matrix2d R, J;
  R << c, -sn, sn, c;
  J << 0, -1, 1, 0;
  const Vector2d P(y[0], y[1]), V(y[4], y[5]);
  const Vector2d gb(m.cog_x - p, m.cog_y), sb(m.slider_rest - y[3] - p, m.slider_height);
  return {P + R * gb, P + R * sb, V + y[6] * R * J * gb, V + y[6] * R * J * sb + R * Vector2d(-y[7], 0.0)};
}
double AngularMomentumAbout(const RigidModel& m, Pivot pivot, const double* y, const Vector2d& o) {
  const Points pt = WorldPoints(m, pivot, y);
  return (m.base_inertia + m.slider_inertia) * y[6] + m.base_mass * Cross(pt.g - o, pt.vg) +
         m.slider_mass * Cross(pt.s - o, pt.vs);
}
Vector2d LinearMomentum(const RigidModel& m, Pivot pivot, const double* y) {
  const Points pt = WorldPoints(m, pivot, y);
  return m.base_mass * pt.vg + m.slider_mass * pt.vs;
}

/// Rear axle on the corner at polar angle psi, moving along the arc at `arc`
/// m/s; the front either in the air (theta free) or on the top.
StateVector RearOnCorner(const RigidModel& m, double psi, double arc, bool front_on_top) {
  const double r = m.wheel_radius, L = m.wheelbase;
  StateVector y{};
  y[0] = m.step.riser_x_m - r * std::sin(psi);
  y[1] = m.step.height_m + r * std::cos(psi);
  y[2] = 0.35;
  y[3] = 0.01;
  y[4] = arc * std::cos(psi);
  y[5] = arc * std::sin(psi);
  y[6] = -0.8;
  y[7] = 0.3;
  if (front_on_top) {
    y[2] = std::asin((m.step.height_m + r - y[1]) / L);
    y[6] = -y[5] / (L * std::cos(y[2]));
  }
  return y;
}

/// Rear wheel on the ground, front axle on the corner at polar angle psi,
/// moving along the arc at `arc` m/s.
StateVector FrontOnCorner(const RigidModel& m, double psi, double arc) {
  const double r = m.wheel_radius, L = m.wheelbase;
  StateVector y{};
  y[1] = r;
  y[2] = std::asin((m.step.height_m + r * std::cos(psi) - r) / L);
  y[0] = m.step.riser_x_m - r * std::sin(psi) - L * std::cos(y[2]);
  y[6] = arc * std::sin(psi) / (L * std::cos(y[2]));
  y[4] = arc * std::cos(psi) + L * std::sin(y[2]) * y[6];
  y[3] = -0.01;
  y[7] = -0.2;
  return y;
}

StateVector Derivative(const RigidModel& m, const Phase& ph, Pivot pivot, double accel, const StateVector& y,
                       const StepContactOptions& opt, StepContactDynamics* out = nullptr) {
  const StepContactDynamics d = SolveStepContactDynamics(m, ph, pivot, accel, y.data(), opt);
  StateVector f{};
  for (int i = 0; i < 4; ++i) f[i] = y[4 + i], f[4 + i] = d.qdd(i);
  f[8] = d.contact_power;
  f[9] = d.dissipation_power;
  if (out) *out = d;
  return f;
}

/// Total external force and moment about the corner from the contact forces
/// (acting at the contact points: the wheels are massless) and gravity equal
/// the rates of the linear and angular momentum (by central differences).
void ExpectBalance(const RigidModel& m, const Phase& ph, Pivot pivot, double accel, const StateVector& y) {
  const StepContactOptions opt;
  StepContactDynamics d;
  const StateVector f = Derivative(m, ph, pivot, accel, y, opt, &d);
  ASSERT_TRUE(d.ok);
  const double eps = 1e-6;
  StateVector yp = y, ym = y;
  for (int i = 0; i < kStateSize; ++i) yp[i] += eps * f[i], ym[i] -= eps * f[i];
  const Vector2d corner(m.step.riser_x_m, m.step.height_m);
  const Vector2d dp = (LinearMomentum(m, pivot, yp.data()) - LinearMomentum(m, pivot, ym.data())) / (2 * eps);
  const double dl = (AngularMomentumAbout(m, pivot, yp.data(), corner) -
                     AngularMomentumAbout(m, pivot, ym.data(), corner)) / (2 * eps);
  Vector2d force(0.0, -m.total_mass * kGravity);
  const Points pt = WorldPoints(m, pivot, y.data());
  double moment = Cross((m.base_mass * pt.g + m.slider_mass * pt.s) / m.total_mass - corner, force);
  const Surface surf[2] = {ph.rear, ph.front};
  for (int w = 0; w < 2; ++w) {
    if (surf[w] == Surface::kNone) continue;
    const AxlePoint a = ComputeAxlePoint(m, pivot, w, y.data());
    const StepContactFrame fr = SurfaceFrame(m.step, surf[w], a.position.x(), a.position.y());
    const Vector2d n(fr.normal_x, fr.normal_z), t(fr.tangent_x, fr.tangent_z);
    const Vector2d fw = d.load[w] * n + d.tangential[w] * t;
    const Vector2d contact = a.position - m.wheel_radius * n;
    force += fw;
    moment += Cross(contact - corner, fw);
  }
  EXPECT_NEAR(dp.x(), force.x(), 1e-6 * m.total_mass * kGravity) << ph.Name();
  EXPECT_NEAR(dp.y(), force.y(), 1e-6 * m.total_mass * kGravity) << ph.Name();
  EXPECT_NEAR(dl, moment, 1e-6 * m.total_mass * kGravity * m.wheelbase) << ph.Name();
}

TEST(CornerContact, ForcesAndMomentsBalanceTheMomentumRates) {
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    const RigidModel m(Robot(drive));
    Phase air_corner{Surface::kCorner, Surface::kNone};
    Phase corner_top{Surface::kCorner, Surface::kTop};
    Phase ground_corner{Surface::kGround, Surface::kCorner};
    ExpectBalance(m, air_corner, Pivot::kRear, 2.0, RearOnCorner(m, 0.7, 0.4, false));
    ExpectBalance(m, corner_top, Pivot::kRear, -1.0, RearOnCorner(m, 0.5, 0.3, true));
    ExpectBalance(m, ground_corner, Pivot::kRear, 1.5, FrontOnCorner(m, 0.9, 0.5));
    Phase sliding = air_corner;
    sliding.corner_slip = CornerSlip::kSlideBackward;
    ExpectBalance(m, sliding, Pivot::kRear, 2.0, RearOnCorner(m, 0.7, 0.4, false));
  }
}

TEST(CornerContact, TangentialForcesFollowTheDriveAndCoulomb) {
  const RigidModel rear(Robot(DriveLayout::kRear));
  const StepContactOptions opt;
  const Phase ground_corner{Surface::kGround, Surface::kCorner};
  const StateVector y = FrontOnCorner(rear, 0.9, 0.5);
  const StepContactDynamics d = SolveStepContactDynamics(rear, ground_corner, Pivot::kRear, 1.5, y.data(), opt);
  EXPECT_EQ(d.drive_wheel, 0);
  EXPECT_EQ(d.tangential[1], 0.0);  // an undriven massless wheel passes only its normal force
  EXPECT_NEAR(d.qdd(0), 1.5, 1e-12);  // the rear axle follows the profile
  EXPECT_EQ(d.friction_required, 0.0);
  // A driven rear wheel on the corner follows the profile along the arc.
  const Phase air_corner{Surface::kCorner, Surface::kNone};
  const StateVector yc = RearOnCorner(rear, 0.7, 0.4, false);
  const StepContactDynamics dc = SolveStepContactDynamics(rear, air_corner, Pivot::kRear, 2.0, yc.data(), opt);
  const StepContactFrame f = rear.step.CornerFrame(yc[0], yc[1]);
  const double arc_accel = f.tangent_x * dc.qdd(0) + f.tangent_z * dc.qdd(1);
  EXPECT_NEAR(arc_accel, 2.0, 1e-9);
  EXPECT_NEAR(dc.friction_required, std::abs(dc.tangential[0]) / dc.load[0], 1e-12);
  // Sliding: the tangential force is mu N against the slip.
  Phase slide = air_corner;
  slide.corner_slip = CornerSlip::kSlideForward;
  const StepContactDynamics ds = SolveStepContactDynamics(rear, slide, Pivot::kRear, 2.0, yc.data(), opt);
  EXPECT_EQ(ds.drive_wheel, -1);
  EXPECT_NEAR(ds.tangential[0], -opt.tire_friction * ds.load[0], 1e-12);
}

TEST(CornerContact, PolarCoordinateDerivationAgreesAndItsMassMatrixIsSymmetric) {
  const RigidModel m(Robot(DriveLayout::kFront));  // rear undriven: no tangential force
  const StepContactOptions opt;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> psi(0.05, 1.5), speed(-1.0, 1.0), angle(-0.5, 1.0);
  for (int i = 0; i < 200; ++i) {
    StateVector y = RearOnCorner(m, psi(rng), speed(rng), false);
    y[2] = angle(rng), y[6] = 3 * speed(rng), y[3] = 0.05 * speed(rng), y[7] = speed(rng);
    const Phase ph{Surface::kCorner, Surface::kNone};
    const PolarCornerDynamics polar = SolvePolarCornerDynamics(m, Pivot::kRear, y.data());
    EXPECT_LT((polar.mass - polar.mass.transpose()).norm(), 1e-14 * polar.mass.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(polar.mass).eigenvalues().minCoeff(), 0.0);
    // The polar derivation is for a frictionless rail.
    Scenario sc = Robot(DriveLayout::kFront);
    sc.slider.rail_friction = 0.0;
    const RigidModel mf(sc);
    const PolarCornerDynamics p2 = SolvePolarCornerDynamics(mf, Pivot::kRear, y.data());
    const StepContactDynamics d = SolveStepContactDynamics(mf, ph, Pivot::kRear, 0.0, y.data(), opt);
    ASSERT_TRUE(d.ok);
    EXPECT_LT((d.qdd - p2.qdd).norm(), 1e-9 * (1.0 + p2.qdd.norm()));
    EXPECT_NEAR(d.load[0], p2.normal_force, 1e-9 * mf.total_mass * kGravity);
  }
}

/// Flat phases, consistent states: the multiplier solver gives SolveDynamics's answer.
TEST(CornerContact, OnFlatGroundItReproducesSolveDynamics) {
  const StepContactOptions opt;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
    Scenario sc = Robot(drive);
    sc.slider.rail_friction = 0.3;  // exercised through the delta row
    const RigidModel m(sc);
    const double straddle = std::asin(m.step.height_m / m.wheelbase);
    struct Case {
      Phase phase;
      Pivot pivot;
    };
    const Case cases[] = {
        {{Surface::kGround, Surface::kGround}, Pivot::kRear},
        {{Surface::kGround, Surface::kNone}, Pivot::kRear},
        {{Surface::kNone, Surface::kTop}, Pivot::kFront},
        {{Surface::kGround, Surface::kTop}, Pivot::kRear},
        {{Surface::kTop, Surface::kTop}, Pivot::kRear},
        {{Surface::kNone, Surface::kNone}, Pivot::kRear},
        {{Surface::kGround, Surface::kGround, SliderState::kAtRearStop}, Pivot::kRear},
        {{Surface::kGround, Surface::kNone, SliderState::kLocked}, Pivot::kRear},
    };
    for (const Case& c : cases) {
      for (int i = 0; i < 20; ++i) {
        StateVector y{};
        y[0] = 0.1 * u(rng), y[1] = 0.05, y[2] = 0.5 * u(rng), y[3] = 0.03 * u(rng);
        for (int k = 4; k < 8; ++k) y[k] = u(rng);
        if (c.phase.ContactCount() > 0) y[5] = 0.0;
        if (c.phase.ContactCount() == 2) y[2] = c.phase.front == c.phase.rear ? 0.0 : straddle, y[6] = 0.0;
        if (c.phase.slider != SliderState::kFree) y[7] = 0.0;
        const double a = 2.0 * u(rng);
        const Dynamics ref = SolveDynamics(m, c.phase, c.pivot, a, y.data());
        const StepContactDynamics d = SolveStepContactDynamics(m, c.phase, c.pivot, a, y.data(), opt);
        ASSERT_TRUE(d.ok && ref.ok);
        const std::string what = c.phase.Name() + " drive " + std::to_string(static_cast<int>(drive));
        EXPECT_LT((d.qdd - ref.qdd).norm(), 1e-9 * (1.0 + ref.qdd.norm())) << what;
        const double tol = 1e-9 * m.total_mass * kGravity;
        EXPECT_NEAR(d.load[0] + d.load[1], ref.rear_load + ref.front_load, tol) << what;
        EXPECT_NEAR(d.tangential[0] + d.tangential[1], ref.traction, tol) << what;
        if (drive != DriveLayout::kAll) {  // AWD splits the traction differently; the motion is the same
          EXPECT_NEAR(d.load[0], ref.rear_load, tol) << what;
          EXPECT_NEAR(d.contact_power, ref.drive_power, 1e-9) << what;
        }
        EXPECT_NEAR(d.stop_force, ref.stop_force, tol) << what;
        EXPECT_NEAR(d.rail_normal, ref.rail_normal, tol) << what;
      }
    }
  }
}

TEST(CornerContact, OnFlatGroundImpactsReproduceSolveImpact) {
  const RigidModel m(Robot(DriveLayout::kRear));
  const Phase both{Surface::kGround, Surface::kGround};
  int compared = 0;
  for (double pitch_rate : {-0.1, -0.3, -0.6, -1.0, -1.7}) {
    for (double slider_rate : {-0.4, 0.0, 0.4}) {
      StateVector y{};
      y[1] = m.wheel_radius, y[4] = 0.6, y[6] = pitch_rate, y[7] = slider_rate;
      for (int drive_wheel : {-1, 0}) {
        // SolveImpact has no friction limit: compare where it needs no pull, with an ample mu.
        const ImpactSolution ref = SolveImpact(m, both, Pivot::kRear, y.data(), drive_wheel);
        if (!ref.ok || ref.rear_impulse < 0.0 || ref.front_impulse < 0.0) continue;
        const StepImpactSolution imp = SolveStepImpact(m, both, Pivot::kRear, y.data(), drive_wheel, 1e6);
        ASSERT_TRUE(imp.ok);
        EXPECT_FALSE(imp.slid);
        EXPECT_LT((imp.qd_after - ref.qd_after).norm(), 1e-12);
        EXPECT_NEAR(imp.normal_impulse[0], ref.rear_impulse, 1e-12);
        EXPECT_NEAR(imp.normal_impulse[1], ref.front_impulse, 1e-12);
        EXPECT_NEAR(imp.drive_work, ref.drive_work, 1e-12);
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 4);
}

TEST(CornerContact, LandingOnTheCornerKeepsAngularMomentumAboutItAndLosesEnergy) {
  const RigidModel m(Robot(DriveLayout::kFront));  // the rear wheel passes no tangential impulse
  StateVector y = RearOnCorner(m, 0.6, 0.0, false);
  y[4] = 0.5, y[5] = -0.7, y[6] = -1.2, y[7] = 0.3;  // coming down onto the corner
  const Vector2d corner(m.step.riser_x_m, m.step.height_m);
  const Phase after{Surface::kCorner, Surface::kNone};
  const StepImpactSolution imp = SolveStepImpact(m, after, Pivot::kRear, y.data(), -1, 0.8);
  ASSERT_TRUE(imp.ok);
  StateVector ya = y;
  for (int i = 0; i < 4; ++i) ya[4 + i] = imp.qd_after(i);
  EXPECT_NEAR(AngularMomentumAbout(m, Pivot::kRear, ya.data(), corner),
              AngularMomentumAbout(m, Pivot::kRear, y.data(), corner), 1e-12);
  EXPECT_NEAR(imp.normal_velocity[0], 0.0, 1e-12);
  EXPECT_GT(imp.normal_impulse[0], 0.0);
  EXPECT_LT(MechanicalEnergy(m, Pivot::kRear, ya.data()), MechanicalEnergy(m, Pivot::kRear, y.data()));
  // The slider's rail momentum is kept: the impulse has no delta component.
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(m, Pivot::kRear, y.data()).mass;
  EXPECT_NEAR((M * imp.qd_after)(3), (M * Vector4d(y[4], y[5], y[6], y[7]))(3), 1e-12);
}

TEST(CornerContact, ADrivenWheelHoldingItsSpeedSlidesBeyondTheFrictionCone) {
  const Phase after{Surface::kGround, Surface::kCorner};
  // A front-drive robot: the corner wheel holds its rim speed if friction allows.
  const RigidModel f(Robot(DriveLayout::kFront));
  StateVector yf = FrontOnCorner(f, 0.9, 0.0);
  yf[4] = 0.8, yf[6] = 0.0;
  const AxlePoint axle = ComputeAxlePoint(f, Pivot::kRear, 1, yf.data());
  const StepContactFrame fr = f.step.CornerFrame(axle.position.x(), axle.position.y());
  const double rim = fr.tangent_x * axle.velocity.x() + fr.tangent_z * axle.velocity.y();
  const StepImpactSolution grip = SolveStepImpact(f, after, Pivot::kRear, yf.data(), 1, 100.0);
  ASSERT_TRUE(grip.ok);
  EXPECT_FALSE(grip.slid);
  const Vector2d va = ComputeAxlePoint(f, Pivot::kRear, 1, yf.data()).jacobian * grip.qd_after;
  EXPECT_NEAR(fr.tangent_x * va.x() + fr.tangent_z * va.y(), rim, 1e-12);
  const double ratio = std::abs(grip.tangential_impulse[1]) / grip.normal_impulse[1];
  const StepImpactSolution slip = SolveStepImpact(f, after, Pivot::kRear, yf.data(), 1, 0.5 * ratio);
  ASSERT_TRUE(slip.ok);
  EXPECT_TRUE(slip.slid);
  EXPECT_NEAR(std::abs(slip.tangential_impulse[1]), 0.5 * ratio * slip.normal_impulse[1], 1e-12);
  for (const StepImpactSolution* s : {&grip, &slip}) {  // energy never gained (the drive's work counted)
    StateVector ya = yf;
    for (int i = 0; i < 4; ++i) ya[4 + i] = s->qd_after(i);
    EXPECT_LE(MechanicalEnergy(f, Pivot::kRear, ya.data()),
              MechanicalEnergy(f, Pivot::kRear, yf.data()) + s->drive_work + 1e-12);
  }
}

/// RK4 with the multiplier solver: the holonomic corner constraint is kept
/// and, undriven and frictionless, energy is conserved; driven, the energy
/// change equals the drive's work.
TEST(CornerContact, IntegratedOnTheCornerEnergyIsConservedOrEqualsTheDriveWork) {
  for (DriveLayout drive : {DriveLayout::kFront, DriveLayout::kRear}) {
    Scenario sc = Robot(drive);
    sc.slider.damping_nspm = 0.0;
    sc.slider.rail_friction = 0.0;
    sc.slider.rail_min_m = -1.0, sc.slider.rail_max_m = 1.0;
    const RigidModel m(sc);
    StepContactOptions opt;
    opt.stabilisation_rate = 0.0;
    const Phase ph{Surface::kCorner, Surface::kNone};
    StateVector y = RearOnCorner(m, 0.8, 0.6, false);
    const double e0 = MechanicalEnergy(m, Pivot::kRear, y.data());
    const double accel = drive == DriveLayout::kRear ? 1.0 : 0.0;
    const double dt = 1e-4;
    for (int step = 0; step < 1000; ++step) {
      const StateVector k1 = Derivative(m, ph, Pivot::kRear, accel, y, opt);
      StateVector tmp;
      auto add = [&](const StateVector& k, double c) {
        for (int i = 0; i < kStateSize; ++i) tmp[i] = y[i] + c * k[i];
        return tmp;
      };
      const StateVector k2 = Derivative(m, ph, Pivot::kRear, accel, add(k1, dt / 2), opt);
      const StateVector k3 = Derivative(m, ph, Pivot::kRear, accel, add(k2, dt / 2), opt);
      const StateVector k4 = Derivative(m, ph, Pivot::kRear, accel, add(k3, dt), opt);
      for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    const StepContactFrame f = m.step.CornerFrame(y[0], y[1]);
    EXPECT_NEAR(f.distance_m, m.wheel_radius, 1e-9);
    const double e1 = MechanicalEnergy(m, Pivot::kRear, y.data());
    EXPECT_NEAR(e1 - e0, y[8], 1e-8) << "drive " << static_cast<int>(drive);
    if (drive == DriveLayout::kFront) EXPECT_EQ(y[8], 0.0);
    else EXPECT_GT(std::abs(y[8]), 1e-4);
  }
}

}  // namespace
}  // namespace stepsynth
