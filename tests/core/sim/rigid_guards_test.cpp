// The rigid model's guard table: complete, named, ordered; and its guards do
// not stop the integrator where a wheel's contact pins their value.
#include "core/sim/rigid_guards.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {
namespace {

TEST(RigidGuards, EveryGuardHasANameAValueADirectionAResetAndWhereItApplies) {
  const auto& table = RigidGuardTable();
  std::set<std::string> names;
  for (int i = 0; i < kGuardCount; ++i) {
    const GuardSpec& g = table[i];
    EXPECT_EQ(static_cast<int>(g.id), i) << "the table is indexed by GuardId";
    ASSERT_NE(g.name, nullptr) << i;
    EXPECT_FALSE(std::string(g.name).empty()) << i;
    EXPECT_TRUE(names.insert(g.name).second) << "duplicate name " << g.name;
    EXPECT_NE(g.value, nullptr) << g.name;
    EXPECT_NE(g.direction, nullptr) << g.name;
    EXPECT_NE(g.reset, nullptr) << g.name;
    EXPECT_NE(g.applies, nullptr) << g.name;
    EXPECT_GE(g.wheel, -1) << g.name;
    EXPECT_LE(g.wheel, 1) << g.name;
  }
}

TEST(RigidGuards, PrioritiesAreUnique) {
  std::set<int> priorities;
  for (const GuardSpec& g : RigidGuardTable()) EXPECT_TRUE(priorities.insert(g.priority).second) << g.name;
}

TEST(RigidGuards, DirectionsAreNeverNone) {
  // kNone is the run's mark for a guard that does not apply (GuardSpec::applies).
  Mode m;
  for (Skid skid : {Skid::kNone, Skid::kRear, Skid::kFront}) {
    m.phase.skid = skid;
    for (const GuardSpec& g : RigidGuardTable()) EXPECT_NE(g.direction(m), GuardDirection::kNone) << g.name;
  }
  m.phase.skid = Skid::kRear;
  EXPECT_EQ(RigidGuardTable()[static_cast<int>(GuardId::kRearLoad)].direction(m), GuardDirection::kRising)
      << "skid end: load rises";
}

// A wheel on the step's corner is held at distance r from it: its clearance is
// 0 throughout and its rate round-off noise around 0, which CVODE's root
// finder takes for minima (and stops on, CV_ILL_INPUT, when two evaluations in
// a row give exactly 0). The clearance-minimum guard is off there; the other
// wheel's still applies.
TEST(RigidGuards, TheClearanceMinimumIsOffForAWheelOnTheCorner) {
  Scenario sc;  // the thesis's final robot
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  const RigidModel m(sc);
  SimState state;
  state.mode.phase = Phase{Surface::kGround, Surface::kCorner};
  StateVector y{};
  y[kIz] = m.wheel_radius, y[kItheta] = 0.1, y[kIxDot] = 0.5, y[kIthetaDot] = 0.3;
  ProjectOntoStepContact(m, state.mode.phase, Pivot::kRear, y.data());
  const GuardContext c = MakeGuardContext(m, sc.simulation, state, 0.0, y.data(), 0.0, 0.0);
  const auto& table = RigidGuardTable();
  const GuardSpec& front = table[static_cast<int>(GuardId::kFrontClearanceMin)];
  EXPECT_EQ(GuardValue(front, c), kInactiveGuard);
  // The rear wheel, on the ground before the riser, keeps its exact minimum.
  const GuardSpec& rear = table[static_cast<int>(GuardId::kRearClearanceMin)];
  EXPECT_NE(GuardValue(rear, c), kInactiveGuard);
  EXPECT_LT(std::abs(GuardValue(rear, c)), 10.0) << "a clearance rate in m/s";
}

// The root search of DOPRI5 evaluates the guards that change sign inside a
// step without a contact solve when none of them needs one
// (RigidRun::GuardsOf): those guards must read nothing of it.
TEST(RigidGuards, TheGuardsThatNeedNoContactSolveGiveTheSameValuesWithoutOne) {
  Scenario sc;  // the thesis's final robot
  sc.profile = AccelerationProfile({{0.0, 0.0}});
  const RigidModel m(sc);
  Phase skid{Surface::kGround, Surface::kGround};
  skid.skid = Skid::kRear;
  Phase stop{Surface::kGround, Surface::kNone};
  stop.slider = SliderState::kAtRearStop;
  Phase slip{Surface::kGround, Surface::kGround};
  slip.slip = Slip::kForward;
  const Phase phases[] = {Phase{Surface::kGround, Surface::kGround}, Phase{Surface::kGround, Surface::kNone},
                          Phase{Surface::kNone, Surface::kNone},     Phase{Surface::kGround, Surface::kCorner},
                          Phase{Surface::kTop, Surface::kTop},       skid, stop, slip};
  const auto& table = RigidGuardTable();
  int compared = 0;
  for (const Phase& phase : phases) {
    SimState state;
    state.mode.phase = phase;
    StateVector y{};
    y[kIx] = 0.3, y[kIz] = m.wheel_radius + 0.01, y[kItheta] = 0.1, y[kIdelta] = 0.05;
    y[kIxDot] = 0.5, y[kIzDot] = -0.1, y[kIthetaDot] = 0.3, y[kIdeltaDot] = -0.2;
    if (phase.StepContactWheel() >= 0) ProjectOntoStepContact(m, phase, Pivot::kRear, y.data());
    const GuardContext full = MakeGuardContext(m, sc.simulation, state, 0.1, y.data(), 0.5, 0.0);
    const GuardContext bare = MakeStateGuardContext(m, sc.simulation, state, 0.1, y.data(), 0.5);
    EXPECT_FALSE(bare.has_dynamics);
    for (const GuardSpec& g : table) {
      if (g.needs_dynamics) continue;
      const double a = GuardValue(g, full), b = GuardValue(g, bare);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << g.name << " in " << phase.Name();
      ++compared;
    }
  }
  EXPECT_GT(compared, 8 * 15);
  // And the others do read it: a wheel's load is off without a solve.
  SimState state;
  StateVector y{};
  y[kIz] = m.wheel_radius;
  const GuardSpec& load = table[static_cast<int>(GuardId::kRearLoad)];
  EXPECT_TRUE(load.needs_dynamics);
  EXPECT_NE(GuardValue(load, MakeGuardContext(m, sc.simulation, state, 0.0, y.data(), 0.0, 0.0)),
            GuardValue(load, MakeStateGuardContext(m, sc.simulation, state, 0.0, y.data(), 0.0)));
}

// GuardValue is the entry's value where its mode condition holds and
// kInactiveGuard elsewhere, over every phase (at most one wheel on the step's
// corner or face), hold, drive layout and traction model, with and without a
// step; ActiveGuardsFor lists exactly the guards whose condition holds. (That
// the run's kept list is current is tested end to end through
// testing::EveryGuardOracle, rigid_run_test.cpp.)
TEST(RigidGuards, AGuardIsOffWhereItsModeConditionFailsAndListedWhereItHolds) {
  const auto& table = RigidGuardTable();
  const Surface surfaces[] = {Surface::kNone, Surface::kGround, Surface::kTop, Surface::kCorner, Surface::kFace};
  long checked = 0, inactive = 0;
  for (bool has_step : {true, false}) {
    for (DriveLayout drive : {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll}) {
      for (Traction traction : {Traction::kRolling, Traction::kSlip}) {
        Scenario sc;  // the thesis's final robot
        sc.profile = AccelerationProfile({{0.0, 2.0}, {1.0, -3.0}});
        if (!has_step) sc.step.height_m = 0.0;
        sc.robot.drive = drive;
        sc.robot.traction = traction;
        const RigidModel m(sc);
        for (Surface rear : surfaces) for (Surface front : surfaces) {
          Phase phase{rear, front};
          if (phase.StepContactWheel() >= 0 && (rear == Surface::kCorner || rear == Surface::kFace) &&
              (front == Surface::kCorner || front == Surface::kFace))
            continue;  // one wheel on the step's corner or face at most
          for (SliderState slider : {SliderState::kFree, SliderState::kAtRearStop, SliderState::kAtFrontStop,
                                     SliderState::kLocked, SliderState::kStuck})
          for (Skid skid : {Skid::kNone, Skid::kRear, Skid::kFront})
          for (Slip slip : {Slip::kNone, Slip::kForward, Slip::kBackward})
          for (RailSlide rail : {RailSlide::kSmoothed, RailSlide::kForward, RailSlide::kBackward})
          for (bool held : {false, true}) {
            phase.slider = slider, phase.skid = skid, phase.slip = slip, phase.rail = rail;
            SimState state;
            state.mode.phase = phase;
            state.held = held;
            const ActiveGuards active = ActiveGuardsFor(m, state);
            std::set<int> listed(active.index.begin(), active.index.begin() + active.count);
            StateVector y{};
            y[kIx] = 0.3, y[kIz] = m.wheel_radius + 0.02, y[kItheta] = 0.1, y[kIdelta] = 0.05;
            y[kIxDot] = 0.4, y[kIzDot] = -0.1, y[kIthetaDot] = 0.1, y[kIdeltaDot] = 0.2;
            const GuardContext c = MakeGuardContext(m, sc.simulation, state, 0.3, y.data(), -0.5, 0.1);
            for (const GuardSpec& g : table) {
              ++checked;
              const bool applies = g.applies(m, state.mode, state.held, g.wheel);
              EXPECT_EQ(listed.count(static_cast<int>(g.id)) == 1, applies) << g.name << " in " << phase.Name();
              if (applies) continue;
              ++inactive;
              EXPECT_EQ(GuardValue(g, c), kInactiveGuard) << g.name << " in " << phase.Name();
            }
          }
        }
      }
    }
  }
  EXPECT_GT(inactive, checked / 3) << "most guards apply in a few modes only";
}

// Regression, end to end: examples/climbing.toml started 0.48 m from the riser
// pushes its front wheel up the riser face onto the corner, where it is held
// while the robot pitches forward; the clearance-minimum guard on the corner
// made the run end in solver_failure ("cvRcheck2: Root found at and very near
// t"), also at 0.515, 0.53 and 0.55 m (5 mm sweep of 0.3-1.2 m). The exact zeros
// depend on round-off, so the test reads the example itself (Climber() differs
// from it by 1e-17 s in two knot times and never hit them).
TEST(RigidGuards, TheClimbingExampleHeldOnTheCornerEndsInAnOutcomeNotASolverFailure) {
  for (const double gap_m : {0.48, 0.515, 0.53, 0.55}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
    sc.step.gap_m = gap_m;
    sc.simulation.sample_rate_hz = 0.0;
    const Result r = Simulate(sc);
    EXPECT_EQ(r.outcome, Outcome::kFlippedForward) << "gap " << gap_m << ": " << r.message;
    const bool reached_corner = std::any_of(r.events.begin(), r.events.end(), [](const Event& e) {
      return e.Is(EventKind::kFaceToCorner, Side::kFront);
    });
    EXPECT_TRUE(reached_corner) << "gap " << gap_m << ": the run no longer holds the front wheel on the corner";
    EXPECT_LT(r.margins.front_clearance_m, 0.0) << "gap " << gap_m << ": it touched the riser";
  }
}

// Regression (issue 13): two scattered variants of examples/climbing.toml
// (samples 53 and 83 of `stepsynth robustness` with seed 1 and the exact rail
// friction) land the front wheel on the corner and the impact throws the
// rear wheel up for 0.6 ms and 3.8 ms. The rear wheel's ground guard started
// the flight at -7e-18 m, on the side a landing ends on, so a Runge-Kutta
// step that spanned the whole hop saw no sign change: the wheel passed
// through the ground and the run went on to land it on the riser face, with
// a climb margin 46 mm off CVODE's. With the guard's 1 nm slack every
// integrator sees the hop and they agree. Since issue 26 the landing on the
// corner keeps a wheel that it would throw up slower than
// simulation.zeno_velocity on its surface (LandOnStep's Zeno rule,
// docs/model.md section 4): the first variant's 0.6 ms hop (below 0.01 m/s) is
// gone, the rear stays on the ground, and the integrators still agree.
TEST(RigidGuards, TheRearWheelsHopAfterTheFrontLandsOnTheCornerIsSeenByEveryIntegrator) {
  struct Variant {
    double gap_m, switch1_s, switch2_s, switch3_s, level1, level2, level3, tire_friction;
    bool hops;
  };
  for (const Variant& v : {Variant{0.38289992913835014, 0.2661765087068137, 0.4886798463304508, 0.6775327692286885,
                                   6.938295167884596, -6.6725765985861365, 4.83595404739971, 0.9403893759127075, false},
                           Variant{0.38445799476013615, 0.27480712696202364, 0.4776135753797518, 0.6881323750142893,
                                   6.721656591384197, -6.5552129522058165, 5.235879780607904, 0.808310929276413, true}}) {
    Scenario sc = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/climbing.toml");
    sc.step.gap_m = v.gap_m;
    sc.robot.tire_friction = v.tire_friction;
    sc.profile = AccelerationProfile({{0.0, v.level1}, {v.switch1_s, v.level1}, {v.switch1_s + 0.001, v.level2},
                                      {v.switch2_s, v.level2}, {v.switch2_s + 0.001, v.level3},
                                      {v.switch3_s, v.level3}, {v.switch3_s + 0.001, 0.0}});
    sc.simulation.rail_friction_model = RailFriction::kCoulomb;
    sc.simulation.sample_rate_hz = 0.0;
    std::vector<double> margins;
    for (IntegratorKind kind : {IntegratorKind::kCvode, IntegratorKind::kDopri5, IntegratorKind::kTsit5}) {
      sc.simulation.integrator = kind;
      const Result r = Simulate(sc);
      const auto corner = std::find_if(r.events.begin(), r.events.end(), [](const Event& e) {
        return e.Is(EventKind::kLandingCorner, Side::kFront);
      });
      ASSERT_NE(corner, r.events.end()) << ToString(kind) << " gap " << v.gap_m << "\n" << r.FullReport();
      const bool hop_seen = std::any_of(corner, r.events.end(), [&](const Event& e) {
        return e.Is(EventKind::kLandingGround, Side::kRear) && e.t_s < corner->t_s + 0.01;
      });
      EXPECT_EQ(hop_seen, v.hops) << ToString(kind) << " gap " << v.gap_m
                                  << (v.hops ? ": the rear wheel's hop went unseen\n"
                                             : ": the rear wheel hopped slower than zeno_velocity\n")
                                  << r.FullReport();
      EXPECT_EQ(r.outcome, Outcome::kFlippedForward) << ToString(kind) << " gap " << v.gap_m;
      margins.push_back(r.margins.climb_margin_m);
    }
    EXPECT_NEAR(margins[1], margins[0], 1e-6) << "DOPRI5 against CVODE, gap " << v.gap_m;
    EXPECT_NEAR(margins[2], margins[0], 1e-6) << "TSIT5 against CVODE, gap " << v.gap_m;
  }
}

// robot.traction = "slip": beside a wheel on the step's corner the flat
// driven tyre has the two tyre-slip guards, with the flat ones' directions
// (start: the friction left falls through 0; end: the slip velocity, axle
// minus rims, falls through 0 in a forward slip and rises in a backward one),
// and their values are that wheel's own (its load and force; its axle's
// speed against the servo's rims).
TEST(RigidGuards, BesideAWheelOnTheCornerTheTyreSlipGuardsApplyWithTheirDirections) {
  Scenario sc;  // the thesis's final robot, rear drive
  sc.robot.drive = DriveLayout::kRear;
  sc.robot.traction = Traction::kSlip;
  sc.profile = AccelerationProfile({{0.0, 1.0}});
  const RigidModel m(sc);
  const auto& table = RigidGuardTable();
  const GuardSpec& start = table[static_cast<int>(GuardId::kTyreSlipStart)];
  const GuardSpec& end = table[static_cast<int>(GuardId::kTyreSlipEnd)];
  SimState state;
  state.mode.phase = Phase{Surface::kGround, Surface::kCorner};
  StateVector y{};
  y[kIz] = m.wheel_radius, y[kItheta] = 0.1, y[kIxDot] = 0.5, y[kIthetaDot] = 0.3;
  ProjectOntoStepContact(m, state.mode.phase, Pivot::kRear, y.data());
  EXPECT_TRUE(start.applies(m, state.mode, false, start.wheel));
  EXPECT_FALSE(start.applies(m, state.mode, true, start.wheel)) << "held by the brake: it rolls";
  EXPECT_FALSE(end.applies(m, state.mode, false, end.wheel));
  EXPECT_EQ(start.direction(state.mode), GuardDirection::kFalling);
  const GuardContext rolling = MakeGuardContext(m, sc.simulation, state, 0.0, y.data(), 1.0, 0.0);
  EXPECT_NEAR(GuardValue(start, rolling),
              m.tire_friction * rolling.dynamics.rear_load - std::abs(rolling.dynamics.rear_traction), 1e-12);
  for (Slip slip : {Slip::kForward, Slip::kBackward}) {
    state.mode.phase.slip = slip;
    EXPECT_FALSE(start.applies(m, state.mode, false, start.wheel));
    EXPECT_TRUE(end.applies(m, state.mode, false, end.wheel));
    EXPECT_EQ(end.direction(state.mode), slip == Slip::kForward ? GuardDirection::kFalling : GuardDirection::kRising);
    GuardContext c = MakeGuardContext(m, sc.simulation, state, 0.0, y.data(), 1.0, 0.0);
    c.slip_rim_speed = 0.8;
    EXPECT_NEAR(GuardValue(end, c), c.wheels.rear.vx - 0.8, 1e-12);
  }
  // The driven rear on the corner is not a flat tyre: its slide is the step's guards'.
  state.mode.phase = Phase{Surface::kCorner, Surface::kTop};
  EXPECT_FALSE(start.applies(m, state.mode, false, start.wheel));
  // And with the default traction none of this applies.
  sc.robot.traction = Traction::kRolling;
  state.mode.phase = Phase{Surface::kGround, Surface::kCorner};
  EXPECT_FALSE(start.applies(RigidModel(sc), state.mode, false, start.wheel));
}

}  // namespace
}  // namespace stepsynth
