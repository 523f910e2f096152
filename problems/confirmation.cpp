#include "problems/confirmation.hpp"

#include <cmath>
#include <exception>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/result_io.hpp"
#include "io/json_number.hpp"
#include "io/unit_system.hpp"
#include "problems/questions.hpp"

namespace stepsynth::problems {

const char* ToString(Unverified u) {
  switch (u) {
    case Unverified::kNone: return "none";
    case Unverified::kNoPoint: return "no_point";
    case Unverified::kInfeasible: return "infeasible";
    case Unverified::kTighterTolerances: return "tighter_tolerances";
    case Unverified::kNotConfirmed: return "not_confirmed_by_mujoco";
    case Unverified::kNoEngine: return "no_mujoco_engine";
    case Unverified::kRobustProbability: return "robust_probability";
    case Unverified::kEngineProbability: return "mujoco_probability";
    case Unverified::kInterrupted: return "interrupted";
  }
  return "unknown";
}

SecondOpinion AskSecondOpinion(const ConfirmPolicy& policy, const Scenario& scenario) {
  if (!policy.engine) throw std::logic_error("AskSecondOpinion: no engine attached");
  try {
    return policy.engine(scenario);
  } catch (const std::exception& e) {
    // An engine that cannot run the design has not confirmed it.
    SecondOpinion o;
    o.engine = "MuJoCo";
    o.outcome = Outcome::kSolverFailure;
    o.message = std::string("the engine could not run the design: ") + e.what();
    return o;
  }
}

bool VerifyAndConfirm(const Scenario& scenario, const Requirements& req, const ConfirmPolicy& policy, Result* verification,
                      std::optional<SecondOpinion>* opinion, Unverified* reason, std::string* why) {
  opinion->reset();
  if (!Verify(scenario, req, verification, why)) {
    *reason = Unverified::kTighterTolerances;
    return false;
  }
  *reason = Unverified::kNone;
  if (!policy.required) return true;
  if (!policy.engine) {
    *reason = Unverified::kNoEngine;
    *why = "solver.confirm_with_mujoco = true but no MuJoCo engine was attached (a library call without one)";
    return false;
  }
  *opinion = AskSecondOpinion(policy, scenario);
  if ((*opinion)->confirmed()) return true;
  *reason = Unverified::kNotConfirmed;
  *why = fmt::format("MuJoCo's run of it ends {} ({})", ToString((*opinion)->outcome), (*opinion)->message);
  return false;
}

std::string SecondOpinionLine(const SecondOpinion& o, UnitSystem units) {
  const std::string margin =
      std::isfinite(o.margins.climb_margin_m) ? ", climb margin " + ShowLength(o.margins.climb_margin_m, units, true) : "";
  return fmt::format("{}: {}{} ({:.2f} s) -> {}", o.engine, ToString(o.outcome), margin, o.wall_time_s,
                     o.confirmed() ? "confirmed" : "NOT confirmed");
}

nlohmann::json SecondOpinionToJson(const std::optional<SecondOpinion>& opinion) {
  if (!opinion) return nullptr;
  return {{"engine", opinion->engine},
          {"outcome", ToString(opinion->outcome)},
          {"confirmed", opinion->confirmed()},
          {"message", opinion->message},
          {"wall_time", FiniteOrNull(opinion->wall_time_s)},
          {"margins", MarginsToJson(opinion->margins)}};
}

}  // namespace stepsynth::problems
