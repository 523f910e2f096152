// Exact forward sensitivities of one rigid-model run through its events
// (issue 24): the derivative of every margin, every event time and the end
// state with respect to each parameter, in SI units.
//
// Method (docs/sensitivities.md): the nominal run is recorded (run_recording.hpp);
// the replay then integrates the variational equation dS/dt = f_y S + f_p
// beside y over the nominal run's own accepted steps with Dormand-Prince's
// 5th-order weights, in the nominal mode sequence. f_y S_k + f_p e_k is one
// central directional difference of the run's right-hand side per parameter
// (run_family.hpp: a derivative of a smooth function at a point, not a
// difference of simulations). At each guard root the event time's
// sensitivity comes from the guard by the implicit function theorem,
// dt/dp = -(g_p + g_y S) / (dg/dt), and the sensitivities jump through the
// reset, S+ = R_t dt + R_y (S- + f- dt) + R_p - f+ dt, with the reset's
// directional difference taken at the located root (the reset's own branch:
// the impact's active set, the contact selection). A stop time (profile knot,
// drive switch) moves with its own sensitivity the same way. A margin, the
// least value of its expression over the run, is differentiated at its
// argument: the expression's partial derivative there, plus its rate times
// the event time's sensitivity when the argument is an event.
#pragma once

#include <string>
#include <vector>

#include "core/sensitivity/parameter.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

struct SensitivityOptions {
  /// Directional-difference step relative to each parameter's scale: central
  /// differences, truncation ~ step^2, round-off ~ 1e-16 / step; 1e-6 keeps
  /// both near 1e-10 and a moved profile knot (1e-6 * scale seconds) inside
  /// the first Runge-Kutta stage of the step after it.
  double relative_step = 1e-7;
  /// s: the step of the time derivatives along the trajectory (dg/dt of a
  /// guard at its root, a margin's rate at an event).
  double time_step_s = 1e-7;
  /// Central differences (two moved runs per key, error ~ step^2); false:
  /// forward differences (one moved run, about half the cost, error ~ step,
  /// so ~1e-7 relative; bench/sensitivity_bench.cpp measures both), but wrong
  /// for a key that moves a profile knot: a stage the moved knot has passed
  /// reads the other piece of a(t) and has no other side to fall back on
  /// (docs/sensitivities.md, "The replay grid's accuracy").
  bool central = true;
  /// The relative tolerance of the run whose accepted steps the replay
  /// integrates S over (docs/sensitivities.md, "Cost"): a second run of the
  /// scenario at this rtol (its atol scaled alike) with TSIT5 (an explicit
  /// 5(4) pair, as the replay's Dormand-Prince weights), recorded, if it is
  /// looser than the scenario's own; 0 (or not looser, or Euler): the exact
  /// run's own steps.
  /// The second run must have the exact run's event sequence, or the exact
  /// run's grid is used with a warning. The reported run, the margins' values
  /// and where their arguments lie stay the exact run's. Default 0 (the exact
  /// run's steps), by measurement (docs/sensitivities.md, "Cost"): 1e-5 takes
  /// about 3x fewer steps than rtol 1e-8 but its medians reach 6.5e-4 on the
  /// examples, and 1e-6 errs by up to 5.5e-3 against runs at rtol 1e-11.
  double replay_rtol = 0.0;
};

/// One output and its gradient.
struct OutputSensitivity {
  std::string name;                ///< "climb_margin", "event.3.front_liftoff", "end.theta", ...
  double value = 0.0;              ///< SI
  std::vector<double> gradient;    ///< d value / d parameter k, SI per SI
  bool known = true;               ///< false: no value (an infinite margin: no step) or no gradient
  std::string note;                ///< why not known, or where the margin's argument lies
};

struct SensitivityResult {
  Result run;                           ///< the nominal simulation
  std::vector<std::string> keys;        ///< the parameters, in gradient order
  std::vector<OutputSensitivity> margins;   ///< the seven margins (climb_margin first)
  std::vector<OutputSensitivity> events;    ///< the time of each logged event, in order
  std::vector<OutputSensitivity> end_state; ///< end_time, then the end state (rear-axle frame)
  /// Where the replay could not follow the nominal run exactly (a reset that
  /// takes another branch within the difference step, a stop time that moves
  /// onto another, a margin whose argument the replay does not find).
  std::vector<std::string> warnings;
  long rhs_evaluations = 0;             ///< right-hand-side calls of the replay (nominal and moved)
  /// The replay grid's own run (SensitivityOptions::replay_rtol): its
  /// right-hand-side calls, 0 when the replay ran on the exact run's steps.
  long grid_rhs_evaluations = 0;
  double replay_rtol = 0.0;  ///< the rtol of the run whose steps the replay took (the scenario's: the exact grid)
};

/// The sensitivities of `scenario`'s run (rigid model only; validated first:
/// throws ScenarioError or std::invalid_argument for the thesis model).
SensitivityResult ComputeSensitivities(const Scenario& scenario, const std::vector<SensitivityParameter>& parameters,
                                       const SensitivityOptions& options = {});

}  // namespace stepsynth
