#include "problems/questions.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/scenario/scenario_json.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "io/toml_reader.hpp"
#include "io/unit_system.hpp"
#include "io/units.hpp"
#include "problems/compare_robustness.hpp"
#include "problems/design_gradients.hpp"
#include "problems/frontier.hpp"
#include "problems/method_designs.hpp"
#include "problems/phase_parameters.hpp"
#include "optimize/stop.hpp"
#include "problems/progress.hpp"
#include "problems/robust_synthesis.hpp"
#include "problems/sweep_pass.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::problems {

bool Verify(const Scenario& scenario, const Requirements& req, Result* verification, std::string* why) {
  Scenario tight = scenario;
  tight.simulation.integrator = IntegratorKind::kCvode;  // the reference, whatever the search used
  tight.simulation.rtol /= 100.0;
  tight.simulation.atol /= 100.0;
  *verification = Simulate(tight);
  const Result& r = *verification;
  const Margins& m = r.margins;
  std::vector<std::string> failed;
  if (!r.Climbed()) failed.push_back(fmt::format("outcome {}", ToString(r.outcome)));
  if (!(m.climb_margin_m >= req.climb_margin_m - 1e-9))
    failed.push_back(fmt::format("climb_margin {:.3f} mm < {:.3f} mm", m.climb_margin_m * 1e3, req.climb_margin_m * 1e3));
  if (!(m.tip_margin_rad >= 0)) failed.push_back("tip_margin < 0");
  if (!(m.nose_margin_rad >= 0)) failed.push_back("nose_margin < 0");
  if (!(m.travel_margin_m >= 0)) failed.push_back("travel_margin < 0");
  if (req.traction && !(m.traction_margin >= 0)) failed.push_back(fmt::format("traction_margin {:.3f} < 0", m.traction_margin));
  std::string text;
  for (const auto& f : failed) text += (text.empty() ? "" : ", ") + f;
  *why = text;
  return failed.empty();
}

namespace {

/// The verdict's clause on MuJoCo for a verified answer.
std::string ConfirmationClause(const Answer& a) {
  if (!a.mujoco) return "; not run in MuJoCo (solver.confirm_with_mujoco = false)";
  // MuJoCo confirms the outcome; whether its margin also meets the
  // requirement is said, since soft contacts read a corner touch as a few
  // tenths of a millimetre of penetration (docs/physics-crosscheck.md).
  const double m = a.mujoco->margins.climb_margin_m, required = a.spec.requirements.climb_margin_m;
  const UnitSystem u = a.spec.units;
  const std::string held = !std::isfinite(m) ? ""
                           : fmt::format(", climb margin {}, {} the {} required", ShowLength(m, u, true),
                                         m >= required - 1e-9 ? "meets" : "below", ShowLength(required, u));
  return fmt::format(" and confirmed by MuJoCo (climbed{})", held);
}

/// "; climbs in 1882 of 2000 fresh samples (94.10 %, 95 % interval 93.0 to 95.1 %)": the
/// count and two decimals, so that 0.9495 does not read as the required 95.0 %.
std::string RobustClause(const robust::RobustMargin& m) {
  return fmt::format("; climbs in {} of {} fresh samples ({:.2f} %, 95 % interval {:.1f} to {:.1f} %)", m.climbed,
                     m.samples, 100 * m.probability, 100 * m.wilson95.first, 100 * m.wilson95.second);
}

/// "; MuJoCo 2.2.2 climbs in 190 of the first 200 of them (95.0 %, 95 % interval 91.0 to 97.3 %; both engines 93.5 %)".
std::string EngineClause(const robust::EngineAgreement& e) {
  const auto w = e.engine_wilson95();
  return fmt::format("; {} climbs in {} of the first {} of them ({:.1f} %, 95 % interval {:.1f} to {:.1f} %; both engines {:.1f} %)",
                     e.engine, e.engine_climbed(), e.samples, 100 * e.engine_probability(), 100 * w.first, 100 * w.second,
                     100 * e.both_probability());
}

/// How many of the synthesis's candidates were tried, for an answer MuJoCo did not confirm.
std::string CandidatesClause(const Answer& a) {
  if (a.spec.strategy != Strategy::kSynthesis) return "";
  return fmt::format("; {} feasible candidate(s) re-simulated, {} asked MuJoCo, none confirmed", a.synthesis.verifications,
                     a.synthesis.confirmations);
}


/// One sentence: what was found, or what could not be met and by how much.
std::string Verdict(const Answer& a, const std::string& why) {
  const ProblemSpec& spec = a.spec;
  const double shown = ShownObjective(spec.objective, a.summary.objective);
  const std::string objective =
      spec.objective == Objective::kSliderHeight  ? "slider height " + ShowLength(shown, spec.units)
      : spec.objective == Objective::kStepHeight ? fmt::format("step height {} ({:.3f} wheel radii)", ShowLength(shown, spec.units),
                                                               shown / spec.base.robot.wheel_radius_m)
                                                 : fmt::format("{} {}", ToString(spec.objective), ObjectiveText(spec.objective, shown, spec.units));
  const std::string probabilities =
      (a.robust ? RobustClause(*a.robust) : std::string()) + (a.robust_engine ? EngineClause(*a.robust_engine) : std::string());
  if (!a.summary.feasible) {
    double worst = 0.0;
    for (size_t i = 0; i < a.summary.constraints.size(); ++i)
      if (a.summary.constraint_names[i] == a.summary.worst_constraint_name) worst = a.summary.constraints[i];
    std::string stages;
    for (const std::string& st : ClimbStageNames(a.result, a.best)) stages += (stages.empty() ? "" : ", ") + st;
    return fmt::format(
               "no design within the bounds met every requirement: at the best point found ({}) the constraint {} is "
               "violated by {:.4g} (normalised; see the constraint list); that run ended {} having reached: {}",
               objective, a.summary.worst_constraint_name, -worst, ToString(a.result.outcome),
               stages.empty() ? "no stage of the climb" : stages) +
           probabilities;
  }
  if (a.verified)
    return fmt::format("found: {}, climbs with every requirement met, verified at tolerances 100x tighter{}", objective,
                       ConfirmationClause(a)) +
           probabilities;
  if (a.unverified == Unverified::kNotConfirmed || a.unverified == Unverified::kNoEngine)
    return fmt::format("the optimum ({}) verifies at tolerances 100x tighter but is NOT confirmed by MuJoCo ({}): {}{}",
                       objective, ToString(a.unverified), why, CandidatesClause(a));
  if (a.unverified == Unverified::kTighterTolerances)
    return fmt::format("the optimum ({}) does not survive tolerances 100x tighter ({}): {}", objective,
                       ToString(a.unverified), why);
  return fmt::format("the optimum ({}) is not verified ({}): {}", objective, ToString(a.unverified), why) + probabilities;
}

}  // namespace

namespace {

/// The answer's scenario and its nominal run at the scenario's tolerances.
void SetBest(const ProblemSpec& spec, Answer& a) {
  a.best = a.spec.Space().Apply(a.summary.x);
  a.best.name = spec.name + " (optimised)";
  a.result = Simulate(a.best);
}

/// The nominal strategies: the synthesis or the back-end, then Verify and
/// MuJoCo's opinion of the nominal run; with a robust requirement (the
/// back-end strategy), the fresh samples afterwards, judged as the robust
/// synthesis judges its candidates (CheckRobustDesign).
void SolveNominally(const ProblemSpec& spec, Answer& a, std::string& why) {
  ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  problem.SetSearchIntegrator(spec.search_integrator);
  problem.SetSearchRailFriction(spec.search_rail_friction);
  problem.SetRobustSamples(MakeSearchSamples(spec.robust, problem.space()), spec.robust.success_probability, spec.robust.race,
                           spec.robust.counting);
  a.summary = spec.strategy == Strategy::kSynthesis ? Synthesise(problem, spec.solver, spec.synthesis, spec.seeds, &a.synthesis)
                                                    : optimize::Solve(spec.solver, problem);
  if (a.summary.x.empty() || a.summary.evaluations == 0) return;
  SetBest(spec, a);
  a.verified = VerifyAndConfirm(a.best, spec.requirements, spec.confirm, &a.verification, &a.mujoco, &a.unverified, &why);
  a.rigid_verified = a.unverified != Unverified::kTighterTolerances;
  if (spec.strategy == Strategy::kSynthesis && spec.confirm.required)
    a.summary.message += a.synthesis.confirmed > 0 ? fmt::format("; {} candidate(s) asked MuJoCo ({} confirmed)",
                                                                 a.synthesis.confirmations, a.synthesis.confirmed)
                                                   : fmt::format("; none of the {} candidate(s) asked was confirmed by MuJoCo",
                                                                 a.synthesis.confirmations);
  // The fresh samples are worth running on any answer that climbs: an
  // infeasible one then says how far its probability is from the requirement.
  if (spec.robust.enabled() && a.result.Climbed()) {
    a.robust = VerifyRobust(spec.robust, a.best);
    if (const std::string shortfall = RigidShortfall(spec.robust, *a.robust); !shortfall.empty()) {
      why = shortfall;
      if (a.verified) a.unverified = Unverified::kRobustProbability;
      a.verified = false;
    }
    if (spec.confirm.required && spec.confirm.engine && spec.robust.engine_samples > 0) {
      const SecondOpinionEngine& engine = spec.confirm.engine;
      a.robust_engine = CheckRobustWithEngine(spec.robust, a.best, a.mujoco ? a.mujoco->engine : "the second engine",
                                              [&engine](const Scenario& s) { return engine(s).outcome; });
      if (const std::string shortfall = EngineShortfall(spec.robust, *a.robust_engine); a.verified && !shortfall.empty()) {
        why = shortfall;
        a.unverified = Unverified::kEngineProbability;
        a.verified = false;
      }
    }
  }
}

/// The robust strategy (problems/robust_synthesis.hpp): its stage 4 has
/// verified the answer in both engines already.
void SolveRobustly(const ProblemSpec& spec, Answer& a, std::string& why) {
  RobustSynthesisResult r = RobustSynthesise(spec, spec.seeds);
  a.summary = std::move(r.summary);
  a.synthesis = std::move(r.trace);
  if (a.summary.x.empty() || a.summary.evaluations == 0) return;
  SetBest(spec, a);
  a.verification = r.check.verification;
  a.mujoco = r.check.mujoco;
  a.robust = r.check.rigid;
  a.robust_engine = r.check.engine;
  a.verified = r.check.passed;
  a.unverified = r.check.reason;
  why = r.check.why;
  a.rigid_verified = r.check.ran && r.check.reason != Unverified::kTighterTolerances;
  if (!r.check.ran) {  // no candidate was checked: say why, never leave the reason empty
    a.unverified = optimize::StopRequested() ? Unverified::kInterrupted : Unverified::kInfeasible;
    why = optimize::StopRequested() ? "stop requested before the verification" : "no candidate to verify";
  }
}

/// The KKT check of the answer on the nominal problem as the search ran it
/// (its integrator, friction law and tolerance): a robust requirement has no
/// gradient and is named in the verdict instead.
optimize::KktCheck AnswerOptimality(const ProblemSpec& spec, const std::vector<double>& x) {
  ClimbProblem nominal(spec.Space(), spec.objective, spec.requirements);
  nominal.SetSearchIntegrator(spec.search_integrator);
  nominal.SetSearchRailFriction(spec.search_rail_friction);
  // The robust synthesis's searches run at solver.search_rtol, the nominal one at the design's own.
  if (spec.robust.enabled() && spec.strategy == Strategy::kSynthesis) nominal.SetSearchTolerance(spec.search_rtol);
  optimize::KktOptions k;
  k.feasibility = spec.solver.constraint_tolerance;
  return CheckDesignOptimality(nominal, x, spec.robust.enabled() ? spec.robust.success_probability : 0.0, k);
}

}  // namespace

Answer SolveProblem(const ProblemSpec& given) {
  // The synthesis's candidate choice asks the problem's second opinion too.
  ProblemSpec with_confirm = given;
  with_confirm.synthesis.confirm = given.confirm;
  const ProblemSpec& spec = with_confirm;
  Answer a;
  a.spec = spec;
  std::string why;
  if (spec.robust.enabled() && spec.strategy == Strategy::kSynthesis) SolveRobustly(spec, a, why);
  else SolveNominally(spec, a, why);
  if (a.summary.x.empty() || a.summary.evaluations == 0) {
    // Nothing was simulated: never `verified`, whatever the status says.
    a.verdict = (a.summary.x.empty() ? "the solver returned no point: " : "the solver evaluated no point: ") +
                a.summary.message;
    a.best = spec.base;
    a.verified = false;
    a.unverified = Unverified::kNoPoint;
    return a;
  }
  if (a.mujoco) a.summary.message += "; second opinion " + SecondOpinionLine(*a.mujoco, spec.units);
  if (!a.summary.feasible) {
    // An infeasible answer is never verified, whatever its re-simulation and
    // MuJoCo said of its nominal run (a robust requirement can fail alone).
    a.unverified = Unverified::kInfeasible;
    a.verified = false;
  }
  a.verdict = Verdict(a, why);
  // A search the cap ended depends on the machine's speed and load: say so in the sentence a user reads.
  if (a.summary.stopped_by == "time")
    a.verdict += fmt::format("; the search was ended by the wall-clock cap (solver.max_time = {:g} s), not by its evaluation "
                             "counts: not reproducible from the seed", spec.solver.max_time_s);
  a.optimality = AnswerOptimality(spec, a.summary.x);
  return a;
}

SweepSpec ParseSweep(const std::string& text) {
  SweepSpec s;
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--sweep: expected KEY=FROM:TO:STEP, e.g. step.height=1.5in:3.5in:0.25in");
  s.key = text.substr(0, eq);
  if (s.key != "step.height") throw std::invalid_argument("--sweep: only step.height can be swept (got \"" + s.key + "\")");
  const std::string range = text.substr(eq + 1);
  const auto c1 = range.find(':'), c2 = range.find(':', c1 == std::string::npos ? 0 : c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos) throw std::invalid_argument("--sweep: expected FROM:TO:STEP");
  s.from = ParseQuantity(range.substr(0, c1), Dimension::kLength, "--sweep from");
  s.to = ParseQuantity(range.substr(c1 + 1, c2 - c1 - 1), Dimension::kLength, "--sweep to");
  s.step = ParseQuantity(range.substr(c2 + 1), Dimension::kLength, "--sweep step");
  if (!(s.step > 0)) throw std::invalid_argument("--sweep: STEP must be > 0");
  if (!(s.to >= s.from)) throw std::invalid_argument("--sweep: TO must be >= FROM");
  if ((s.to - s.from) / s.step > 200) throw std::invalid_argument("--sweep: more than 200 points");
  return s;
}

std::vector<Answer> Sweep(const ProblemSpec& spec, const SweepSpec& sweep) {
  if (spec.question == Question::kTallestStep)
    throw std::invalid_argument("--sweep step.height: tallest-step has the step height as its objective; sweep the "
                                "shortest-slider or min-accel question instead");
  const std::vector<double> heights = SweepHeights(sweep);
  std::vector<Answer> out = SweepUpward(spec, heights, 0, heights.size());
  if (!out.empty() && out.back().summary.status == optimize::Status::kInterrupted) return out;
  RepairFrontier(out, SolveProblem, {}, [] { return optimize::StopRequested(); });
  return out;
}

Scenario HandTuned(const Scenario& base, double accel_limit_mps2) {
  Scenario sc = base;
  const double L = base.robot.wheelbase_m;
  sc.name = base.name + " (hand-tuned by the thesis's rules)";
  sc.slider.rest_m = L;                                   // "near the front axle"
  sc.slider.mass_kg = 0.25 * base.robot.mass_kg;          // "near 25% of the base robot's mass"
  sc.slider.stiffness_npm = 2.0 * sc.slider.mass_kg * accel_limit_mps2 / L;  // peak deflection ~ reaches the rear axle
  sc.slider.height_m = base.robot.cog_x_m;                // "as high above the axles as the COG is between the axles"
  sc.slider.rail_min_m = std::min(base.slider.rail_min_m, sc.slider.rest_m - 1.5 * L);
  sc.slider.rail_max_m = std::max(base.slider.rail_max_m, sc.slider.rest_m + 0.5 * L);
  return sc;
}

}  // namespace stepsynth::problems
