// SolveDynamics (core/model/phase_dynamics.cpp) keeps the set-up of the phase
// it solved last in the caller's SolveWorkspace (phase_equations.hpp): its
// results must be those of a fresh set-up, bit for bit, whether the kept
// set-up holds or the phase, pivot, drive layout or traction arm changed in
// between, with either rail friction law.
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/phase_equations.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {
namespace {

std::vector<Phase> FlatPhases() {
  std::vector<Phase> out;
  const Surface surfaces[] = {Surface::kNone, Surface::kGround, Surface::kTop};
  for (Surface rear : surfaces)
    for (Surface front : surfaces)
      for (SliderState slider :
           {SliderState::kFree, SliderState::kAtRearStop, SliderState::kLocked, SliderState::kStuck})
        for (Skid skid : {Skid::kNone, Skid::kRear, Skid::kFront})
          for (Slip slip : {Slip::kNone, Slip::kForward})
            for (RailSlide rail : {RailSlide::kSmoothed, RailSlide::kForward, RailSlide::kBackward}) {
              Phase p;
              p.rear = rear, p.front = front, p.slider = slider, p.skid = skid, p.slip = slip, p.rail = rail;
              if (skid == Skid::kRear && rear == Surface::kNone) continue;
              if (skid == Skid::kFront && front == Surface::kNone) continue;
              if (skid != Skid::kNone && slip != Slip::kNone) continue;
              if (slider != SliderState::kFree && rail != RailSlide::kSmoothed) continue;  // a free slider's only
              out.push_back(p);
            }
  return out;
}

/// Every member, compared as bits (NaN included).
void ExpectIdentical(const Dynamics& a, const Dynamics& b, const std::string& what) {
  const double x[] = {a.qdd(0), a.qdd(1), a.qdd(2), a.qdd(3), a.rear_load, a.front_load, a.rear_traction,
                      a.front_traction, a.traction, a.friction_required, a.stop_force, a.rail_normal,
                      a.drive_power, a.dissipation_power, a.slip_power, a.rear_vertical_accel,
                      a.front_vertical_accel};
  const double y[] = {b.qdd(0), b.qdd(1), b.qdd(2), b.qdd(3), b.rear_load, b.front_load, b.rear_traction,
                      b.front_traction, b.traction, b.friction_required, b.stop_force, b.rail_normal,
                      b.drive_power, b.dissipation_power, b.slip_power, b.rear_vertical_accel,
                      b.front_vertical_accel};
  EXPECT_EQ(std::memcmp(x, y, sizeof x), 0) << what;
  EXPECT_EQ(a.ok, b.ok) << what;
}

/// SolveDynamics through a workspace.
Dynamics Kept(SolveWorkspace& ws, const RigidModel& model, const Phase& p, Pivot pivot, double a, const double* y,
              double rim) {
  Dynamics d;
  SolveDynamics(model, p, pivot, a, y, rim, ws, d);
  return d;
}

TEST(PhaseDynamics, AKeptPhaseSetUpGivesTheResultsOfAFreshSetUp) {
  Scenario rear_sc;  // the thesis's final robot, with rail friction
  rear_sc.profile = AccelerationProfile({{0.0, 0.0}});
  Scenario front_sc = rear_sc;
  front_sc.robot.drive = DriveLayout::kFront;
  Scenario simple_sc = rear_sc;
  simple_sc.simulation.traction_torque = TractionTorque::kSimple;  // traction arm 0
  const RigidModel rear(rear_sc), front(front_sc), simple(simple_sc);
  const RigidModel &rear_fresh = rear, &front_fresh = front, &simple_fresh = simple;
  SolveWorkspace ws;  // one workspace across the models, to test its keys

  std::mt19937 rng(13);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), speed(-2.0, 2.0), accel(-5.0, 5.0);
  auto state = [&] {
    return std::vector<double>{speed(rng), 0.04,       angle(rng), 0.05, speed(rng),
                               speed(rng), speed(rng), speed(rng), 0.0,  0.0};
  };
  int compared = 0;
  const std::vector<Phase> phases = FlatPhases();
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const Phase& p = phases[k];
    const Phase& other = phases[(k + 7) % phases.size()];
    const Pivot pivot = p.RearTouches() || !p.FrontTouches() ? Pivot::kRear : Pivot::kFront;
    const std::vector<double> y1 = state(), y2 = state(), y3 = state();
    const double a1 = accel(rng), a2 = accel(rng), a3 = accel(rng), rim = speed(rng);
    // Fresh set-ups first, then the workspace's sequence: a miss, a hit,
    // other models and another phase, and the phase again.
    const Dynamics f1 = SolveDynamics(rear_fresh, p, pivot, a1, y1.data(), rim);
    const Dynamics f2 = SolveDynamics(rear_fresh, p, pivot, a2, y2.data(), rim);
    const Dynamics f_front = SolveDynamics(front_fresh, p, pivot, a2, y2.data(), rim);
    const Dynamics f_simple = SolveDynamics(simple_fresh, p, pivot, a3, y3.data(), rim);
    const Dynamics f_other = SolveDynamics(rear_fresh, other, Pivot::kRear, a1, y1.data(), rim);
    const Dynamics f_rear_pivot = SolveDynamics(rear_fresh, p, Pivot::kRear, a3, y3.data(), rim);
    const Dynamics f3 = SolveDynamics(rear_fresh, p, pivot, a3, y3.data(), rim);
    const std::string name = p.Name();
    ExpectIdentical(Kept(ws, rear, p, pivot, a1, y1.data(), rim), f1, name + " first");
    ExpectIdentical(Kept(ws, rear, p, pivot, a2, y2.data(), rim), f2, name + " again");
    ExpectIdentical(Kept(ws, simple, p, pivot, a3, y3.data(), rim), f_simple, name + " simple torque");
    ExpectIdentical(Kept(ws, front, p, pivot, a2, y2.data(), rim), f_front, name + " front drive");
    ExpectIdentical(Kept(ws, rear, other, Pivot::kRear, a1, y1.data(), rim), f_other, other.Name());
    ExpectIdentical(Kept(ws, rear, p, Pivot::kRear, a3, y3.data(), rim), f_rear_pivot, name + " rear pivot");
    ExpectIdentical(Kept(ws, rear, p, pivot, a3, y3.data(), rim), f3, name + " after the others");
    compared += 7;
  }
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace stepsynth
