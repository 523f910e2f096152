// A second opinion on a rigid `climbed`: before a design question calls its
// answer verified, an independent engine (MuJoCo, mujoco/) runs the same
// scenario and must also say `climbed` (solver.confirm_with_mujoco).
//
// problems/ does not link MuJoCo (docs/architecture.md: mujoco/ depends on the
// core only, problems/ on core, optimize and robust): the engine is a function
// object the caller attaches, which the cli layer builds from
// mujoco::RunCrosscheck (commands/mujoco_opinion.hpp). Tests attach fakes.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/result.hpp"
#include "io/units.hpp"
#include "problems/climb_problem.hpp"

namespace stepsynth::problems {

/// What the other engine made of one scenario.
struct SecondOpinion {
  std::string engine;            ///< e.g. "MuJoCo 2.2.2"
  Outcome outcome = Outcome::kSolverFailure;
  Margins margins = UnknownMargins();  ///< as the engine measured them (stepsynth's definitions); unknown if it did not run
  std::string message;           ///< why, in the engine's words
  double wall_time_s = 0.0;      ///< the engine's run, s
  bool confirmed() const { return outcome == Outcome::kClimbed; }
};

/// Runs the engine on a scenario. It may throw std::exception: AskSecondOpinion
/// turns that into an unconfirmed opinion.
using SecondOpinionEngine = std::function<SecondOpinion(const Scenario&)>;

/// How the design questions confirm an answer beyond the rigid model.
struct ConfirmPolicy {
  /// solver.confirm_with_mujoco: an answer is verified only when the engine
  /// also says climbed. With no engine attached it is then never verified
  /// (reason kNoEngine), never silently taken as confirmed.
  bool required = true;
  SecondOpinionEngine engine;    ///< attached by the caller (the cli: MuJoCo); empty: none
};

/// Why an answer is not verified (kNone: it is). JSON names in ToString.
enum class Unverified {
  kNone,
  kNoPoint,              ///< "no_point": the solver evaluated nothing
  kInfeasible,           ///< "infeasible": no design met every requirement
  kTighterTolerances,    ///< "tighter_tolerances": the re-simulation at tolerances / 100 failed
  kNotConfirmed,         ///< "not_confirmed_by_mujoco": the second opinion is not climbed
  kNoEngine,             ///< "no_mujoco_engine": confirmation required, no engine attached
  kRobustProbability,    ///< "robust_probability": below requirements.success_probability on fresh samples
  kEngineProbability,    ///< "mujoco_probability": MuJoCo's P(climbed) on fresh samples below P - requirements.mujoco_allowance
  kInterrupted,          ///< "interrupted": a stop request cut the verification short
};
const char* ToString(Unverified u);

/// The engine's opinion; an engine that throws gives outcome solver_failure
/// with the exception's message. Requires policy.engine.
SecondOpinion AskSecondOpinion(const ConfirmPolicy& policy, const Scenario& scenario);

/// Verify (problems/questions.hpp: tolerances 100x tighter), then, when
/// policy.required and that passed, the second opinion (*opinion set when
/// asked): true only if it also climbed. *reason says why not
/// (kTighterTolerances, kNotConfirmed, kNoEngine), *why in words.
bool VerifyAndConfirm(const Scenario& scenario, const Requirements& req, const ConfirmPolicy& policy, Result* verification,
                      std::optional<SecondOpinion>* opinion, Unverified* reason, std::string* why);

/// One line: "MuJoCo 2.2.2: climbed, climb margin -0.77 mm (0.85 s) -> confirmed"
/// (the margin in the printed unit system, io/unit_system.hpp).
std::string SecondOpinionLine(const SecondOpinion& opinion, UnitSystem units);

/// {"engine", "outcome", "confirmed", "message", "wall_time", "margins": {...}}
/// (SI, non-finite numbers null); null when there is no opinion.
nlohmann::json SecondOpinionToJson(const std::optional<SecondOpinion>& opinion);

}  // namespace stepsynth::problems
