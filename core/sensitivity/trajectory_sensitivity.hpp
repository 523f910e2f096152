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
#include "core/sensitivity/variational_segment.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// How the replay integrates dS/dt = f_y S + f_p between events
/// (docs/sensitivities.md, "Method"; the step-Jacobian route's cost and
/// accuracy: "Cost").
enum class VariationalRoute {
  /// At every Dormand-Prince stage of every step, f_y S_k + f_p e_k as one
  /// directional difference of the right-hand side per key: 1 + 2 per key
  /// per stage (central), 6 stages per step. The reference.
  kStageDifferences,
  /// The Jacobians [f_y | f_p] once per step point (the end of one step is
  /// the start of the next), at the recorded state, by one difference per
  /// state coordinate that f reads (y[0..7]: f never reads the two energy
  /// components) and one per key; A(t), B(t) at the stages in between are
  /// their Lagrange interpolant in time over the segment's step points
  /// (variational_segment.hpp). Forward: 1 + 8 + keys right-hand sides per
  /// step; central: 2 (8 + keys).
  kStepJacobians,
};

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
  /// so ~1e-7 relative; bench/sensitivity_bench.cpp measures both). With
  /// kStageDifferences, forward differences are wrong for a key that moves a
  /// profile knot: a stage the moved knot has passed reads the other piece of
  /// a(t) and has no other side to fall back on (docs/sensitivities.md, "The
  /// replay grid's accuracy"); kStepJacobians builds the -h runs for that.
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
  /// How S is integrated between events (VariationalRoute). With
  /// kStepJacobians and `central` false, every difference is forward (the
  /// Jacobians and the events: guard roots, resets, margins' arguments), and
  /// a run at -h per key is built too, so that a key whose profile knot the
  /// + run has moved past a point is differenced backward there (what plain
  /// forward differences get wrong: docs/sensitivities.md). Default
  /// kStageDifferences, by measurement (docs/sensitivities.md, "Cost"): the
  /// step Jacobians cost 2.5x to 9.3x one simulation forward on the bench's
  /// three examples against the stages' 5.7x to 20x, but their medians
  /// against differences of whole runs grow by up to 30x; forward with
  /// kRungeKutta4 and the chain rules and structural zeros below, 4.63x and
  /// 4.48x on the TSIT5 examples and 2.13x on the CVODE one by instruction
  /// counts, every example under issue 24's 5x (`stepsynth sensitivities
  /// --fast`; "Cost", the subsection of 2026-12-25 13:50).
  VariationalRoute route = VariationalRoute::kStageDifferences;
  /// kStepJacobians: the number of step points A(t) and B(t) are
  /// interpolated through (2: linear, 4: cubic, error O(h^4)); in [2, 8].
  int interpolation_points = 4;
  /// kStepJacobians: the Jacobians are taken at every `jacobian_stride`-th
  /// step point of a segment (and at its ends); in [1, 8].
  int jacobian_stride = 1;
  /// kStepJacobians: a segment between events of fewer accepted steps than
  /// this takes the stage differences (with the route's differences), since
  /// its few points would make the interpolant linear: measured on
  /// thesis_final.toml (central differences), a 1 ms profile ramp of one
  /// step erred by 4e-3 relative on the traction margin by the ramp's knot
  /// time with the interpolant, 2e-5 with the stages (docs/sensitivities.md,
  /// "Cost"). >= 1 (1: every segment interpolated).
  int min_jacobian_steps = 2;
  /// kStepJacobians: how S is integrated over each step on the interpolant
  /// (SegmentScheme): Dormand-Prince's six stages, or the classic 4th-order
  /// Runge-Kutta, whose stages need one interpolation per step and four
  /// products A S; with it, a segment too short for the interpolant
  /// (min_jacobian_steps) takes RK4's four stages of differences too, not
  /// Dormand-Prince's six. Default kDormandPrince (docs/sensitivities.md, "Cost").
  SegmentScheme segment_scheme = SegmentScheme::kDormandPrince;
  /// kStepJacobians: a key whose runs have the nominal run's model constants
  /// (the step's geometry aside: a profile level or knot time, the start
  /// speed, the gap) takes its column of f_p by the chain rule through the
  /// drive acceleration, f_u du/dp, wherever f reads time only through u(t)
  /// (no wheel on the step's corner or face, no slipping tyres): du/dp is
  /// the runs' own u(t) differenced, f_u one difference column for all such
  /// keys (RigidRun::RhsAtAccel). Elsewhere, and for every other key, its own
  /// column. Default true (docs/sensitivities.md, "Cost").
  bool accel_chain_rule = true;
  /// kStepJacobians with forward differences: the slider's stiffness and
  /// damping reach f only through the rail's spring-damper force
  /// Q = -k delta - b delta' and, for b, the damper's power b delta'^2 in the
  /// dissipated energy (core/model/rigid_model.cpp, the phases' dynamics):
  /// their columns are -delta f_Q and -delta' f_Q + b-power's, one f_Q.
  /// Where both keys are among the parameters (their runs differing from the
  /// nominal's scenario in that key alone, no discrete value moved), a point
  /// takes the moved run of the key that moves Q more (|dk delta| against
  /// |db delta'|) and derives the other key's column from its f_Q: one
  /// right-hand side fewer per point, with the error of a forward difference
  /// (docs/sensitivities.md, "Cost"). Default true.
  bool spring_chain_rule = true;
  /// kStepJacobians: in a segment whose mode pins the pitch or the slider
  /// (f's rows of the pair are 0 outright: rhs_structure.hpp) and where that
  /// pair's S rows are 0 at its start for every key (they then stay 0), the
  /// pair's columns of f_y are not taken: they multiply only those zeros.
  /// The same S but for rounding (the contact solves left out change which
  /// recent factorisation the others refine on). Default true.
  bool skip_pinned_columns = true;
  /// kStepJacobians: in a segment whose mode reads none of the body's
  /// geometry (both wheels rolling on flat surfaces under the ideal drive:
  /// RhsReadsBodyGeometry, rhs_structure.hpp), a key whose runs differ from
  /// the nominal only there (robot.cog_x, robot.cog_y, robot.wheelbase,
  /// slider.rest, slider.height) and whose discrete values are not moved has
  /// f_p's column 0 without a right-hand side: the same column, bit for bit.
  /// Default true.
  bool skip_unread_keys = true;
  /// kStepJacobians: the state coordinates' difference step, relative to
  /// max(1, |y_i|) in SI units (m, rad, m/s, rad/s).
  double state_relative_step = 1e-7;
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
