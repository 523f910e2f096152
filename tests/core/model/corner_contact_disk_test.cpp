// Specification of the step's corner as a contact (core/model/corner_contact.*),
// first on a single rigid disk against its closed form: the impact at the
// corner, the climb threshold in kinetic energy, friction's role and the
// speed above which the disk leaves the corner. The robot's dynamics on the
// corner are specified in corner_contact_test.cpp.
#include "core/model/corner_contact.hpp"

#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector4d;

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

}  // namespace
}  // namespace stepsynth
