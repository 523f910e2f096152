// The design problem users ask, as an optimize::Problem: move the free design
// parameters, simulate, and turn the result into an objective and the
// constraints of MODEL.md's margins. Knows no solver.
#pragma once

#include <string>
#include <vector>

#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "core/sim/result.hpp"
#include "io/units.hpp"
#include "optimize/problem.hpp"
#include "problems/design_space.hpp"
#include "robust/robust_margin.hpp"

namespace stepsynth::problems {

enum class Objective {
  kSliderHeight,    ///< b_y, m: "the shortest (lowest) slider that climbs"
  kPeakAccel,       ///< max |a| of the profile, m/s^2: "the minimum acceleration profile"
  kAccelSquared,    ///< integral of a^2 dt, m^2/s^3
  kStepHeight,      ///< H, m, maximised: "the tallest step it climbs" (minimised as -H)
};
const char* ToString(Objective o);
/// True for an objective the question maximises (the optimisers minimise
/// its negative: Summary::objective and the history hold -H).
inline bool Maximised(Objective o) { return o == Objective::kStepHeight; }
/// The objective as the user reads it (H for the tallest step) from the
/// minimised value.
inline double ShownObjective(Objective o, double minimised) { return Maximised(o) ? -minimised : minimised; }
/// A shown objective as printed, with its unit: a height in the unit system's
/// length ("298.50 mm", "11.752 in"), a peak acceleration in m/s^2 and g, the
/// integral of a^2 in m^2/s^3.
std::string ObjectiveText(Objective o, double shown, UnitSystem units);

/// What "climbs the step" must mean at the answer.
struct Requirements {
  double climb_margin_m = 0.002;   ///< climb_margin >= this (default 2 mm)
  double accel_limit_mps2 = 0.5 * kStandardGravity;  ///< bound on the accelerating levels
  double brake_limit_mps2 = 0.5 * kStandardGravity;  ///< bound on the braking level
  double rail_length_m = 0.0;      ///< the slider's rail (stops at rest -/+ half); 0: the base scenario's
  bool traction = true;            ///< require traction_margin >= 0 (tire friction of the base robot)
};

/// Stages of a climb reached in a run (see ClimbProblem), in order, and their names;
/// the `climbed` constraint value of that run.
std::vector<std::string> ClimbStagesReached(const Result& result);
double ClimbProgressConstraint(const Result& result);
/// The success_probability constraint of a robust requirement (success
/// probability P) on a set of n samples of which k climbed:
/// (k - ceil(P n) + 1/2 + 0.49 tanh(q / c)) / n, with q the set's (1 - P)
/// Harrell-Davis quantile of the sample scores (robust::SampleScore, > 0
/// exactly for a sample that climbed) and c the score's failure offset.
/// Feasible (>= 0) exactly when k >= ceil(P n); one more climbing sample
/// always raises it by 1 / n, and among designs with the same k the quantile
/// sample's score decides, so the search has a slope on both sides.
double RobustProbabilityConstraint(const robust::RobustMargin& m, double required_probability);

/// Constraint names, in order. Each value is normalised to O(1) and feasible when >= 0:
///   climbed        0 if the run's outcome is `climbed`; otherwise -1 + 0.9 *
///                  (stages of the climb reached) / 6, the stages being: front
///                  lifts, front over the riser line, front on the top, rear lifts
///                  in a pop-up, rear over the riser line, rear on the top. A
///                  staircase, so that searches see progress; the margins below
///                  carry the gradient near a climb.
///   climb_margin   (climb_margin - required) / 1 cm
///   tip_margin     rad
///   nose_margin    rad
///   travel_margin  m / 1 cm
///   traction_margin (dimensionless; omitted if Requirements::traction is false)
///   success_probability (only with a robust requirement: RobustProbabilityConstraint)
class ClimbProblem final : public optimize::Problem {
 public:
  ClimbProblem(DesignSpace space, Objective objective, Requirements requirements);

  std::vector<optimize::Variable> Variables() const override;
  std::vector<std::string> ConstraintNames() const override;
  optimize::Evaluation Evaluate(const std::vector<double>& x) const override;

  /// The same evaluation from a finished simulation (used for reports).
  optimize::Evaluation Assess(const std::vector<double>& x, const Result& result) const;
  double ObjectiveAt(const std::vector<double>& x) const;

  const DesignSpace& space() const { return space_; }
  /// The integrator of every search evaluation: the design's own
  /// (simulation.integrator) when unset. Verify() always re-simulates with
  /// CVODE, the reference, so a faster search integrator only changes the
  /// cost of the search, never the verdict on an answer.
  void SetSearchIntegrator(std::optional<IntegratorKind> kind) { search_integrator_ = kind; }
  /// The rail friction law of every search evaluation (the design's own when
  /// unset); Verify() keeps the design's own law.
  void SetSearchRailFriction(std::optional<RailFriction> law) { search_rail_friction_ = law; }
  /// The relative tolerance of every search evaluation (absolute: rtol / 100),
  /// the design's own when unset; Verify() re-simulates at the design's / 100.
  void SetSearchTolerance(std::optional<double> rtol) { search_rtol_ = rtol; }
  /// The scenario a search evaluation simulates: space().Apply(x), with the
  /// search integrator.
  Scenario SearchScenario(const std::vector<double>& x) const;
  Objective objective() const { return objective_; }
  const Requirements& requirements() const { return requirements_; }

  /// Robust requirement (problems/robust_requirement.hpp): with a sample set,
  /// a last constraint, success_probability, is the set's
  /// RobustProbabilityConstraint for a design whose nominal run climbs (the
  /// other constraints stay the nominal run's). A design that does not climb
  /// nominally is not run on the samples (its N extra runs would be wasted);
  /// it scores as a design climbing in none of them. Call before the
  /// optimiser asks for ConstraintNames().
  /// `race`: robust::RobustMarginOptions::race (empty: every sample of the
  /// set runs for every nominal climber).
  void SetRobustSamples(std::shared_ptr<const robust::RobustSampleSet> samples, double probability,
                        std::vector<std::pair<long, double>> race = {},
                        robust::ClimbCounting counting = {});
  bool robust() const { return robust_samples_ != nullptr; }
  /// Sampled runs made by ApplyRobust so far (all threads).
  long SampleRuns() const { return sample_runs_->load(); }
  /// Applies the robust requirement to `e`, the nominal assessment of `design`.
  void ApplyRobust(const Scenario& design, const Result& nominal, optimize::Evaluation* e) const;

 private:
  robust::RobustMargin NoSampleClimbs() const;

  DesignSpace space_;
  Objective objective_;
  Requirements requirements_;
  std::shared_ptr<const robust::RobustSampleSet> robust_samples_;
  double robust_probability_ = 0.0;
  std::vector<std::pair<long, double>> robust_race_;
  robust::ClimbCounting robust_counting_;
  std::shared_ptr<std::atomic<long>> sample_runs_ = std::make_shared<std::atomic<long>>(0);
  std::optional<IntegratorKind> search_integrator_;
  std::optional<RailFriction> search_rail_friction_;
  std::optional<double> search_rtol_;
};

}  // namespace stepsynth::problems
