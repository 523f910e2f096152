#include "problems/climb_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/sim/hybrid_simulator.hpp"
#include "io/unit_system.hpp"

namespace stepsynth::problems {

std::string ObjectiveText(Objective o, double shown, UnitSystem units) {
  switch (o) {
    case Objective::kSliderHeight:
    case Objective::kStepHeight: return ShowLength(shown, units);
    case Objective::kPeakAccel: return fmt::format("{:.3f} m/s^2 ({:.3f} g)", shown, shown / kStandardGravity);
    case Objective::kAccelSquared: return fmt::format("{:.4g} m^2/s^3", shown);
  }
  return fmt::format("{:.6g}", shown);
}

const char* ToString(Objective o) {
  switch (o) {
    case Objective::kSliderHeight: return "slider_height";
    case Objective::kPeakAccel: return "peak_accel";
    case Objective::kAccelSquared: return "accel_squared";
    case Objective::kStepHeight: return "step_height";
  }
  return "?";
}

std::vector<std::string> ClimbStagesReached(const Result& r) {
  // Each stage is an event kind; a pop-up lift counts only after the front is on the top.
  struct Stage {
    EventKind kind;
    Side side;
  };
  const Stage kinds[] = {{EventKind::kLiftoff, Side::kFront},    {EventKind::kOverRiser, Side::kFront},
                         {EventKind::kLandingTop, Side::kFront}, {EventKind::kLiftoff, Side::kRear},
                         {EventKind::kOverRiser, Side::kRear},   {EventKind::kLandingTop, Side::kRear}};
  const char* names[] = {"front lifts", "front over the riser", "front on the top", "rear pops up",
                         "rear over the riser", "rear on the top"};
  std::vector<std::string> reached;
  bool front_on_top = false;
  for (int stage = 0; stage < 6; ++stage) {
    bool found = false;
    for (const Event& e : r.events) {
      if (e.Is(EventKind::kLandingTop, Side::kFront)) front_on_top = true;
      if (e.Is(kinds[stage].kind, kinds[stage].side) && (stage != 3 || front_on_top)) found = true;
    }
    if (!found) break;
    reached.push_back(names[stage]);
  }
  return reached;
}

double RobustProbabilityConstraint(const robust::RobustMargin& m, double required_probability) {
  if (m.samples <= 0) return -required_probability;
  const double n = static_cast<double>(m.samples);
  // Feasible exactly when the count of climbing samples reaches P: the
  // smooth term lies in [-0.49, 0.49] samples (tanh rounds to +-1 in floating
  // point, so not +-0.5), so it orders designs with the
  // same count (by how deep their quantile sample climbs or fails) and never
  // crosses a count. A quantile alone is no test of P: the scores of climbs
  // over the corner approach 0 from above, and a failure's weight in a
  // smoothed quantile is never quite 0.
  const double required = std::ceil(required_probability * n - 1e-9);
  const double smooth = 0.49 * std::tanh(m.quantile_score_m / robust::RobustMarginOptions{}.failure_offset_m);
  return (static_cast<double>(m.climbed) - required + 0.5 + smooth) / n;
}

double ClimbProgressConstraint(const Result& r) {
  if (r.Climbed()) return 0.0;
  return -1.0 + 0.9 * static_cast<double>(ClimbStagesReached(r).size()) / 6.0;
}

ClimbProblem::ClimbProblem(DesignSpace space, Objective objective, Requirements requirements)
    : space_(std::move(space)), objective_(objective), requirements_(requirements) {}

std::vector<optimize::Variable> ClimbProblem::Variables() const {
  std::vector<optimize::Variable> vars;
  for (const DesignParameter& p : space_.free()) {
    optimize::Variable v;
    v.name = p.key;
    v.unit = SiUnit(FindParameter(p.key)->dimension);
    v.lower = p.lower;
    v.upper = p.upper;
    v.initial = p.initial;
    v.scale = p.upper - p.lower;
    vars.push_back(v);
  }
  return vars;
}

std::vector<std::string> ClimbProblem::ConstraintNames() const {
  std::vector<std::string> names{"climbed", "climb_margin", "tip_margin", "nose_margin", "travel_margin"};
  if (requirements_.traction) names.push_back("traction_margin");
  if (robust_samples_) names.push_back("success_probability");
  return names;
}

double ClimbProblem::ObjectiveAt(const std::vector<double>& x) const {
  switch (objective_) {
    case Objective::kSliderHeight: return space_.Apply(x).slider.height_m;
    case Objective::kStepHeight: return -space_.Apply(x).step.height_m;
    case Objective::kPeakAccel:
      return space_.has_phases() ? PhasesPeakAbs(space_.Apply(x).drive_phases) : space_.ProfileAt(x).PeakAbs();
    case Objective::kAccelSquared:
      return space_.has_phases() ? PhasesIntegralOfSquare(space_.Apply(x).drive_phases)
                                 : space_.ProfileAt(x).IntegralOfSquare();
  }
  return 0.0;
}

optimize::Evaluation ClimbProblem::Assess(const std::vector<double>& x, const Result& r) const {
  optimize::Evaluation e;
  e.objective = ObjectiveAt(x);
  if (r.outcome == Outcome::kSolverFailure) {
    e.ok = false;
    e.message = "simulation failed: " + r.message;
    return e;
  }
  // A margin of +inf (no limit was approached) is capped to a finite "well
  // satisfied"; -inf or NaN is a violation, never a satisfied constraint.
  auto bounded = [](double v, double cap, double violation) {
    if (std::isfinite(v)) return v;
    return v == INFINITY ? cap : violation;
  };
  const Margins& m = r.margins;
  e.constraints.push_back(ClimbProgressConstraint(r));
  e.constraints.push_back(bounded((m.climb_margin_m - requirements_.climb_margin_m) / 0.01, 10.0, -10.0));
  e.constraints.push_back(bounded(m.tip_margin_rad, 10.0, -10.0));
  e.constraints.push_back(bounded(m.nose_margin_rad, 10.0, -10.0));
  e.constraints.push_back(bounded(m.travel_margin_m / 0.01, 10.0, -10.0));
  if (requirements_.traction) e.constraints.push_back(bounded(m.traction_margin, -100.0, -100.0));
  // Set by ApplyRobust; until then as violated as a design climbing in no sample.
  if (robust_samples_) e.constraints.push_back(RobustProbabilityConstraint(NoSampleClimbs(), robust_probability_));
  e.message = ToString(r.outcome);
  return e;
}

Scenario ClimbProblem::SearchScenario(const std::vector<double>& x) const {
  Scenario design = space_.Apply(x);
  if (search_integrator_) design.simulation.integrator = *search_integrator_;
  if (search_rail_friction_) design.simulation.rail_friction_model = *search_rail_friction_;
  if (search_rtol_) {
    design.simulation.rtol = *search_rtol_;
    design.simulation.atol = *search_rtol_ / 100.0;
  }
  return design;
}

optimize::Evaluation ClimbProblem::Evaluate(const std::vector<double>& x) const {
  try {
    // Simulate() validates the scenario (throwing ScenarioError, caught
    // below): validation runs once per evaluation, not again here.
    const Scenario design = SearchScenario(x);
    const Result nominal = Simulate(design);
    optimize::Evaluation e = Assess(x, nominal);
    ApplyRobust(design, nominal, &e);
    return e;
  } catch (const std::exception& ex) {
    optimize::Evaluation e;
    e.ok = false;
    e.objective = ObjectiveAt(x);
    e.message = ex.what();
    return e;
  }
}

void ClimbProblem::SetRobustSamples(std::shared_ptr<const robust::RobustSampleSet> samples, double probability,
                                    std::vector<std::pair<long, double>> race, robust::ClimbCounting counting) {
  robust_samples_ = std::move(samples);
  robust_probability_ = probability;
  robust_race_ = std::move(race);
  robust_counting_ = counting;
}

robust::RobustMargin ClimbProblem::NoSampleClimbs() const {
  robust::RobustMargin none;
  none.quantile_score_m = -robust::RobustMarginOptions{}.failure_offset_m;
  none.probability = 0.0;
  none.samples = robust_samples_ ? robust_samples_->size() : 0;
  return none;
}

void ClimbProblem::ApplyRobust(const Scenario& design, const Result& nominal, optimize::Evaluation* e) const {
  if (!robust_samples_ || !e->ok || e->constraints.empty()) return;
  // The samples are not run for a design that fails nominally: it keeps
  // Assess's value, that of a design climbing in no sample, else a near-miss
  // (a tiny nominal violation) would outrank every design that climbs in too
  // few samples.
  if (!nominal.Climbed()) return;
  robust::RobustMarginOptions options;
  options.success_probability = robust_probability_;
  options.threads = 1;  // the optimiser already evaluates designs in parallel
  options.race = robust_race_;
  options.counting = robust_counting_;
  const robust::RobustMargin m = robust::RobustClimbMargin(design, *robust_samples_, options);
  sample_runs_->fetch_add(m.samples);
  const double value = RobustProbabilityConstraint(m, robust_probability_);
  e->constraints.back() = std::isfinite(value) ? value : -10.0;
  e->message += fmt::format(" (P(climbed) {:.3f} on {} samples)", m.probability, m.samples);
}

}  // namespace stepsynth::problems
