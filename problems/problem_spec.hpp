// Problem files (PROBLEM.toml) for `stepsynth optimise`: a base scenario, the
// free and fixed design parameters, the requirements, and solver options.
// README.md ("Problem files") documents every key.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "optimize/solver.hpp"
#include "problems/climb_problem.hpp"
#include "problems/confirmation.hpp"
#include "problems/design_space.hpp"
#include "problems/robust_requirement.hpp"
#include "problems/robust_synthesis_options.hpp"
#include "problems/synthesis.hpp"

namespace stepsynth::problems {

/// The design questions: the lowest slider, the least acceleration, or the
/// tallest step (step.height free and maximised) that the robot climbs.
enum class Question { kShortestSlider, kMinAccel, kTallestStep };
const char* ToString(Question q);

/// solver.strategy: "synthesis" (problems/synthesis.hpp, the default) or
/// "backend" (optimize::Solve with solver.backend / solver.algorithm, kept for comparison).
enum class Strategy { kSynthesis, kBackend };
const char* ToString(Strategy s);

struct ProblemSpec {
  std::string name;
  Question question = Question::kShortestSlider;
  std::string base_path;                 ///< the base scenario file, as given
  Scenario base;
  std::vector<DesignParameter> parameters;
  Requirements requirements;
  RobustRequirement robust;              ///< requirements.success_probability and the [uncertainty] table
  Objective objective = Objective::kSliderHeight;
  optimize::Options solver;
  Strategy strategy = Strategy::kSynthesis;
  SynthesisOptions synthesis;
  /// The robust synthesis's stage budgets (counts) and tuning, used when
  /// robust.enabled() with the synthesis strategy.
  RobustSynthesisOptions robust_synthesis;
  /// solver.search_integrator: "tsit5" (the default: with the exact Coulomb
  /// rail friction about ten times cheaper per run than CVODE at the same
  /// accuracy, docs/performance.md), "dopri5", "cvode", or "scenario" (unset:
  /// the base scenario's simulation.integrator). The answer is verified with
  /// CVODE at tolerances 100x tighter whatever this says.
  std::optional<IntegratorKind> search_integrator = IntegratorKind::kTsit5;
  /// solver.search_rail_friction: "coulomb" (the default, the exact law),
  /// "smooth", or "scenario" (unset: the base scenario's
  /// simulation.rail_friction_model). The verification keeps the design's own.
  std::optional<RailFriction> search_rail_friction = RailFriction::kCoulomb;
  /// solver.search_rtol: the relative tolerance of the robust synthesis's
  /// search runs (absolute: / 100); 0 in the file: the design's own. TSIT5 with
  /// the exact friction at 1e-6 gives the same P(climbed) as at 1e-8 within a
  /// sample in 600 at 1.75x the speed (docs/robustness.md); the verification
  /// runs at the design's tolerances.
  std::optional<double> search_rtol = 1e-6;
  std::vector<std::vector<double>> seeds;  ///< synthesis: extra start points (SI, the free variables), e.g. a continuation's last answer
  /// solver.confirm_with_mujoco (default true): the answer is verified only when
  /// MuJoCo also says climbed. The engine is attached by the caller (the cli:
  /// commands/mujoco_opinion.hpp); problems/ does not link MuJoCo.
  ConfirmPolicy confirm;
  /// The system the answer's text is printed in (io/unit_system.hpp): that of
  /// the problem file and its base scenario, or the caller's (`--units`).
  UnitSystem units = UnitSystem::kSi;

  DesignSpace Space() const { return DesignSpace(base, parameters, RailRule{requirements.rail_length_m}); }
};

/// Reads a problem file; the base scenario path is relative to it. Throws
/// std::invalid_argument naming the key and the allowed range for bad
/// content, std::runtime_error if a file cannot be read.
ProblemSpec LoadProblemToml(const std::filesystem::path& path, Question question);

}  // namespace stepsynth::problems
