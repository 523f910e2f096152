// The questions users ask stepsynth, as functions: the shortest slider that
// climbs, the least acceleration profile that climbs, the frontier over step
// heights, and a side-by-side comparison of designs. Each answer is verified
// by re-simulating at tolerances 100x tighter and carries its scenario.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "optimize/kkt_check.hpp"
#include "optimize/solver.hpp"
#include "problems/compare_gap_sweep.hpp"
#include "problems/confirmation.hpp"
#include "problems/problem_spec.hpp"

namespace stepsynth::problems {

/// One start of a multi-start synthesis (problems/multi_start.hpp).
struct StartOutcome {
  unsigned seed = 0;
  std::string status;                   ///< optimize::ToString(Status)
  bool feasible = false;
  bool verified = false;
  double objective = 0.0;               ///< as shown (ShownObjective), SI; NaN without a point
  long evaluations = 0;
  double wall_time_s = 0.0;
  double rigid_probability = NAN;       ///< the robust answer's P on fresh samples, NaN when not measured
  double engine_probability = NAN;      ///< MuJoCo's, NaN when not measured
};

struct Answer {
  ProblemSpec spec;
  optimize::Summary summary;
  Scenario best;               ///< the optimum as a scenario `stepsynth simulate` accepts unchanged
  Result result;               ///< at the scenario's tolerances
  Result verification;         ///< at tolerances 100x tighter
  bool verified = false;       ///< the verification climbs with every requirement met (and MuJoCo confirms it, spec.confirm)
  Unverified unverified = Unverified::kNone;  ///< why not verified (kNone when verified)
  bool rigid_verified = false; ///< the re-simulation at tolerances 100x tighter alone passed (Verify)
  /// MuJoCo's run of the answer (spec.confirm.required), asked once the rigid
  /// verification passed; unset when it was not asked.
  std::optional<SecondOpinion> mujoco;
  std::string verdict;         ///< one sentence: what was found, or which constraint could not be met and by how much
  /// With requirements.success_probability: the answer's probability of
  /// climbing on a fresh sample set (RobustRequirement::verification_samples).
  std::optional<robust::RobustMargin> robust;
  /// With it and a second engine (spec.confirm): that engine's verdicts on the
  /// first RobustRequirement::engine_samples of the same fresh samples.
  std::optional<robust::EngineAgreement> robust_engine;
  SynthesisTrace synthesis;    ///< the synthesis strategy's phases and first feasible design (empty for the backend strategy)
  /// With solver.starts > 1 (the synthesis strategy): every start, this answer among them.
  std::vector<StartOutcome> starts;
  /// The first-order optimality check of the answer (problems/design_gradients.hpp:
  /// the KKT residual from exact gradients, the active bounds and
  /// constraints, the verdict); unset when no point was evaluated.
  std::optional<optimize::KktCheck> optimality;
  /// In a sweep: what the frontier's repair did with this point (problems/frontier.hpp), else empty.
  std::string frontier_note;

  std::string Report() const;
};

/// Solves the problem (spec.solver says how) and verifies the answer.
Answer SolveProblem(const ProblemSpec& spec);

/// Re-simulates at rtol and atol / 100: climbed, and every requirement met?
bool Verify(const Scenario& scenario, const Requirements& req, Result* verification, std::string* why);
/// (VerifyAndConfirm, the rigid verification and MuJoCo's: problems/confirmation.hpp.)

/// `--sweep step.height=FROM:TO:STEP`: one answer per step height, each
/// seeded with the answers below it, then made monotone (RepairFrontier,
/// problems/frontier.hpp: a lower step that needs more than a taller one is
/// searched again from the taller one's design).
struct SweepSpec {
  std::string key = "step.height";
  double from = 0.0, to = 0.0, step = 0.0;  ///< SI
};
SweepSpec ParseSweep(const std::string& text);
std::vector<Answer> Sweep(const ProblemSpec& spec, const SweepSpec& sweep);

nlohmann::json AnswerToJson(const Answer& answer);
/// `success_probability` of the answer JSON: {"required", "mujoco_allowance",
/// "uncertainty", "rigid": {p, low, high, samples, climbed} | null, "mujoco": ... | null}.
nlohmann::json SuccessProbabilityJson(const Answer& answer);
/// A free variable within this share of its range from a bound is flagged in the answer.
inline constexpr double kNearBoundShare = 0.02;
/// "lower" or "upper" when `value` is within kNearBoundShare of that bound of p, else null.
const char* NearBound(double value, const DesignParameter& p);
nlohmann::json SweepToJson(const std::vector<Answer>& answers, const SweepSpec& sweep);
std::string SweepTable(const std::vector<Answer>& answers);

/// The thesis's hand-tuning starting point (end of Section 2.9) applied to a
/// base robot: rest position at the front axle, slider mass 25% of the base,
/// stiffness so that the peak deflection under the available acceleration
/// (2 m a / k for a step input) reaches the rear axle, slider as high above
/// the axles as the base COG is ahead of the rear axle. Profile and step kept.
Scenario HandTuned(const Scenario& base, double accel_limit_mps2);

/// `stepsynth compare DESIGNS.toml`: several designs on the same step.
struct ComparedDesign {
  std::string name;
  std::string source;          ///< file, or "hand-tuned from FILE"
  Scenario scenario;
  Result result;
  int simulations = 0;         ///< spent finding the design (thesis_procedure / synthesis entries; 0 for a given one)
  /// P(climbed) under scatter ([common] robustness_samples; problems/compare_robustness.hpp), else unset.
  std::optional<robust::RobustMargin> robust;
  /// MuJoCo's P(climbed) on the first [common] mujoco_samples of the same samples (with an engine), else unset.
  std::optional<robust::EngineAgreement> robust_engine;
  /// Outcome at every start gap of [common] gap_sweep (problems/compare_gap_sweep.hpp), else unset.
  std::optional<GapSweep> gap_sweep;
  /// MuJoCo's opinion of a design whose rigid outcome is climbed (when an engine was given), else unset.
  std::optional<SecondOpinion> mujoco;
  /// A design found by a method (thesis_procedure, synthesis): it met the problem's requirements, verified
  /// (and confirmed by MuJoCo when the problem requires it); unset for a given design.
  std::optional<bool> method_verified;
};
/// `engine` (MuJoCo from the cli; empty: none): asked about every design whose
/// rigid outcome is climbed, and attached to the method designs' problems
/// (their solver.confirm_with_mujoco decides whether `met` needs it).
/// `progress` (empty: silent) gets a line as each design's search, run,
/// probability and gap sweep starts and ends, with the time since the start.
std::vector<ComparedDesign> LoadAndCompare(const std::string& designs_path, const SecondOpinionEngine& engine = {},
                                           const std::function<void(const std::string&)>& progress = {});
/// The comparison as printed: slider height and mass in the unit system
/// (io/unit_system.hpp), the margins in its length unit and deg.
std::string CompareTable(const std::vector<ComparedDesign>& designs, UnitSystem units);
nlohmann::json CompareToJson(const std::vector<ComparedDesign>& designs);
/// A design's probability of climbing as JSON (null when not measured).
nlohmann::json RobustToJson(const std::optional<robust::RobustMargin>& m);

}  // namespace stepsynth::problems
