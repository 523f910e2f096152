// First-order reliability of a design's climb (issue 24): FORM (robust/form.hpp)
// on the scenario's uncertainty set (robust/uncertainty.hpp), with the limit
// state's gradient from the exact trajectory sensitivities
// (core/sensitivity/trajectory_sensitivity.hpp), not from differences of runs.
//
// The failure event is exactly a run that the counting rule `counting` does
// not count (ClimbCounting::Counts: not climbed, or a bounded margin below
// its bound), so a Monte Carlo run scored by the same rule (MonteCarloFailure
// below) estimates the same probability. The limit state is
//     g(u) = min over the rule's bounds of (margin(x(u)) - bound)
// (climb_margin - min_climb_margin, front_clearance - min_front_clearance),
// in m. Why a margin and not the sample score (robust/evaluation.hpp): a run
// that does not climb scores -c whatever it did, so the score jumps at the
// border of climbing; the margins are continuous through the border where a
// wheel's touch of the corner decides it (measured on examples/climbing.toml:
// climb_margin crosses 0 at the gap where the climb becomes flipped_forward,
// -0.41 mm at 1 mm below it, +0.06 mm 1 mm above). The default rule is the
// clear climb, climb_margin >= 0 (both wheels clear the corner), because the
// design questions' rule (front_clearance >= -2 mm alone) has no margin that
// sees the rear wheel, whose touch is what fails the climbing examples.
//
// Where a run fails without its bounded margins seeing it (a flip whose
// wheels cleared the corner, a timeout), g is replaced by
// -kUnmeasuredViolation: the surface is discontinuous there, and the
// analysis says so at each such point (ClimbPoint::g_replaced) rather than
// hiding it. The gradient is that of the nominal event sequence of each
// point; the design point is checked from both sides along alpha
// (ClimbReliability::safe_side, failure_side) for a change of the sequence
// and a jump of g beyond its linearisation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/scenario/scenario.hpp"
#include "io/unit_system.hpp"
#include "robust/climb_counting.hpp"
#include "robust/form.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// The clear climb: climb_margin >= 0, both wheels clear the corner (the
/// reliability analysis's default failure rule).
ClimbCounting ClearClimbCounting();

struct ClimbReliabilityOptions {
  FormOptions form;                  ///< the iteration's tolerances (robust/form.hpp)
  /// Failure = a run this rule does not count; at least one bound finite
  /// (each bound is a term of g).
  ClimbCounting counting = ClearClimbCounting();
  SensitivityOptions sensitivity;    ///< the gradients' difference steps (core/sensitivity/)
  /// The design point's two-sided check: points u* -+ check_step alpha, in
  /// units of u (standard deviations), > 0.
  double check_step = 0.01;
  /// g is called continuous at u* when the two sides' values differ by at
  /// most this many times the linearisation's 2 check_step |grad g| (plus 1 um).
  double jump_factor = 10.0;
  /// Also search for a second failure mode behind the first design point:
  /// iHL-RF from u = -alpha (one standard deviation on the other side of the
  /// origin; -alpha/2, ... -alpha/8 when the run there has no gradient), when
  /// the origin is safe. A climb that fails on both sides of a
  /// band (a gap too short and too long, a level too low and too high) has
  /// two design points; the first alone misses half the failures.
  bool second_mode = true;

  bool IsValid(std::string* error) const;
};

/// What the run at one point of the standard space did.
struct ClimbPoint {
  std::vector<double> u;
  bool valid = true;                 ///< false: the scenario's checks rejected the point (message)
  std::string message;
  std::string outcome;               ///< ToString(Outcome)
  bool counted = false;              ///< counting.Counts(climbed, margins)
  double g = 0.0;                    ///< m
  std::string term;                  ///< the margin that sets g ("climb_margin", "front_clearance")
  bool g_replaced = false;           ///< not counted with every bounded margin at or above its bound: g = -kUnmeasuredViolation
  std::vector<std::string> event_sequence;  ///< the run's events by name, in order
  std::vector<std::string> warnings;        ///< the sensitivity replay's (a reset that changes branch within its step, ...)
};

/// One input of the uncertainty set at the design point.
struct ReliabilityInput {
  std::string name;                  ///< the sample space's parameter name ("step.gap", "profile.knot_time[2]")
  std::string unit;                  ///< SI unit of the values
  bool held = false;                 ///< a discrete input (the impact law): held at its nominal value, not in u
  double nominal = 0.0;              ///< the scenario's value, SI (impact law: its index)
  double median = 0.0;               ///< the value at u = 0, SI
  double design_value = 0.0;         ///< the value at the design point u*, SI
  double u = 0.0;                    ///< its coordinate of u*
  double alpha = 0.0;                ///< its component of alpha = -grad g / |grad g| (> 0: raising it leads to failure)
  double importance = 0.0;           ///< alpha^2 (the importance factors sum to 1)
  double dg_dx = 0.0;                ///< dg / d value at u*, m per SI unit
};

struct ClimbReliability {
  FormSummary form;
  ClimbCounting counting;
  std::vector<ReliabilityInput> inputs;     ///< every parameter of the space, in its order
  std::vector<ClimbPoint> points;           ///< every limit-state evaluation, in order (points[0]: u = 0)
  std::size_t design_index = 0;             ///< points[design_index] is u*
  std::optional<ClimbPoint> safe_side, failure_side;  ///< u* -+ check_step alpha (none when FORM stopped without a direction)
  /// Accepted iterates whose event sequence differs from the previous one's.
  int sequence_changes = 0;
  /// The sequence differs between u* and either side of it: the gradient at
  /// u* is of one side's sequence only.
  bool design_point_on_sequence_border = false;
  bool continuous_at_design_point = false;  ///< the check's jump within jump_factor of the linearisation
  double jump_m = 0.0;                      ///< g(safe side) - g(failure side), m
  double predicted_jump_m = 0.0;            ///< 2 check_step |grad g|, m
  double check_step = 0.0;                  ///< the options' check_step, in u
  long simulations = 0;                     ///< runs: one per limit-state evaluation and check point
  long rhs_evaluations = 0;                 ///< right-hand-side calls of the sensitivity replays
  double wall_time_s = 0.0;
  std::vector<std::string> notes;           ///< the discontinuities and sequence changes met, in words

  /// The second search (options.second_mode), when it ran.
  std::optional<FormSummary> second_mode;
  std::size_t second_design_index = 0;      ///< points[second_design_index] is its design point
  double mode_correlation = 0.0;            ///< alpha1 . alpha2: -1 for two parallel planes on both sides
  /// It converged to another point than the first (alpha1 . alpha2 < 0.99).
  bool second_mode_distinct = false;
  /// The series system of the converged, distinct modes to first order:
  /// P1 + P2 (an upper bound, exact for opposite parallel planes, where the
  /// joint failure probability is 0); the first mode's P_f when only it counts.
  double series_failure_probability = 0.0;
};

/// FORM on `nominal`'s uncertainty `space`. Throws std::invalid_argument for
/// invalid options (the message names the option), a thesis-model scenario
/// or a space without a continuous input.
ClimbReliability AnalyseClimbReliability(const Scenario& nominal, const SampleSpace& space,
                                         const ClimbReliabilityOptions& options = {});

/// {"kind": "reliability", "beta", "failure_probability", "termination", "message",
///  "counting": ClimbCountingToJson, "iterations", "evaluations", "simulations",
///  "rhs_evaluations", "wall_time_s", "inputs": [{name, unit, held, nominal, median,
///  design_value, u, alpha, importance, dg_dx}] (by decreasing importance),
///  "start", "design_point", "safe_side", "failure_side": {outcome, counted, g, term,
///  g_replaced, event_sequence, warnings}, "sequence_changes",
///  "design_point_on_sequence_border", "continuous_at_design_point", "jump", "predicted_jump",
///  "iterates": [{u, g, step}], "notes", "second_mode": {termination, beta,
///  failure_probability, distinct, correlation, design_point, iterations} or null,
///  "series_failure_probability", "monte_carlo" (added by commands/reliability_run)}.
nlohmann::json ClimbReliabilityToJson(const ClimbReliability& r);

/// Monte Carlo of the same failure event: samples [0, samples) of `space`
/// (the draws of `stepsynth robustness` with this seed), scored by `counting`.
struct MonteCarloFailure {
  long samples = 0;
  long failures = 0;                 ///< samples the rule does not count (invalid samples included)
  double probability = 0.0;
  std::pair<double, double> wilson95{0.0, 1.0};
  double wall_time_s = 0.0;
  std::uint64_t seed = 1;
  int threads = 1;
};
MonteCarloFailure EstimateFailureByMonteCarlo(const Scenario& nominal, const SampleSpace& space,
                                              const ClimbCounting& counting, long samples, std::uint64_t seed,
                                              int threads);
nlohmann::json MonteCarloFailureToJson(const MonteCarloFailure& mc);

/// The terminal text: beta, P_f, the design point in physical units (lengths
/// and masses in `units`), the inputs by importance, the checks, the cost.
std::string ClimbReliabilityText(const ClimbReliability& r, UnitSystem units,
                                 const std::optional<MonteCarloFailure>& mc = std::nullopt);

}  // namespace stepsynth::robust
