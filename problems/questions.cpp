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
#include "io/units.hpp"
#include "problems/compare_robustness.hpp"
#include "problems/method_designs.hpp"
#include "problems/phase_parameters.hpp"
#include "problems/progress.hpp"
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
  const double m = a.mujoco->margins.climb_margin_m;
  return fmt::format(" and confirmed by MuJoCo (climbed{})",
                     std::isfinite(m) ? fmt::format(", climb margin {:+.2f} mm", 1e3 * m) : "");
}

/// "; climbs in 94.1 % of 2000 fresh samples (95 % interval 93.0 to 95.1 %)".
std::string RobustClause(const robust::RobustMargin& m) {
  return fmt::format("; climbs in {:.1f} % of {} fresh samples (95 % interval {:.1f} to {:.1f} %)", 100 * m.probability,
                     m.samples, 100 * m.wilson95.first, 100 * m.wilson95.second);
}

/// "; MuJoCo 2.2.2 climbs in 37 of the first 100 of them (both engines: 35 %, 95 % interval 26 to 45 %)".
std::string EngineClause(const robust::EngineAgreement& e) {
  const auto w = e.both_wilson95();
  return fmt::format("; {} climbs in {} of the first {} of them (both engines: {:.0f} %, 95 % interval {:.0f} to {:.0f} %)",
                     e.engine, e.both_climbed + e.engine_only, e.samples, 100 * e.both_probability(), 100 * w.first,
                     100 * w.second);
}

/// How many of the synthesis's candidates were tried, for an answer MuJoCo did not confirm.
std::string CandidatesClause(const Answer& a) {
  if (a.spec.strategy != Strategy::kSynthesis) return "";
  return fmt::format("; {} feasible candidate(s) re-simulated, {} asked MuJoCo, none confirmed", a.synthesis.verifications,
                     a.synthesis.confirmations);
}

}  // namespace

Answer SolveProblem(const ProblemSpec& given) {
  // The synthesis's candidate choice asks the problem's second opinion too.
  ProblemSpec with_confirm = given;
  with_confirm.synthesis.confirm = given.confirm;
  const ProblemSpec& spec = with_confirm;
  Answer a;
  a.spec = spec;
  ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  problem.SetSearchIntegrator(spec.search_integrator);
  problem.SetRobustSamples(MakeSearchSamples(spec.robust, spec.base), spec.robust.success_probability);
  a.summary = spec.strategy == Strategy::kSynthesis ? Synthesise(problem, spec.solver, spec.synthesis, spec.seeds, &a.synthesis)
                                                    : optimize::Solve(spec.solver, problem);
  if (a.summary.x.empty() || a.summary.evaluations == 0) {
    // Nothing was simulated: never `verified`, whatever the status says.
    a.verdict = (a.summary.x.empty() ? "the solver returned no point: " : "the solver evaluated no point: ") +
                a.summary.message;
    a.best = spec.base;
    a.unverified = Unverified::kNoPoint;
    return a;
  }
  a.best = problem.space().Apply(a.summary.x);
  a.best.name = spec.name + " (optimised)";
  a.result = Simulate(a.best);
  std::string why;
  a.verified = VerifyAndConfirm(a.best, spec.requirements, spec.confirm, &a.verification, &a.mujoco, &a.unverified, &why);
  a.rigid_verified = a.unverified != Unverified::kTighterTolerances;
  if (spec.strategy == Strategy::kSynthesis && spec.confirm.required)
    a.summary.message += a.synthesis.confirmed > 0 ? fmt::format("; {} candidate(s) asked MuJoCo ({} confirmed)",
                                                                 a.synthesis.confirmations, a.synthesis.confirmed)
                                                   : fmt::format("; none of the {} candidate(s) asked was confirmed by MuJoCo",
                                                                 a.synthesis.confirmations);
  if (a.mujoco) a.summary.message += "; second opinion " + SecondOpinionLine(*a.mujoco);
  // The fresh samples are worth running on any answer that climbs: an
  // infeasible one then says how far its probability is from the requirement.
  if (spec.robust.enabled() && a.result.Climbed()) {
    a.robust = VerifyRobust(spec.robust, a.best);
    if (a.robust->probability < spec.robust.success_probability) {
      why = fmt::format("it climbs in {:.1f} % of {} fresh samples (95 % interval {:.1f} to {:.1f} %), below the required {:.1f} %",
                        100 * a.robust->probability, a.robust->samples, 100 * a.robust->wilson95.first,
                        100 * a.robust->wilson95.second, 100 * spec.robust.success_probability);
      if (a.verified) a.unverified = Unverified::kRobustProbability;
      a.verified = false;
    }
    // The rigid probability checked by the second engine on the first fresh
    // samples: reported, not required (MuJoCo takes about 1 s a run).
    if (spec.confirm.required && spec.confirm.engine && spec.robust.engine_samples > 0) {
      const SecondOpinionEngine& engine = spec.confirm.engine;
      a.robust_engine = CheckRobustWithEngine(spec.robust, a.best, a.mujoco ? a.mujoco->engine : "the second engine",
                                              [&engine](const Scenario& s) { return engine(s).outcome; });
    }
  }
  const std::string objective = spec.objective == Objective::kSliderHeight
                                    ? fmt::format("slider height {:.2f} mm ({:.3f} in)", a.summary.objective * 1e3,
                                                  a.summary.objective / 0.0254)
                                    : fmt::format("{} {:.4g}", ToString(spec.objective), a.summary.objective);
  if (!a.summary.feasible) {
    // An infeasible answer is never verified, whatever its re-simulation and
    // MuJoCo said of its nominal run (a robust requirement can fail alone).
    a.unverified = Unverified::kInfeasible;
    a.verified = false;
    double worst = 0.0;
    for (size_t i = 0; i < a.summary.constraints.size(); ++i)
      if (a.summary.constraint_names[i] == a.summary.worst_constraint_name) worst = a.summary.constraints[i];
    std::string stages;
    for (const std::string& st : ClimbStageNames(a.result, a.best)) stages += (stages.empty() ? "" : ", ") + st;
    a.verdict = fmt::format(
        "no design within the bounds met every requirement: at the best point found ({}) the constraint {} is "
        "violated by {:.4g} (normalised; see the constraint list); that run ended {} having reached: {}",
        objective, a.summary.worst_constraint_name, -worst, ToString(a.result.outcome),
        stages.empty() ? "no stage of the climb" : stages);
    if (a.robust) a.verdict += RobustClause(*a.robust);
    if (a.robust_engine) a.verdict += EngineClause(*a.robust_engine);
  } else if (a.verified) {
    a.verdict = fmt::format("found: {}, climbs with every requirement met, verified at tolerances 100x tighter{}",
                            objective, ConfirmationClause(a));
    if (a.robust) a.verdict += RobustClause(*a.robust);
    if (a.robust_engine) a.verdict += EngineClause(*a.robust_engine);
  } else if (a.unverified == Unverified::kNotConfirmed || a.unverified == Unverified::kNoEngine) {
    a.verdict = fmt::format("the optimum ({}) verifies at tolerances 100x tighter but is NOT confirmed by MuJoCo ({}): {}{}",
                            objective, ToString(a.unverified), why, CandidatesClause(a));
  } else if (a.unverified == Unverified::kTighterTolerances) {
    a.verdict = fmt::format("the optimum ({}) does not survive tolerances 100x tighter ({}): {}", objective,
                            ToString(a.unverified), why);
  } else {
    a.verdict = fmt::format("the optimum ({}) is not verified ({}): {}", objective, ToString(a.unverified), why);
    if (a.robust_engine) a.verdict += EngineClause(*a.robust_engine);
  }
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
  std::vector<Answer> out;
  const int n = static_cast<int>(std::floor((sweep.to - sweep.from) / sweep.step + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) {
    ProblemSpec s = spec;
    s.base.step.height_m = sweep.from + i * sweep.step;
    s.name = fmt::format("{} (step {:.3f} in)", spec.name, s.base.step.height_m / 0.0254);
    std::cerr << fmt::format("sweep {}/{}: step height {:.3f} in\n", i + 1, n, s.base.step.height_m / 0.0254);
    try {
      Validate(s.base);
    } catch (const std::invalid_argument& e) {
      Answer a;
      a.spec = s;
      a.best = s.base;
      a.verdict = std::string("invalid at this step height: ") + e.what();
      out.push_back(a);
      continue;
    }
    // Continuation: seed each step height with the answers found so far, the last first.
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (it->summary.feasible && !it->summary.x.empty()) s.seeds.push_back(it->summary.x);
    out.push_back(SolveProblem(s));
    if (out.back().summary.status == optimize::Status::kInterrupted) break;
  }
  return out;
}

namespace {
nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json BriefResult(const Result& r) {
  return {{"outcome", ToString(r.outcome)},
          {"message", r.message},
          {"margins", MarginsToJson(r.margins)}};
}
}  // namespace

namespace {
/// The answer's MuJoCo opinion (null when not asked), with the synthesis's count of candidates asked.
nlohmann::json MujocoCheckJson(const Answer& a) {
  nlohmann::json j = SecondOpinionToJson(a.mujoco);
  if (!j.is_null() && a.spec.strategy == Strategy::kSynthesis) {
    j["candidates_verified"] = a.synthesis.verifications;
    j["candidates_asked"] = a.synthesis.confirmations;
  }
  return j;
}
}  // namespace

nlohmann::json AnswerToJson(const Answer& a) {
  const optimize::Summary& s = a.summary;
  nlohmann::json vars = nlohmann::json::array();
  const auto free = a.spec.Space().free();
  for (size_t i = 0; i < free.size() && i < s.x.size(); ++i) {
    const DesignParameter& p = free[i];
    const double span = p.upper - p.lower;
    vars.push_back({{"name", p.key},
                    {"unit", SiUnit(FindParameter(p.key)->dimension)},
                    {"value", s.x[i]},
                    {"initial", p.initial},
                    {"lower", p.lower},
                    {"upper", p.upper},
                    {"moved", std::abs(s.x[i] - p.initial) > 1e-6 * span},
                    {"at_bound", std::abs(s.x[i] - p.lower) < 1e-6 * span || std::abs(s.x[i] - p.upper) < 1e-6 * span}});
  }
  nlohmann::json fixed = nlohmann::json::array();
  for (const DesignParameter& p : a.spec.parameters)
    if (!p.free()) fixed.push_back({{"name", p.key}, {"value", p.initial}});
  nlohmann::json cons = nlohmann::json::array();
  for (size_t i = 0; i < s.constraints.size() && i < s.constraint_names.size(); ++i)
    cons.push_back({{"name", s.constraint_names[i]}, {"value", Finite(s.constraints[i])},
                    {"active", std::abs(s.constraints[i]) < 1e-3}, {"satisfied", s.constraints[i] >= -1e-7}});
  nlohmann::json history = nlohmann::json::array();
  for (const optimize::HistoryEntry& h : s.history)
    history.push_back({{"evaluation", h.evaluation}, {"objective", Finite(h.objective)},
                       {"worst_constraint", Finite(h.worst_constraint)}, {"ok", h.ok}});
  const Requirements& req = a.spec.requirements;
  const optimize::Options& o = a.spec.solver;
  nlohmann::json robust = nullptr;
  if (a.robust)
    robust = {{"required_probability", a.spec.robust.success_probability},
              {"probability", a.robust->probability},
              {"wilson95", {a.robust->wilson95.first, a.robust->wilson95.second}},
              {"samples", a.robust->samples},
              {"climbed", a.robust->climbed},
              {"quantile_score", Finite(a.robust->quantile_score_m)},
              {"search_samples", a.spec.robust.search_samples},
              {"seed", a.spec.robust.seed},
              {"mujoco_check", a.robust_engine ? robust::ToJson(*a.robust_engine) : nlohmann::json(nullptr)}};
  return {{"question", ToString(a.spec.question)},
          {"name", a.spec.name},
          {"robust", robust},
          {"objective", {{"kind", ToString(a.spec.objective)}, {"value", Finite(s.objective)}}},
          {"status", optimize::ToString(s.status)},
          {"message", s.message},
          {"backend", s.backend},
          {"feasible", s.feasible},
          {"verified", a.verified},
          {"unverified_reason", a.verified ? nlohmann::json(nullptr) : nlohmann::json(ToString(a.unverified))},
          {"mujoco_check", MujocoCheckJson(a)},
          {"verdict", a.verdict},
          {"evaluations", s.evaluations},
          {"wall_time", s.wall_time_s},
          {"variables", vars},
          {"fixed", fixed},
          {"constraints", cons},
          {"history", history},
          {"problem",
           {{"base", a.spec.base_path},
            {"requirements",
             {{"climb_margin", req.climb_margin_m}, {"accel_limit", req.accel_limit_mps2},
              {"brake_limit", req.brake_limit_mps2}, {"rail_length", req.rail_length_m}, {"traction", req.traction}}},
            {"solver",
             {{"strategy", ToString(a.spec.strategy)},
              {"backend", o.backend == optimize::Backend::kNlopt ? "nlopt" : "ipopt"}, {"algorithm", o.algorithm},
              {"local_algorithm", o.local_algorithm}, {"polish", o.polish}, {"max_evaluations", o.max_evaluations},
              {"max_time", o.max_time_s}, {"starts", o.starts}, {"seed", o.seed}, {"threads", o.threads},
              {"confirm_with_mujoco", a.spec.confirm.required}}}}},
          {"scenario", ScenarioToJson(a.best)},
          {"scenario_toml", ScenarioToToml(a.best)},
          {"result", ResultToJson(a.result, a.best)},
          {"verification", BriefResult(a.verification)}};
}

std::string Answer::Report() const {
  std::string out = fmt::format("{} - {}\n{}\n", ToString(spec.question), spec.name, summary.BriefReport());
  const auto free = spec.Space().free();
  out += "design:\n";
  for (size_t i = 0; i < free.size() && i < summary.x.size(); ++i) {
    const DesignParameter& p = free[i];
    out += fmt::format("  {:22s} {:12.6g} {:6s} in [{:.4g}, {:.4g}]{}\n", p.key, summary.x[i],
                       SiUnit(FindParameter(p.key)->dimension), p.lower, p.upper,
                       (std::abs(summary.x[i] - p.lower) < 1e-6 * (p.upper - p.lower) ||
                        std::abs(summary.x[i] - p.upper) < 1e-6 * (p.upper - p.lower))
                           ? "  (at a bound)"
                           : "");
  }
  out += fmt::format("simulation: {}; climb margin {:.2f} mm\n", ToString(result.outcome), result.margins.climb_margin_m * 1e3);
  out += fmt::format("verification (tolerances / 100): {}; climb margin {:.2f} mm -> {}\n", ToString(verification.outcome),
                     verification.margins.climb_margin_m * 1e3,
                     rigid_verified ? "passed" : "NOT passed");
  if (mujoco) out += "second opinion " + SecondOpinionLine(*mujoco) + "\n";
  else if (!spec.confirm.required) out += "MuJoCo (second opinion): not asked (solver.confirm_with_mujoco = false)\n";
  out += verified ? "verified\n" : fmt::format("NOT verified ({})\n", ToString(unverified));
  out += "verdict: " + verdict + "\n";
  return out;
}

nlohmann::json SweepToJson(const std::vector<Answer>& answers, const SweepSpec& sweep) {
  nlohmann::json points = nlohmann::json::array();
  for (const Answer& a : answers) {
    points.push_back({{"step_height", a.spec.base.step.height_m},
                      {"feasible", a.summary.feasible},
                      {"verified", a.verified},
                      {"mujoco_confirmed", a.mujoco ? nlohmann::json(a.mujoco->confirmed()) : nlohmann::json(nullptr)},
                      {"objective", a.summary.x.empty() ? nlohmann::json(nullptr) : Finite(a.summary.objective)},
                      {"verdict", a.verdict},
                      {"answer", a.summary.x.empty() ? nlohmann::json(nullptr) : AnswerToJson(a)}});
  }
  return {{"sweep", {{"key", sweep.key}, {"from", sweep.from}, {"to", sweep.to}, {"step", sweep.step}}}, {"frontier", points}};
}

std::string SweepTable(const std::vector<Answer>& answers) {
  std::string out = fmt::format("{:>12s}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", "step [in]", "objective", "feasible",
                                "MuJoCo", "verified", "verdict");
  for (const Answer& a : answers) {
    const bool height = a.spec.objective == Objective::kSliderHeight;
    const std::string obj = a.summary.x.empty() ? "-"
                            : height ? fmt::format("{:.3f} in", a.summary.objective / 0.0254)
                                     : fmt::format("{:.3f} m/s^2", a.summary.objective);
    out += fmt::format("{:12.3f}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", a.spec.base.step.height_m / 0.0254, obj,
                       a.summary.feasible ? "yes" : "no", a.mujoco ? ToString(a.mujoco->outcome) : "-",
                       a.verified ? "yes" : "no", a.verdict);
  }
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

namespace {

/// One [[design]] table of a designs file, loaded (not yet simulated).
ComparedDesign ReadDesign(const Locator& loc, const toml::node& node, int index, const std::filesystem::path& dir,
                          std::optional<double> step_height, const SecondOpinionEngine& engine) {
  const std::string where = fmt::format("design[{}]", index);
  const toml::table* t = node.as_table();
  if (!t) loc.Fail(&node, where + ": expected a table");
  const Section sec(loc, t, where, {"name", "scenario", "hand_tuned", "accel_limit", "thesis_procedure", "synthesis"});
  ComparedDesign d;
  const auto scen = sec.String("scenario");
  const auto hand = sec.String("hand_tuned");
  const auto procedure = sec.String("thesis_procedure");
  const auto synthesis = sec.String("synthesis");
  if (scen.has_value() + hand.has_value() + procedure.has_value() + synthesis.has_value() != 1)
    loc.Fail(t, where + ": give exactly one of scenario, hand_tuned, thesis_procedure or synthesis (a file)");
  if (procedure || synthesis) {
    // A design found by a method on a problem file, on the problem's own step:
    // common.step_height does not apply.
    const MethodDesign m =
        DesignByMethod(procedure ? "thesis_procedure" : "synthesis", dir / (procedure ? *procedure : *synthesis), engine);
    d.scenario = m.scenario;
    d.source = m.source;
    d.simulations = m.simulations;
    d.method_verified = m.met;
    d.mujoco = m.mujoco;
    d.name = sec.String("name").value_or(d.scenario.name);
    return d;
  }
  if (scen) {
    d.scenario = LoadScenarioToml(dir / *scen);
    d.source = *scen;
  } else {
    const double accel = sec.Quantity("accel_limit", Dimension::kAcceleration, 0.5 * kStandardGravity);
    if (!(accel > 0.0 && accel <= 100.0 * kStandardGravity))
      loc.Fail(sec.Find("accel_limit"), fmt::format("{}.accel_limit = {:.6g} m/s^2: must be in (0, 980.665] m/s^2", where, accel));
    d.scenario = HandTuned(LoadScenarioToml(dir / *hand), accel);
    d.source = "hand-tuned from " + *hand;
  }
  d.name = sec.String("name").value_or(d.scenario.name);
  if (step_height) d.scenario.step.height_m = *step_height;
  FieldError error;
  if (!IsValid(d.scenario, &error)) loc.Fail(t, fmt::format("{} ({}): {}", where, d.source, error.message));
  return d;
}

}  // namespace

std::vector<ComparedDesign> LoadAndCompare(const std::string& designs_path, const SecondOpinionEngine& engine) {
  const toml::table root = ParseTomlText(ReadInputFile(designs_path, "designs file"), designs_path);
  const Locator loc(designs_path);
  const Section top(loc, &root, "", {"common", "design"});
  const Section common(loc, top.SubTable("common"), "common",
                       {"step_height", "robustness_samples", "robustness_seed", "uncertainty", "gap_sweep"});
  const std::optional<double> step_height = common.OptionalQuantity("step_height", Dimension::kLength);
  const std::filesystem::path dir = std::filesystem::path(designs_path).parent_path();
  CompareRobustnessSpec robustness;
  robustness.samples = common.Integer("robustness_samples", 0, 0, 10000000);
  robustness.seed = static_cast<std::uint64_t>(common.Integer("robustness_seed", 2, 0, 1LL << 62));
  if (const auto file = common.String("uncertainty")) {
    const std::optional<robust::UncertaintyModel> model = robust::LoadUncertaintyToml(dir / *file);
    if (!model) loc.Fail(common.Find("uncertainty"), "common.uncertainty = \"" + *file + "\": that file has no [uncertainty] table");
    robustness.uncertainty = *model;
  }
  const GapSweepSpec gap_sweep = ReadGapSweep(common);
  const toml::node* designs_node = top.Find("design");
  const toml::array* designs = designs_node ? designs_node->as_array() : nullptr;
  if (!designs || designs->empty()) loc.Fail(designs_node, "design: at least one [[design]] table is needed");
  std::vector<ComparedDesign> out;
  int index = 0;
  for (const toml::node& node : *designs) out.push_back(ReadDesign(loc, node, ++index, dir, step_height, engine));
  for (ComparedDesign& d : out) {
    d.result = Simulate(d.scenario);
    // MuJoCo's opinion of every rigid climb (a method design may bring its own).
    if (engine && d.result.Climbed() && !d.mujoco) d.mujoco = AskSecondOpinion({.required = true, .engine = engine}, d.scenario);
  }
  AddRobustness(out, robustness);
  AddGapSweeps(out, gap_sweep);
  return out;
}

std::string CompareTable(const std::vector<ComparedDesign>& designs) {
  std::string out = fmt::format("{:34s} {:>16s} {:>16s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>6s}\n", "design",
                                "outcome", "MuJoCo", "b_y[in]", "m[lb]", "k[N/m]", "|a|max", "climb", "tip", "nose", "travel", "traction", "sims");
  out += fmt::format("{:34s} {:>16s} {:>16s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>6s}\n", "", "", "", "", "", "",
                     "[m/s^2]", "[mm]", "[deg]", "[deg]", "[mm]", "", "");
  for (const ComparedDesign& d : designs) {
    const Margins& m = d.result.margins;
    out += fmt::format("{:34.34s} {:>16s} {:>16s} {:8.2f} {:7.2f} {:7.1f} {:8.2f} {:8.2f} {:7.1f} {:7.1f} {:8.1f} {:8.2f} {:>6s}\n",
                       d.name, ToString(d.result.outcome), d.mujoco ? ToString(d.mujoco->outcome) : "-",
                       d.scenario.slider.height_m / 0.0254,
                       d.scenario.slider.mass_kg / 0.45359237, d.scenario.slider.stiffness_npm,
                       PeakDriveAccel(d.scenario), m.climb_margin_m * 1e3, m.tip_margin_rad * 180 / M_PI,
                       m.nose_margin_rad * 180 / M_PI, m.travel_margin_m * 1e3, m.traction_margin,
                       d.simulations > 0 ? std::to_string(d.simulations) : "-");
  }
  bool any_robust = false;
  for (const ComparedDesign& d : designs) any_robust = any_robust || d.robust.has_value();
  if (!any_robust) return out + GapSweepTable(designs);
  out += "\nprobability of climbing under scatter (the same samples for every design; 95 % Wilson interval):\n";
  for (const ComparedDesign& d : designs)
    if (d.robust)
      out += fmt::format("{:34.34s} b_y {:6.3f} in  P(climbed) {}  ({} of {})\n", d.name, d.scenario.slider.height_m / 0.0254,
                         ProbabilityText(*d.robust), d.robust->climbed, d.robust->samples);
  return out + GapSweepTable(designs);
}

nlohmann::json RobustToJson(const std::optional<robust::RobustMargin>& m) {
  if (!m) return nullptr;
  return {{"probability", m->probability}, {"wilson95", {m->wilson95.first, m->wilson95.second}},
          {"samples", m->samples}, {"climbed", m->climbed}, {"invalid", m->invalid}};
}

nlohmann::json CompareToJson(const std::vector<ComparedDesign>& designs) {
  nlohmann::json arr = nlohmann::json::array();
  for (const ComparedDesign& d : designs) {
    arr.push_back({{"name", d.name},
                   {"source", d.source},
                   {"slider_height", d.scenario.slider.height_m},
                   {"slider_mass", d.scenario.slider.mass_kg},
                   {"stiffness", d.scenario.slider.stiffness_npm},
                   {"peak_accel", PeakDriveAccel(d.scenario)},
                   {"simulations", d.simulations},
                   {"robust", RobustToJson(d.robust)},
                   {"gap_sweep", d.gap_sweep ? GapSweepToJson(*d.gap_sweep) : nlohmann::json(nullptr)},
                   {"mujoco_check", SecondOpinionToJson(d.mujoco)},
                   {"method_verified", d.method_verified ? nlohmann::json(*d.method_verified) : nlohmann::json(nullptr)},
                   {"result", ResultToJson(d.result, d.scenario)}});
  }
  return {{"designs", arr}};
}

}  // namespace stepsynth::problems
