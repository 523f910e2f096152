// Specification of the inclined rail (slider.inclination = phi, docs/model.md
// section 11): the slider at (b_x0, b_y) - delta (cos phi, sin phi) in the body
// frame. What must hold: the mass matrix is the bodies' Gram matrix (symmetric
// positive definite), energy is a constant of the lossless motion, the slider
// oscillates at sqrt(k / m) along the rail about gravity's offset
// m g sin(phi) / k, the drop test's free slider resists with m (s . e)^2, and
// a horizontal rail gives the horizontal rail's equations bit for bit.
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/rigid_model.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Scenario ThesisFinalRobot(double inclination_rad) {
  Scenario sc;  // the struct defaults are the thesis's final robot (Appendix B)
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.slider.inclination_rad = inclination_rad;
  return sc;
}

/// World positions and velocities of the base COG and the slider, from the
/// rail's geometry written out independently of the model's code.
struct Points {
  Eigen::Vector2d g, s, vg, vs;
};
Points WorldPoints(const Scenario& sc, Pivot pivot, const double* y) {
  const double p = pivot == Pivot::kRear ? 0.0 : sc.robot.wheelbase_m;
  const double c = std::cos(y[2]), sn = std::sin(y[2]);
  Eigen::Matrix2d R;
  R << c, -sn, sn, c;
  Eigen::Matrix2d J;
  J << 0, -1, 1, 0;
  const Eigen::Vector2d rail(std::cos(sc.slider.inclination_rad), std::sin(sc.slider.inclination_rad));
  const Eigen::Vector2d P(y[0], y[1]), V(y[4], y[5]);
  const Eigen::Vector2d gb(sc.robot.cog_x_m - p, sc.robot.cog_y_m);
  const Eigen::Vector2d sb = Eigen::Vector2d(sc.slider.rest_m - p, sc.slider.height_m) - y[3] * rail;
  Points out;
  out.g = P + R * gb;
  out.s = P + R * sb;
  out.vg = V + y[6] * R * J * gb;
  out.vs = V + y[6] * R * J * sb - y[7] * R * rail;
  return out;
}

std::array<double, kStateSize> RandomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-1.4, 1.4), delta(-0.1, 0.2), speed(-3.0, 3.0);
  return {speed(rng), 0.04, angle(rng), delta(rng), speed(rng), speed(rng), speed(rng), speed(rng), 0, 0};
}

TEST(InclinedRail, MassMatrixIsSymmetricPositiveDefiniteAtRandomStatesAndInclinations) {
  std::mt19937 rng(2025);
  std::uniform_real_distribution<double> inclination(-85.0 * kDeg, 85.0 * kDeg);
  for (int i = 0; i < 500; ++i) {
    const RigidModel model(ThesisFinalRobot(inclination(rng)));
    const std::array<double, kStateSize> y = RandomState(rng);
    for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
      const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, pivot, y.data()).mass;
      EXPECT_EQ((M - M.transpose()).norm(), 0.0);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "state " << i;
    }
  }
}

TEST(InclinedRail, KineticEnergyCentreOfMassAndPotentialAreThoseOfTheBodiesOnTheRail) {
  std::mt19937 rng(7);
  for (double phi : {-40.0 * kDeg, 12.0 * kDeg, 60.0 * kDeg}) {
    const Scenario sc = ThesisFinalRobot(phi);
    const RigidModel model(sc);
    for (int i = 0; i < 20; ++i) {
      const std::array<double, kStateSize> y = RandomState(rng);
      for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
        const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, pivot, y.data()).mass;
        const Eigen::Map<const Eigen::Vector4d> qd(y.data() + 4);
        const Points pt = WorldPoints(sc, pivot, y.data());
        const double m = sc.slider.mass_kg, Mb = sc.robot.mass_kg;
        const double kinetic = 0.5 * Mb * pt.vg.squaredNorm() + 0.5 * m * pt.vs.squaredNorm() +
                               0.5 * (model.base_inertia + model.slider_inertia) * y[6] * y[6];
        EXPECT_NEAR(0.5 * qd.dot(M * qd), kinetic, 1e-12);
        const double potential = kGravity * (Mb * pt.g.y() + m * pt.s.y()) + 0.5 * sc.slider.stiffness_npm * y[3] * y[3];
        EXPECT_NEAR(MechanicalEnergy(model, pivot, y.data()), kinetic + potential, 1e-12);
        const WheelKinematics com = ComputeCentreOfMass(model, pivot, y.data());
        const Eigen::Vector2d c = (Mb * pt.g + m * pt.s) / (Mb + m), vc = (Mb * pt.vg + m * pt.vs) / (Mb + m);
        EXPECT_NEAR(com.x, c.x(), 1e-14);
        EXPECT_NEAR(com.z, c.y(), 1e-14);
        EXPECT_NEAR(com.vx, vc.x(), 1e-13);
        EXPECT_NEAR(com.vz, vc.y(), 1e-13);
      }
    }
  }
}

/// dE/dt along the solved motion, E's gradient by central differences.
double EnergyRate(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y) {
  const Dynamics d = SolveDynamics(model, phase, pivot, 0.0, y);
  EXPECT_TRUE(d.ok);
  double rate = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-6;
    std::array<double, kStateSize> yp, ym;
    std::copy(y, y + kStateSize, yp.begin()), std::copy(y, y + kStateSize, ym.begin());
    yp[i] += h, ym[i] -= h;
    const double rate_i = i < 4 ? y[4 + i] : d.qdd(i - 4);
    rate += (MechanicalEnergy(model, pivot, yp.data()) - MechanicalEnergy(model, pivot, ym.data())) / (2 * h) * rate_i;
  }
  return rate;
}

/// Lossless robot with an undriven, free-rolling rear pivot (front drive).
Scenario LosslessFreeRolling(double phi) {
  Scenario sc = testing::Lossless(ThesisFinalRobot(phi));
  sc.robot.drive = DriveLayout::kFront;
  return sc;
}

TEST(InclinedRail, EnergyIsAConstantOfTheLosslessMotionOnAFreeRollingPivotAndInTheAir) {
  // Instantaneous: dE/dt = 0 with the solved accelerations, at random states.
  Phase wheelie;  // the rear wheel alone on the ground, undriven
  wheelie.front = Surface::kNone;
  Phase airborne;
  airborne.rear = airborne.front = Surface::kNone;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double phi : {-30.0 * kDeg, 20.0 * kDeg, 70.0 * kDeg}) {
    const RigidModel model(LosslessFreeRolling(phi));
    for (int trial = 0; trial < 30; ++trial) {
      const double y[kStateSize] = {u(rng), 0.1 + 0.05 * u(rng), 0.6 * u(rng), 0.05 * u(rng),
                                    u(rng), trial % 2 ? 0.0 : u(rng), 3.0 * u(rng), u(rng), 0, 0};
      // The wheelie keeps the pivot on the ground: Z' = 0 there.
      std::array<double, kStateSize> yw;
      std::copy(y, y + kStateSize, yw.begin());
      yw[1] = model.wheel_radius, yw[5] = 0.0;
      EXPECT_NEAR(EnergyRate(model, wheelie, Pivot::kRear, yw.data()), 0.0, 1e-6) << "phi " << phi / kDeg;
      EXPECT_NEAR(EnergyRate(model, airborne, Pivot::kRear, y), 0.0, 1e-6) << "phi " << phi / kDeg;
    }
  }
}

/// Integrates one phase with classical Runge-Kutta (fixed step, no events).
double MaxEnergyDrift(const RigidModel& model, const Phase& phase, std::array<double, kStateSize> y, double duration,
                      double dt) {
  auto rhs = [&](const std::array<double, kStateSize>& x) {
    const Dynamics d = SolveDynamics(model, phase, Pivot::kRear, 0.0, x.data());
    std::array<double, kStateSize> f{};
    for (int i = 0; i < 4; ++i) f[i] = x[4 + i], f[4 + i] = d.qdd(i);
    return f;
  };
  auto axpy = [](const std::array<double, kStateSize>& x, double a, const std::array<double, kStateSize>& k) {
    std::array<double, kStateSize> out;
    for (int i = 0; i < kStateSize; ++i) out[i] = x[i] + a * k[i];
    return out;
  };
  const double e0 = MechanicalEnergy(model, Pivot::kRear, y.data());
  double drift = 0.0;
  for (double t = 0.0; t < duration; t += dt) {
    const auto k1 = rhs(y), k2 = rhs(axpy(y, dt / 2, k1)), k3 = rhs(axpy(y, dt / 2, k2)), k4 = rhs(axpy(y, dt, k3));
    for (int i = 0; i < kStateSize; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    drift = std::max(drift, std::abs(MechanicalEnergy(model, Pivot::kRear, y.data()) - e0));
  }
  return drift / std::abs(e0);
}

TEST(InclinedRail, EnergyStaysConstantOverASecondOfWheelieWithTheSliderSwingingAlongTheRail) {
  for (double phi : {-25.0 * kDeg, 25.0 * kDeg}) {
    const RigidModel model(LosslessFreeRolling(phi));
    Phase wheelie;
    wheelie.front = Surface::kNone;
    // Pitched up, rotating back down, the slider moving: every coupling term is at work.
    const std::array<double, kStateSize> y{0.0, model.wheel_radius, 0.3, 0.03, 0.5, 0.0, -0.4, 0.2, 0, 0};
    EXPECT_LT(MaxEnergyDrift(model, wheelie, y, 1.0, 1e-4), 1e-9) << "phi " << phi / kDeg;
  }
}

/// The robot rolling at constant speed on level ground, both wheels down, no
/// losses: only the slider moves (the LevelCruise of the other tests).
Scenario InclinedCruise(double phi, double delta0) {
  Scenario sc = testing::LevelCruise();
  sc.slider.inclination_rad = phi;
  sc.slider.rail_min_m = sc.slider.rest_m - 0.4;  // room for gravity's offset (0.26 m at 60 deg) and the swing
  sc.slider.rail_max_m = sc.slider.rest_m + 0.4;
  sc.initial.delta_m = delta0;
  sc.simulation.sample_rate_hz = 20000.0;
  sc.simulation.duration_s = 5.0;
  sc.simulation.rtol = 1e-10;
  sc.simulation.atol = 1e-12;
  return sc;
}

double GravityOffset(const Scenario& sc) {
  return sc.slider.mass_kg * kGravity * std::sin(sc.slider.inclination_rad) / sc.slider.stiffness_npm;
}

TEST(InclinedRail, AtGravitysOffsetMGSinPhiOverKTheSliderStaysAtRest) {
  for (double phi : {-30.0 * kDeg, 15.0 * kDeg, 45.0 * kDeg}) {
    Scenario sc = InclinedCruise(phi, 0.0);
    sc.initial.delta_m = GravityOffset(sc);
    // positive phi: the rail rises toward the front, so the slider settles behind its rest point.
    EXPECT_EQ(sc.initial.delta_m > 0.0, phi > 0.0);
    const RigidModel model(sc);
    const double y[kStateSize] = {0, model.wheel_radius, 0, sc.initial.delta_m, 0.3, 0, 0, 0, 0, 0};
    Phase both;
    EXPECT_NEAR(SolveDynamics(model, both, Pivot::kRear, 0.0, y).qdd(3), 0.0, 1e-12);
    sc.simulation.duration_s = 1.0;
    const Result r = Simulate(sc);
    ASSERT_EQ(r.outcome, Outcome::kTimeout) << r.message;
    double worst = 0.0;
    for (const Sample& s : r.trajectory) worst = std::max(worst, std::abs(s.delta_m - sc.initial.delta_m));
    EXPECT_LT(worst, 1e-9) << "phi " << phi / kDeg;
  }
}

TEST(InclinedRail, SliderOscillatesAtSqrtKOverMAlongTheRailAboutGravitysOffset) {
  for (double phi : {-30.0 * kDeg, 20.0 * kDeg, 60.0 * kDeg}) {
    Scenario sc = InclinedCruise(phi, 0.0);
    const double offset = GravityOffset(sc), amplitude = 0.002;
    sc.initial.delta_m = offset + amplitude;
    const Result r = Simulate(sc);
    ASSERT_EQ(r.outcome, Outcome::kTimeout) << r.message;
    ASSERT_TRUE(r.events.empty());  // the wheels stay down, the slider stays free
    // Upward crossings of delta - offset, interpolated; and the swing's extremes.
    std::vector<double> up;
    double lowest = INFINITY, highest = -INFINITY;
    for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
      const double a = r.trajectory[i - 1].delta_m - offset, b = r.trajectory[i].delta_m - offset;
      const double ta = r.trajectory[i - 1].t_s, tb = r.trajectory[i].t_s;
      if (a < 0.0 && b >= 0.0) up.push_back(ta + (tb - ta) * (-a) / (b - a));
      lowest = std::min(lowest, b), highest = std::max(highest, b);
    }
    ASSERT_GE(up.size(), 3u);
    const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
    const double expected = 2.0 * std::numbers::pi * std::sqrt(sc.slider.mass_kg / sc.slider.stiffness_npm);
    EXPECT_NEAR(period, expected, 1e-4 * expected) << "phi " << phi / kDeg;
    EXPECT_NEAR(highest, amplitude, 1e-6);  // symmetric about the offset
    EXPECT_NEAR(lowest, -amplitude, 1e-6);
  }
}

// Thesis Table 3.1 on an inclined rail: a massless base, a 2 kg slider at
// (b_x, b_y) released from rest about the pinned rear axle. Free along the rail
// e = (cos phi, sin phi), the slider passes only gravity's part across the rail,
// m g cos(phi), at the arm s . e, and resists with m (s . e)^2; the angular
// acceleration is g cos(phi) / (s . e). Locked, it is a point mass at L_B:
// m g b_x over m L_B^2, whatever the rail. At phi = 0 these are Table 3.1's
// "Working Model" and locked columns (tests/core/model/rigid_model_test.cpp).
struct DropCase {
  double b_x, l_b, locked_inertia;  // Table 3.1's geometry and locked column
};
class InclinedDropTest : public ::testing::TestWithParam<DropCase> {};

TEST_P(InclinedDropTest, FreeSliderResistsWithMTimesItsArmAlongTheRailSquaredLockedWithMLbSquared) {
  const DropCase c = GetParam();
  const double b_y = std::sqrt(c.l_b * c.l_b - c.b_x * c.b_x);
  for (double phi : {-20.0 * kDeg, 10.0 * kDeg, 35.0 * kDeg}) {
    for (bool locked : {false, true}) {
      Scenario sc = ThesisFinalRobot(phi);
      sc.robot.mass_kg = 1e-12;
      sc.robot.inertia_kgm2 = 0.0;
      sc.slider.mass_kg = 2.0;
      sc.slider.rest_m = c.b_x;
      sc.slider.height_m = b_y;
      sc.slider.rail_friction = 0.0;
      sc.slider.locked = locked;
      sc.robot.drive = DriveLayout::kRear;  // the pinned axle: X and Z held
      sc.robot.wheel_radius_m = 1e-9;       // the horizontal reaction at the axle itself
      const RigidModel model(sc);
      Phase phase;
      phase.front = Surface::kNone;
      phase.slider = locked ? SliderState::kLocked : SliderState::kFree;
      const double y[kStateSize] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      const Dynamics d = SolveDynamics(model, phase, Pivot::kRear, 0.0, y);
      ASSERT_TRUE(d.ok);
      const double arm = c.b_x * std::cos(phi) + b_y * std::sin(phi);  // s . e
      if (locked) {
        EXPECT_NEAR(2.0 * kGravity * c.b_x / -d.qdd(2), c.locked_inertia, 0.01 * c.locked_inertia);
      } else {
        const double torque = 2.0 * kGravity * std::cos(phi) * arm;
        EXPECT_NEAR(torque / -d.qdd(2), 2.0 * arm * arm, 1e-9 * arm * arm) << "phi " << phi / kDeg;
        // And the slider starts down its rail: delta'' = g sin(phi) + (s x-across-e) theta''.
        const double across = b_y * std::cos(phi) - c.b_x * std::sin(phi);
        EXPECT_NEAR(d.qdd(3), kGravity * std::sin(phi) - across * d.qdd(2), 1e-9);
      }
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Table31, InclinedDropTest,
                         ::testing::Values(DropCase{0.1, 2.00, 8.06}, DropCase{0.38, 2.04, 8.35},
                                           DropCase{0.999, 2.24, 10.0}),
                         [](const ::testing::TestParamInfo<DropCase>& info) {
                           return "b_x_" + std::to_string(static_cast<int>(info.param.b_x * 1000)) + "mm";
                         });

/// The horizontal rail's mass matrix, bias and rail normal force as the model
/// computed them before the rail could be inclined (commit 62f1ef1,
/// core/model/rigid_model.cpp), kept here as the reference a horizontal rail
/// must reproduce exactly.
MassMatrixAndBias HorizontalRailReference(const RigidModel& model, Pivot pivot, const double* y) {
  const double p = model.PivotOffset(pivot);
  double c, s;
  ::sincos(y[2], &s, &c);
  const double gx = model.cog_x - p, gz = model.cog_y;
  const double sx = model.slider_rest - y[3] - p, sz = model.slider_height;
  const double M = model.base_mass, m = model.slider_mass;
  const double w = y[6], dd = y[7];
  const double ugx = -c * gz - s * gx, ugz = -s * gz + c * gx;
  const double usx = -c * sz - s * sx, usz = -s * sz + c * sx;
  MassMatrixAndBias out;
  Eigen::Matrix4d& A = out.mass;
  A(0, 1) = A(1, 0) = 0.0;
  A(0, 0) = A(1, 1) = M + m;
  A(0, 2) = A(2, 0) = M * ugx + m * usx;
  A(1, 2) = A(2, 1) = M * ugz + m * usz;
  A(0, 3) = A(3, 0) = -m * c;
  A(1, 3) = A(3, 1) = -m * s;
  const RigidModel::MassTerms& terms = model.mass_terms;
  A(2, 2) = terms.inertia_about_pivot[static_cast<int>(pivot)] + m * (sx * sx + sz * sz);
  A(2, 3) = A(3, 2) = m * sz;
  A(3, 3) = m;
  const double w2 = w * w;
  const double abgx = -w2 * (c * gx - s * gz), abgz = -w2 * (s * gx + c * gz);
  const double enx = -s, enz = c;
  const double absx = -w2 * (c * sx - s * sz) - 2.0 * w * dd * enx;
  const double absz = -w2 * (s * sx + c * sz) - 2.0 * w * dd * enz;
  Eigen::Vector4d& h = out.bias;
  h(0) = -(M * abgx + m * absx);
  h(1) = terms.total_weight_neg - (M * abgz + m * absz);
  h(2) = terms.base_weight_neg * ugz - terms.slider_weight * usz -
         (M * (ugx * abgx + ugz * abgz) + m * (usx * absx + usz * absz));
  h(3) = terms.slider_weight * s - model.stiffness * y[3] - model.damping * dd - m * w2 * sx;
  out.rail_normal_row = Eigen::Vector4d(-m * s, m * c, m * sx, 0.0);
  out.rail_normal_offset = m * (-w2 * sz - 2.0 * w * dd + kGravity * c);
  return out;
}

TEST(InclinedRail, AHorizontalRailGivesTheHorizontalRailsEquationsBitForBit) {
  const RigidModel model(ThesisFinalRobot(0.0));
  ASSERT_EQ(model.rail_cos, 1.0);
  ASSERT_EQ(model.rail_sin, 0.0);
  std::mt19937 rng(99);
  for (int i = 0; i < 1000; ++i) {
    const std::array<double, kStateSize> y = RandomState(rng);
    for (Pivot pivot : {Pivot::kRear, Pivot::kFront}) {
      const MassMatrixAndBias now = ComputeMassMatrixAndBias(model, pivot, y.data());
      const MassMatrixAndBias ref = HorizontalRailReference(model, pivot, y.data());
      for (int r = 0; r < 4; ++r) {
        for (int k = 0; k < 4; ++k) EXPECT_EQ(now.mass(r, k), ref.mass(r, k)) << r << "," << k;
        EXPECT_EQ(now.bias(r), ref.bias(r)) << r;
        EXPECT_EQ(now.rail_normal_row(r), ref.rail_normal_row(r)) << r;
      }
      EXPECT_EQ(now.rail_normal_offset, ref.rail_normal_offset);
    }
  }
}

}  // namespace
}  // namespace stepsynth
