// Specification of the frictional impact law (core/model/impact.hpp): crafted
// landings against solutions computed here from momentum balances of the
// bodies (not from the solver's mass-matrix equations), conservation laws,
// energy, and a sweep of random landings.
#include "core/model/impact.hpp"

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"

#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <optional>
#include <random>

#include <fmt/format.h>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

Scenario Robot(DriveLayout drive) {
  Scenario sc;  // the struct defaults are the thesis's final robot
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  sc.robot.drive = drive;
  return sc;
}

/// World positions and velocities of the base COG and the slider, computed
/// from the body's kinematics directly.
struct Points {
  Eigen::Vector2d g, s, vg, vs, rail;  // rail: unit vector of +b_x in the world
};
Points WorldPoints(const RigidModel& m, Pivot pivot, const double* q, const Eigen::Vector4d& qd) {
  const double p = m.PivotOffset(pivot);
  const double c = std::cos(q[2]), sn = std::sin(q[2]);
  Eigen::Matrix2d R;
  R << c, -sn, sn, c;
  Eigen::Matrix2d J;
  J << 0, -1, 1, 0;
  const Eigen::Vector2d P(q[0], q[1]), V(qd(0), qd(1));
  const Eigen::Vector2d gb(m.cog_x - p, m.cog_y), sb(m.slider_rest - q[3] - p, m.slider_height);
  Points out;
  out.g = P + R * gb;
  out.s = P + R * sb;
  out.vg = V + qd(2) * R * J * gb;
  out.vs = V + qd(2) * R * J * sb - qd(3) * R * Eigen::Vector2d(1.0, 0.0);
  out.rail = R * Eigen::Vector2d(1.0, 0.0);
  return out;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The momenta an impulse at a wheel's contact point cannot change, or changes
/// by a known amount: linear momentum, angular momentum about a point, and the
/// slider's momentum along the rail (no impulse acts along the rail).
struct Momenta {
  double px, pz, h, rail;
};
Momenta MomentaOf(const RigidModel& m, Pivot pivot, const double* q, const Eigen::Vector4d& qd,
                  const Eigen::Vector2d& about) {
  const Points pt = WorldPoints(m, pivot, q, qd);
  Momenta out;
  out.px = m.base_mass * pt.vg.x() + m.slider_mass * pt.vs.x();
  out.pz = m.base_mass * pt.vg.y() + m.slider_mass * pt.vs.y();
  out.h = (m.base_inertia + m.slider_inertia) * qd(2) + m.base_mass * Cross(pt.g - about, pt.vg) +
          m.slider_mass * Cross(pt.s - about, pt.vs);
  out.rail = -m.slider_mass * pt.vs.dot(pt.rail);  // d T / d delta'
  return out;
}

/// Solves linear conditions on the post-impact velocity: `known` fixes some
/// components, each function of `conditions` (linear in qd) must equal its
/// target. Exact for linear functions (evaluated on unit vectors).
Eigen::Vector4d SolveLinear(const std::array<std::optional<double>, 4>& known,
                            const std::vector<std::function<double(const Eigen::Vector4d&)>>& conditions,
                            const std::vector<double>& targets) {
  std::vector<int> free;
  Eigen::Vector4d base = Eigen::Vector4d::Zero();
  for (int i = 0; i < 4; ++i) {
    if (known[i]) base(i) = *known[i];
    else free.push_back(i);
  }
  const int n = static_cast<int>(free.size());
  EXPECT_EQ(static_cast<int>(conditions.size()), n);
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd b(n);
  for (int r = 0; r < n; ++r) {
    const double f0 = conditions[r](base);
    b(r) = targets[r] - f0;
    for (int c = 0; c < n; ++c) {
      Eigen::Vector4d e = base;
      e(free[c]) += 1.0;
      A(r, c) = conditions[r](e) - f0;
    }
  }
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  Eigen::Vector4d out = base;
  for (int c = 0; c < n; ++c) out(free[c]) = x(c);
  return out;
}

double KineticEnergy(const RigidModel& m, Pivot pivot, const double* q, const Eigen::Vector4d& qd) {
  const Points pt = WorldPoints(m, pivot, q, qd);
  return 0.5 * m.base_mass * pt.vg.squaredNorm() + 0.5 * m.slider_mass * pt.vs.squaredNorm() +
         0.5 * (m.base_inertia + m.slider_inertia) * qd(2) * qd(2);
}

// A front-drive robot coming down nose first on its front wheel alone (the rear
// wheel in the air). Front-pivot coordinates: the front axle is (X, Z).
struct FrontLanding {
  Scenario sc = Robot(DriveLayout::kFront);
  double q[kStateSize] = {0.4, 0.0, -0.12, 0.02, 0, 0, 0, 0, 0, 0};
  Eigen::Vector4d qd{0.6, -0.5, -1.5, 0.3};  // X', Z', theta', delta' just before
  double rim = 0.6;                          // the drive spins the rim at the axle's speed

  FrontLanding() { q[1] = sc.robot.wheel_radius_m; }
  Eigen::Vector2d Contact() const { return {q[0], q[1] - sc.robot.wheel_radius_m}; }
  FrictionalImpactResult Solve(double mu) const {
    const RigidModel model(sc);
    const std::vector<ImpactContact> contacts = WheelContacts(
        model, Pivot::kFront, q, WheelAtImpact{}, WheelAtImpact{true, true, rim}, SliderState::kFree, mu);
    return SolveFrictionalImpact(ComputeMassMatrixAndBias(model, Pivot::kFront, q).mass, qd, contacts);
  }
};

TEST(FrictionalImpact, StickingLandingMatchesTheMomentumSolutionAndKeepsAngularMomentumAboutTheContact) {
  const FrontLanding f;
  const RigidModel model(f.sc);
  const FrictionalImpactResult r = f.Solve(1.0);
  ASSERT_TRUE(r.consistent);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].mode, ContactMode::kStick);
  // Sticking: the contact point is at rest and the axle rolls at the rim speed;
  // the contact impulse passes through the contact point (the motor's torque is
  // internal), so angular momentum about it and the rail momentum are kept.
  const Momenta before = MomentaOf(model, Pivot::kFront, f.q, f.qd, f.Contact());
  auto h = [&](const Eigen::Vector4d& v) { return MomentaOf(model, Pivot::kFront, f.q, v, f.Contact()).h; };
  auto rail = [&](const Eigen::Vector4d& v) { return MomentaOf(model, Pivot::kFront, f.q, v, f.Contact()).rail; };
  const Eigen::Vector4d expected = SolveLinear({f.rim, 0.0, std::nullopt, std::nullopt}, {h, rail}, {before.h, before.rail});
  EXPECT_LT((r.qd_after - expected).norm(), 1e-10);
  const Momenta after = MomentaOf(model, Pivot::kFront, f.q, r.qd_after, f.Contact());
  EXPECT_NEAR(after.h, before.h, 1e-12);
  // The impulses are the jumps of the linear momentum.
  EXPECT_NEAR(r.contacts[0].normal_impulse_ns, after.pz - before.pz, 1e-12);
  EXPECT_NEAR(r.contacts[0].tangent_impulse_ns, after.px - before.px, 1e-12);
  EXPECT_GT(r.contacts[0].normal_impulse_ns, 0.0);
  EXPECT_LE(r.contacts[0].FrictionUsed(), 1.0);
  EXPECT_GE(r.loss_j, 0.0);
}

TEST(FrictionalImpact, SlidingLandingLiesOnTheConeEdgeAgainstTheSlip) {
  FrontLanding f;
  const RigidModel model(f.sc);
  const double mu_stick_needed = f.Solve(10.0).contacts[0].FrictionUsed();
  ASSERT_GT(mu_stick_needed, 0.05);
  const double mu = 0.3 * mu_stick_needed;
  const FrictionalImpactResult r = f.Solve(mu);
  ASSERT_TRUE(r.consistent);
  const ContactImpulse& c = r.contacts[0];
  ASSERT_TRUE(c.mode == ContactMode::kSlipForward || c.mode == ContactMode::kSlipBackward) << ToString(c.mode);
  const double sigma = c.mode == ContactMode::kSlipForward ? 1.0 : -1.0;
  // Hand solution: the axle stops vertically; angular momentum about the
  // contact and rail momentum are kept; the horizontal momentum jumps by
  // -sigma mu times the vertical one.
  const Momenta before = MomentaOf(model, Pivot::kFront, f.q, f.qd, f.Contact());
  auto m = [&](const Eigen::Vector4d& v) { return MomentaOf(model, Pivot::kFront, f.q, v, f.Contact()); };
  const Eigen::Vector4d expected = SolveLinear(
      {std::nullopt, 0.0, std::nullopt, std::nullopt},
      {[&](const Eigen::Vector4d& v) { return m(v).h; }, [&](const Eigen::Vector4d& v) { return m(v).rail; },
       [&](const Eigen::Vector4d& v) { return (m(v).px - before.px) + sigma * mu * (m(v).pz - before.pz); }},
      {before.h, before.rail, 0.0});
  EXPECT_LT((r.qd_after - expected).norm(), 1e-10);
  EXPECT_NEAR(c.FrictionUsed(), mu, 1e-12);
  EXPECT_GT(sigma * c.slip_after, 0.0);                     // it really slides that way
  EXPECT_LT(sigma * c.tangent_impulse_ns, 0.0);             // and friction opposes it
  EXPECT_NEAR(m(r.qd_after).h, before.h, 1e-12);
  EXPECT_GE(r.loss_j, 0.0);
  EXPECT_EQ(r.consistent_cases, 1);
}

// A rear-drive robot rolling on its rear wheel whose undriven front comes down
// hard: the front impulse throws the rear up (the ground would have to pull on
// it to keep it down).
TEST(FrictionalImpact, HardFrontLandingLiftsTheRearWheelOff) {
  Scenario sc = Robot(DriveLayout::kRear);
  sc.slider.rest_m = 8.5 * 0.0254;  // slider ahead of the front axle, as in climbing designs
  const RigidModel model(sc);
  double q[kStateSize] = {0.2, model.wheel_radius, 0.0, 0.0, 0, 0, 0, 0, 0, 0};
  const Eigen::Vector4d qd(0.5, 0.0, -4.0, -0.2);  // rear pivot: X', Z' = 0 (on the ground), theta', delta'
  const std::vector<ImpactContact> contacts =
      WheelContacts(model, Pivot::kRear, q, WheelAtImpact{true, true, 0.5}, WheelAtImpact{true, false, 0.0},
                    SliderState::kFree, 1.0);
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, Pivot::kRear, q).mass;
  const FrictionalImpactResult r = SolveFrictionalImpact(M, qd, contacts);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.contacts[0].mode, ContactMode::kOpen);
  EXPECT_EQ(r.contacts[1].mode, ContactMode::kClosed);
  EXPECT_GT(r.contacts[0].normal_velocity_after, 0.0);  // the rear lifts off
  // Hand solution (frictionless front wheel alone): horizontal momentum,
  // angular momentum about the front contact and rail momentum kept; the front
  // axle stops vertically.
  const Eigen::Vector2d front_contact(q[0] + model.wheelbase, 0.0);
  auto m = [&](const Eigen::Vector4d& v) { return MomentaOf(model, Pivot::kRear, q, v, front_contact); };
  const Momenta before = m(qd);
  const Eigen::Vector4d expected = SolveLinear(
      {std::nullopt, std::nullopt, std::nullopt, std::nullopt},
      {[&](const Eigen::Vector4d& v) { return m(v).px; }, [&](const Eigen::Vector4d& v) { return m(v).h; },
       [&](const Eigen::Vector4d& v) { return m(v).rail; },
       [&](const Eigen::Vector4d& v) { return v(1) + model.wheelbase * v(2); }},
      {before.px, before.h, before.rail, 0.0});
  EXPECT_LT((r.qd_after - expected).norm(), 1e-10);
  // Today's all-closed rule needs the ground to pull the rear down here.
  for (int i = 0; i < 4; ++i) q[4 + i] = qd(i);
  Phase both;
  const ImpactSolution closed = SolveImpact(model, both, Pivot::kRear, q, 0);
  ASSERT_TRUE(closed.ok);
  EXPECT_LT(closed.rear_impulse, 0.0);
}

TEST(FrictionalImpact, FrictionlessContactsGiveTheUniqueLcpSolution) {
  // With no frictional contact the problem is a plain LCP with a positive
  // definite matrix: exactly one case is consistent.
  Scenario sc = Robot(DriveLayout::kFront);
  const RigidModel model(sc);
  double q[kStateSize] = {0.2, model.wheel_radius, 0.0, 0.01, 0, 0, 0, 0, 0, 0};
  const Eigen::Vector4d qd(0.5, 0.0, -1.0, 0.1);
  const std::vector<ImpactContact> contacts = WheelContacts(
      model, Pivot::kRear, q, WheelAtImpact{true, false, 0.0}, WheelAtImpact{true, false, 0.0}, SliderState::kFree, 1.0);
  const FrictionalImpactResult r =
      SolveFrictionalImpact(ComputeMassMatrixAndBias(model, Pivot::kRear, q).mass, qd, contacts);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.consistent_cases, 1);
  EXPECT_EQ(r.cases_tried, 4);
}

// ---------------------------------------------------------------------------
// Random landings: the solver returns a solution that passes an independent
// check, or says that none is consistent; counts are recorded.

/// Checks a solution against the contacts from scratch: momentum balance with
/// the reported impulses, complementarity, the cone, and energy (kinetic
/// energy from the bodies, not from the mass matrix).
bool Verified(const RigidModel& model, Pivot pivot, const double* q, const Eigen::Vector4d& qd,
              const std::vector<ImpactContact>& contacts, const FrictionalImpactResult& r, std::string* why) {
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(model, pivot, q).mass;
  Eigen::Vector4d impulse = Eigen::Vector4d::Zero();
  const double v_scale = 1.0 + qd.cwiseAbs().maxCoeff();
  const double tol_v = 1e-7 * v_scale, tol_p = 1e-7 * v_scale * model.total_mass;
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ImpactContact& c = contacts[k];
    const ContactImpulse& ci = r.contacts[k];
    impulse += c.normal * ci.normal_impulse_ns + c.tangent_impulse * ci.tangent_impulse_ns;
    const double vn = c.normal.dot(r.qd_after);
    const double slip = c.tangent_velocity.dot(r.qd_after) - c.rim_speed_mps;
    if (!c.bilateral && (vn < -tol_v || ci.normal_impulse_ns < -tol_p)) return *why = "sign", false;
    if (!c.bilateral && vn > tol_v && ci.normal_impulse_ns > tol_p) return *why = "normal complementarity", false;
    if (c.bilateral && std::abs(vn) > tol_v) return *why = "bilateral", false;
    if (!c.frictional && ci.tangent_impulse_ns != 0.0) return *why = "friction on a free wheel", false;
    if (c.frictional) {
      if (std::abs(ci.tangent_impulse_ns) > c.mu * ci.normal_impulse_ns + tol_p) return *why = "outside the cone", false;
      const bool on_edge = std::abs(std::abs(ci.tangent_impulse_ns) - c.mu * ci.normal_impulse_ns) <= tol_p;
      if (std::abs(slip) > tol_v && ci.normal_impulse_ns > tol_p) {
        if (!on_edge) return *why = "slides inside the cone", false;
        if (slip * ci.tangent_impulse_ns > 0.0) return *why = "friction along the slip", false;
      }
    }
  }
  if ((M * (r.qd_after - qd) - impulse).norm() > 1e-9 * (1.0 + (M * qd).norm())) return *why = "momentum", false;
  const double gained = KineticEnergy(model, pivot, q, r.qd_after) - KineticEnergy(model, pivot, q, qd) - r.drive_work_j;
  if (gained > 1e-9 * (1.0 + KineticEnergy(model, pivot, q, qd))) return *why = "energy gained", false;
  return true;
}

TEST(FrictionalImpact, RandomLandingsAreSolvedConsistentlyOrFlagged) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  const int kCases = 2000;
  int consistent = 0, flagged = 0, verified = 0, several = 0, lift_off = 0, stick = 0, slip = 0, two_closed = 0;
  std::string first_failure;
  for (int i = 0; i < kCases; ++i) {
    const DriveLayout drive = std::array{DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}[i % 3];
    Scenario sc = Robot(drive);
    sc.slider.mass_kg = uniform(0.2, 2.0);
    sc.slider.rest_m = uniform(0.0, 0.25);
    sc.slider.height_m = uniform(0.03, 0.3);
    const RigidModel model(sc);
    const double mu = uniform(0.05, 1.5);
    const double H = sc.step.height_m, L = model.wheelbase;
    double q[kStateSize] = {0, model.wheel_radius, 0, uniform(-0.05, 0.05), 0, 0, 0, 0, 0, 0};
    Eigen::Vector4d qd(uniform(-0.2, 1.5), 0.0, 0.0, uniform(-1.0, 1.0));
    WheelAtImpact rear, front;
    rear.driven = model.rear_driven, front.driven = model.front_driven;
    Pivot pivot = Pivot::kRear;
    const int config = static_cast<int>(unit(rng) * 4);
    if (config == 0 || config == 1) {  // rear rolls (ground), front lands on the ground or the step top
      q[2] = config == 0 ? 0.0 : std::asin(H / L);
      qd(2) = uniform(-6.0, -0.05);
      rear.in_contact = front.in_contact = true;
    } else if (config == 2) {  // front rolls on the top, rear lands on the top
      pivot = Pivot::kFront;
      qd(2) = uniform(0.05, 6.0);
      rear.in_contact = front.in_contact = true;
    } else {  // one wheel lands alone
      pivot = unit(rng) < 0.5 ? Pivot::kRear : Pivot::kFront;
      q[2] = uniform(-0.6, 0.8);
      qd(1) = uniform(-2.0, -0.05);
      qd(2) = uniform(-4.0, 4.0);
      (pivot == Pivot::kRear ? rear : front).in_contact = true;
    }
    // Rims: a rolling driven wheel's rim moves with its axle; a landing driven
    // wheel's rim turns at the commanded speed, its axle's speed or not.
    const BothWheels wh = [&] {
      double y[kStateSize];
      std::copy(q, q + kStateSize, y);
      for (int j = 0; j < 4; ++j) y[4 + j] = qd(j);
      return ComputeWheels(model, pivot, y);
    }();
    rear.rim_speed_mps = wh.rear.vx + (config == 2 || config == 3 ? uniform(-0.3, 0.3) : 0.0);
    front.rim_speed_mps = (config <= 1 ? wh.rear.vx : wh.front.vx) + (config == 3 ? uniform(-0.3, 0.3) : 0.0);
    const double stop_draw = unit(rng);
    const SliderState slider =
        stop_draw < 0.1 ? SliderState::kAtRearStop : (stop_draw < 0.2 ? SliderState::kAtFrontStop : SliderState::kFree);
    const std::vector<ImpactContact> contacts = WheelContacts(model, pivot, q, rear, front, slider, mu);
    const FrictionalImpactResult r =
        SolveFrictionalImpact(ComputeMassMatrixAndBias(model, pivot, q).mass, qd, contacts);
    if (!r.consistent) {
      ++flagged;
      continue;
    }
    ++consistent;
    std::string why;
    if (Verified(model, pivot, q, qd, contacts, r, &why)) ++verified;
    else if (first_failure.empty()) first_failure = fmt::format("case {}: {}", i, why);
    if (r.consistent_cases > 1) ++several;
    int closed_wheels = 0;
    for (size_t k = 0; k < contacts.size(); ++k) {
      if (contacts[k].name == "slider_stop") continue;
      const ContactImpulse& c = r.contacts[k];
      if (c.mode == ContactMode::kOpen && contacts.size() >= 2) ++lift_off;
      if (c.mode != ContactMode::kOpen) ++closed_wheels;
      if (c.mode == ContactMode::kStick) ++stick;
      if (c.mode == ContactMode::kSlipForward || c.mode == ContactMode::kSlipBackward) ++slip;
    }
    if (closed_wheels == 2) ++two_closed;
  }
  const std::string summary = fmt::format(
      "{} random landings: {} consistent ({} verified independently, {} with several consistent cases), "
      "{} flagged inconsistent; wheel contacts: {} opened, {} stick, {} slip; {} with both wheels closed",
      kCases, consistent, verified, several, flagged, lift_off, stick, slip, two_closed);
  std::cout << summary << "\n";
  RecordProperty("summary", summary);
  RecordProperty("consistent", consistent);
  RecordProperty("flagged", flagged);
  EXPECT_EQ(consistent + flagged, kCases);
  EXPECT_EQ(verified, consistent) << first_failure;
  // Every case of the law occurs in the sweep, and a consistent solution is
  // the rule, not the exception.
  EXPECT_GT(lift_off, 0);
  EXPECT_GT(stick, 0);
  EXPECT_GT(slip, 0);
  EXPECT_GT(two_closed, 0);
  EXPECT_LE(flagged, kCases / 100);  // measured: 0 of 2,000
}

// ---------------------------------------------------------------------------
// examples/climbing.toml's front landing on the top, under today's law and
// under the frictional one (issue 9's measurement).

/// The first event of this kind (event kinds are read here only).
std::optional<double> FirstEventTime(const Result& r, const std::string& kind) {
  for (const Event& e : r.events)
    if (ToString(e) == kind) return e.t_s;
  return std::nullopt;
}

TEST(FrictionalImpact, ClimbingExampleFrontLandingOnTheTop) {
  Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  const std::optional<double> t_land = FirstEventTime(Simulate(sc), "front_landing_top");
  ASSERT_TRUE(t_land.has_value());
  // The state just before the landing: the end of a run stopped 1 microsecond earlier.
  sc.simulation.duration_s = *t_land - 1e-6;
  const Result pre = Simulate(sc);
  const Sample& s = pre.trajectory.back();
  ASSERT_EQ(s.phase.Name(), "REAR_PIVOT");  // rear wheel rolling on the ground: Z' = 0
  const RigidModel model(sc);
  double y[kStateSize] = {s.x_m, s.z_m, s.theta_rad, s.delta_m, s.speed_mps, 0.0, s.theta_dot_radps, s.delta_dot_mps, 0, 0};
  const Eigen::Vector4d qd(y[4], y[5], y[6], y[7]);
  const BothWheels wh = ComputeWheels(model, Pivot::kRear, y);

  // Today's law: all closed with the rolling driven rear keeping its speed;
  // else the landing wheel alone.
  Phase all;
  all.front = Surface::kTop;
  const ImpactSolution closed = SolveImpact(model, all, Pivot::kRear, y, 0);
  Phase front_only = all;
  front_only.rear = Surface::kNone;
  double yf[kStateSize];
  std::copy(y, y + kStateSize, yf);
  ChangePivot(model, Pivot::kRear, Pivot::kFront, yf);
  const ImpactSolution alone = SolveImpact(model, front_only, Pivot::kFront, yf, -1);
  const double closed_friction = std::abs(closed.drive_impulse) / (closed.rear_impulse + closed.front_impulse);

  // The frictional law: both tyres driven (all-wheel drive), rims at the
  // commanded speed (the rolling rear axle's).
  const std::vector<ImpactContact> contacts =
      WheelContacts(model, Pivot::kRear, y, WheelAtImpact{true, model.rear_driven, wh.rear.vx},
                    WheelAtImpact{true, model.front_driven, wh.rear.vx}, SliderState::kFree, sc.robot.tire_friction);
  const FrictionalImpactResult r = SolveFrictionalImpact(ComputeMassMatrixAndBias(model, Pivot::kRear, y).mass, qd, contacts);
  ASSERT_TRUE(r.consistent);
  double ya[kStateSize];
  std::copy(y, y + kStateSize, ya);
  for (int i = 0; i < 4; ++i) ya[4 + i] = r.qd_after(i);
  const BothWheels after = ComputeWheels(model, Pivot::kRear, ya);
  const std::string report = fmt::format(
      "climbing.toml front landing on the top at t = {:.4f} s (theta' = {:.3f} rad/s, front vz = {:.3f} m/s):\n"
      "  today's all-closed: rear impulse {:.4f} N s, front {:.4f} N s, drive impulse {:.4f} N s (|F|/N {:.2f});"
      " landing wheel alone: rear vz after {:.4f} m/s ({})\n"
      "  frictional: rear {} (impulse {:.4f} N s, vz after {:.4f} m/s), front {} (|F|/N {:.3f}, mu {:.2f});"
      " rear axle vx {:.4f} -> {:.4f} m/s, front axle vx {:.4f} -> {:.4f} m/s; {} consistent case(s)",
      *t_land, s.theta_dot_radps, wh.front.vz, closed.rear_impulse, closed.front_impulse, closed.drive_impulse,
      closed_friction, alone.rear_vertical_velocity, alone.rear_vertical_velocity < 0 ? "rear pushed into the ground" : "rear lifts",
      ToString(r.contacts[0].mode), r.contacts[0].normal_impulse_ns, r.contacts[0].normal_velocity_after,
      ToString(r.contacts[1].mode), r.contacts[1].FrictionUsed(), sc.robot.tire_friction, wh.rear.vx, after.rear.vx,
      wh.front.vx, after.front.vx, r.consistent_cases);
  std::cout << report << "\n";
  RecordProperty("climbing_front_landing", report);
  // Today's law is inconsistent here (issue 9): all closed pulls the rear, the
  // landing wheel alone pushes it into the ground.
  EXPECT_LT(closed.rear_impulse, 0.0);
  EXPECT_LT(alone.rear_vertical_velocity, 0.0);
  // The frictional law: the landing tyre sticks inside its cone, the rear lifts.
  EXPECT_EQ(r.contacts[0].mode, ContactMode::kOpen);
  EXPECT_GT(r.contacts[0].normal_velocity_after, 0.0);
  EXPECT_EQ(r.contacts[1].mode, ContactMode::kStick);
  EXPECT_LT(r.contacts[1].FrictionUsed(), sc.robot.tire_friction);
  EXPECT_GE(r.loss_j, 0.0);
}

TEST(FrictionalImpact, RefusesMoreContactsThanItsFixedCapacity) {
  // Four frictional contacts (8 impulses) are the most the allocation-free
  // solver holds (a wheel wedged in the step's foot has two contacts, issue
  // 26: with the other wheel and the slider's stop, 7); a fifth is a clear
  // error, not an overrun.
  ImpactContact wheel;
  wheel.name = "wheel";
  wheel.normal = Eigen::Vector4d(0.0, 1.0, 0.0, 0.0);
  wheel.frictional = true;
  wheel.tangent_velocity = wheel.tangent_impulse = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  wheel.mu = 0.5;
  const Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  const Eigen::Vector4d qd(0.1, -0.2, 0.0, 0.0);
  EXPECT_NO_THROW(SolveFrictionalImpact(M, qd, std::vector<ImpactContact>(4, wheel)));
  EXPECT_THROW(SolveFrictionalImpact(M, qd, std::vector<ImpactContact>(5, wheel)), std::invalid_argument);
}

}  // namespace

// ---------------------------------------------------------------------------
// ImpactCaseScope: the sensitivities' moved resets keep the nominal's case.

namespace {

/// An all-wheel-drive landing with both wheels and the slider stop (4 x 4 x 2 cases).
struct CaseScopeLanding {
  Scenario sc = Robot(DriveLayout::kAll);
  RigidModel model{sc};
  double q[kStateSize] = {0.2, model.wheel_radius, 0.0, 0.01, 0, 0, 0, 0, 0, 0};
  std::vector<ImpactContact> Contacts(const double* y) const {
    return WheelContacts(model, Pivot::kRear, y, WheelAtImpact{true, true, 0.5}, WheelAtImpact{true, true, 0.5},
                         SliderState::kAtRearStop, 0.8);
  }
  FrictionalImpactResult Solve(const Eigen::Vector4d& qd) const {
    return SolveFrictionalImpact(ComputeMassMatrixAndBias(model, Pivot::kRear, q).mass, qd, Contacts(q));
  }
};

bool SameBits(const FrictionalImpactResult& a, const FrictionalImpactResult& b) {
  if (a.consistent != b.consistent || a.contacts.size() != b.contacts.size()) return false;
  for (int i = 0; i < 4; ++i)
    if (std::memcmp(&a.qd_after(i), &b.qd_after(i), sizeof(double)) != 0) return false;
  for (std::size_t k = 0; k < a.contacts.size(); ++k)
    if (a.contacts[k].mode != b.contacts[k].mode ||
        std::memcmp(&a.contacts[k].normal_impulse_ns, &b.contacts[k].normal_impulse_ns, sizeof(double)) != 0 ||
        std::memcmp(&a.contacts[k].tangent_impulse_ns, &b.contacts[k].tangent_impulse_ns, sizeof(double)) != 0)
      return false;
  return std::memcmp(&a.loss_j, &b.loss_j, sizeof(double)) == 0 &&
         std::memcmp(&a.drive_work_j, &b.drive_work_j, sizeof(double)) == 0;
}

}  // namespace

TEST(ImpactCaseScope, AReplayedCaseThatStillWinsGivesTheEnumerationsBitsAfterSolvingOneCase) {
  const CaseScopeLanding f;
  const Eigen::Vector4d qd(0.4, -0.3, -1.5, 0.2);
  ImpactCaseTrace trace;
  FrictionalImpactResult recorded;
  {
    const ImpactCaseScope record(ImpactCaseScope::Mode::kRecord, &trace);
    recorded = f.Solve(qd);
  }
  ASSERT_TRUE(recorded.consistent);
  ASSERT_EQ(trace.entries.size(), 1u);
  EXPECT_GE(trace.entries[0].code, 0);
  EXPECT_EQ(recorded.cases_tried, 32);  // recording enumerates as always
  // A state moved as a difference moves it: the same case wins.
  const Eigen::Vector4d moved = qd * (1.0 + 1e-7);
  const FrictionalImpactResult enumerated = f.Solve(moved);
  FrictionalImpactResult replayed;
  {
    const ImpactCaseScope replay(ImpactCaseScope::Mode::kReplay, &trace);
    replayed = f.Solve(moved);
  }
  EXPECT_TRUE(SameBits(replayed, enumerated));
  EXPECT_EQ(replayed.cases_tried, 1);
  EXPECT_EQ(enumerated.cases_tried, 32);
  // No scope open: the enumeration again (the scope closed with its block).
  EXPECT_EQ(f.Solve(moved).cases_tried, 32);
}

TEST(ImpactCaseScope, AReplayedCaseThatIsNotConsistentThereFallsBackToTheEnumeration) {
  const CaseScopeLanding f;
  const Eigen::Vector4d down(0.4, -0.3, -1.5, 0.2), up(0.4, 0.3, 1.5, -0.2);
  ImpactCaseTrace trace;
  {
    const ImpactCaseScope record(ImpactCaseScope::Mode::kRecord, &trace);
    ASSERT_TRUE(f.Solve(down).consistent);
  }
  // Separating velocities: every contact opens, not the landing's case.
  const FrictionalImpactResult enumerated = f.Solve(up);
  FrictionalImpactResult replayed;
  {
    const ImpactCaseScope replay(ImpactCaseScope::Mode::kReplay, &trace);
    replayed = f.Solve(up);
  }
  ASSERT_TRUE(enumerated.consistent);
  EXPECT_TRUE(SameBits(replayed, enumerated));
  EXPECT_EQ(replayed.cases_tried, 32);
  for (const ContactImpulse& c : replayed.contacts) EXPECT_EQ(c.mode, ContactMode::kOpen);
}

TEST(ImpactCaseScope, ACallWhoseContactsDifferFromTheRecordedOnesEnumerates) {
  const CaseScopeLanding f;
  const Eigen::Vector4d qd(0.4, -0.3, -1.5, 0.2);
  ImpactCaseTrace trace;
  {
    const ImpactCaseScope record(ImpactCaseScope::Mode::kRecord, &trace);
    ASSERT_TRUE(f.Solve(qd).consistent);
  }
  // One wheel only (another signature): the recorded case is not used.
  const std::vector<ImpactContact> one = WheelContacts(f.model, Pivot::kRear, f.q, WheelAtImpact{true, true, 0.5},
                                                       WheelAtImpact{}, SliderState::kFree, 0.8);
  const Eigen::Matrix4d M = ComputeMassMatrixAndBias(f.model, Pivot::kRear, f.q).mass;
  const FrictionalImpactResult enumerated = SolveFrictionalImpact(M, qd, one);
  FrictionalImpactResult replayed;
  {
    const ImpactCaseScope replay(ImpactCaseScope::Mode::kReplay, &trace);
    replayed = SolveFrictionalImpact(M, qd, one);
  }
  EXPECT_TRUE(SameBits(replayed, enumerated));
  EXPECT_EQ(replayed.cases_tried, 4);
}

}  // namespace stepsynth
