#include "problems/questions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/scenario/scenario_json.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/result_io.hpp"
#include "optimize/history.hpp"
#include "problems/multi_start.hpp"
#include "io/json_number.hpp"
#include "io/unit_system.hpp"
#include "io/units.hpp"
#include "problems/phase_parameters.hpp"

namespace stepsynth::problems {

namespace {
/// "1,900": a whole number with thousands separators (the answer's text).
std::string Grouped(double v) {
  std::string digits = fmt::format("{:.0f}", std::abs(v));
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(static_cast<size_t>(i), ",");
  return v < 0 ? "-" + digits : digits;
}

/// What the motors must do in a run, per driven axle at the wheels: the
/// larger axle's peak torque and wheel speed, and the peak drive power
/// (docs/model.md section 10: what to size a motor and gear for).
nlohmann::json MotorRequirementJson(const Result& r) {
  const Peaks& p = r.peaks;
  const double speed = std::max(p.rear_wheel_speed_max_radps, p.front_wheel_speed_max_radps);
  return {{"torque", FiniteOrNull(std::max(p.rear_torque_max_nm, p.front_torque_max_nm))},
          {"wheel_speed", FiniteOrNull(speed)},
          {"wheel_speed_rpm", FiniteOrNull(speed * 60.0 / (2.0 * 3.14159265358979323846))},
          {"power", FiniteOrNull(p.drive_power_max_w)},
          {"torque_margin", r.margins.torque_margin_nm ? FiniteOrNull(*r.margins.torque_margin_nm) : nlohmann::json(nullptr)}};
}

std::string MotorRequirementLine(const Result& r) {
  const Peaks& p = r.peaks;
  const double rpm = std::max(p.rear_wheel_speed_max_radps, p.front_wheel_speed_max_radps) * 60.0 /
                     (2.0 * 3.14159265358979323846);
  std::string line = fmt::format("motor requirement (verification, per driven axle at the wheels): peak {:.2f} N m, "
                                 "{} rpm, {:.1f} W",
                                 std::max(p.rear_torque_max_nm, p.front_torque_max_nm), Grouped(rpm),
                                 p.drive_power_max_w);
  if (r.margins.torque_margin_nm) line += fmt::format("; torque margin {:+.3f} N m", *r.margins.torque_margin_nm);
  return line + "\n";
}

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

namespace {

/// {p, low, high, samples, climbed} of one engine's P(climbed).
nlohmann::json Probability(double p, std::pair<double, double> w, long samples, long climbed) {
  return {{"p", p}, {"low", w.first}, {"high", w.second}, {"samples", samples}, {"climbed", climbed}};
}

}  // namespace

const char* NearBound(double value, const DesignParameter& p) {
  const double span = p.upper - p.lower;
  if (!(span > 0.0)) return nullptr;
  if (value - p.lower <= kNearBoundShare * span) return "lower";
  if (p.upper - value <= kNearBoundShare * span) return "upper";
  return nullptr;
}

nlohmann::json SuccessProbabilityJson(const Answer& a) {
  const RobustRequirement& r = a.spec.robust;
  nlohmann::json j = {{"required", r.success_probability},
                      {"mujoco_allowance", r.engine_allowance},
                      {"counting", robust::ClimbCountingToJson(r.counting)},
                      {"uncertainty", r.uncertainty_from_file ? "the problem's [uncertainty] table" : "the default set"},
                      {"rigid", nullptr},
                      {"mujoco", nullptr}};
  if (a.robust) j["rigid"] = Probability(a.robust->probability, a.robust->wilson95, a.robust->samples, a.robust->climbed);
  if (a.robust_engine)
    j["mujoco"] = Probability(a.robust_engine->engine_probability(), a.robust_engine->engine_wilson95(),
                              a.robust_engine->samples, a.robust_engine->engine_climbed());
  return j;
}

namespace {
nlohmann::json StartsJson(const std::vector<StartOutcome>& starts) {
  nlohmann::json list = nlohmann::json::array();
  for (const StartOutcome& s : starts)
    list.push_back({{"seed", s.seed}, {"status", s.status}, {"feasible", s.feasible}, {"verified", s.verified},
                    {"objective", FiniteOrNull(s.objective)}, {"evaluations", s.evaluations}, {"wall_time", s.wall_time_s},
                    {"rigid_probability", FiniteOrNull(s.rigid_probability)}, {"mujoco_probability", FiniteOrNull(s.engine_probability)}});
  return list;
}
}  // namespace

namespace {

/// {"kkt_residual", "active_bounds", "active_constraints", "multipliers", "local_optimum", "verdict"}, or null.
nlohmann::json OptimalityJson(const std::optional<optimize::KktCheck>& k) {
  if (!k) return nullptr;
  return {{"kkt_residual", k->checked ? FiniteOrNull(k->residual) : nlohmann::json(nullptr)},
          {"tolerance", k->tolerance},
          {"active_bounds", k->active_bounds},
          {"active_constraints", k->active_constraints},
          {"multipliers", k->multipliers},
          {"local_optimum", k->local_optimum},
          {"verdict", k->Verdict()}};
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
                    {"near_bound", NearBound(s.x[i], p) ? nlohmann::json(NearBound(s.x[i], p)) : nlohmann::json(nullptr)},
                    {"at_bound", std::abs(s.x[i] - p.lower) < 1e-6 * span || std::abs(s.x[i] - p.upper) < 1e-6 * span}});
  }
  nlohmann::json fixed = nlohmann::json::array();
  for (const DesignParameter& p : a.spec.parameters)
    if (!p.free()) fixed.push_back({{"name", p.key}, {"value", p.initial}});
  nlohmann::json cons = nlohmann::json::array();
  for (size_t i = 0; i < s.constraints.size() && i < s.constraint_names.size(); ++i)
    cons.push_back({{"name", s.constraint_names[i]}, {"value", FiniteOrNull(s.constraints[i])},
                    {"active", std::abs(s.constraints[i]) < 1e-3}, {"satisfied", s.constraints[i] >= -1e-7}});
  // Thinned (optimize/history.hpp): the best so far and an even sample, not
  // every evaluation of a long search.
  nlohmann::json history = nlohmann::json::array();
  for (const optimize::ThinnedEntry& t : optimize::ThinHistory(s.history, optimize::kHistoryEntriesKept)) {
    const optimize::HistoryEntry& h = t.entry;
    history.push_back({{"evaluation", h.evaluation}, {"objective", FiniteOrNull(ShownObjective(a.spec.objective, h.objective))},
                       {"worst_constraint", FiniteOrNull(h.worst_constraint)}, {"ok", h.ok},
                       {"best_objective", FiniteOrNull(ShownObjective(a.spec.objective, t.best_feasible_objective))},
                       {"best_worst_constraint", FiniteOrNull(t.best_worst_constraint)}});
  }
  const Requirements& req = a.spec.requirements;
  const optimize::Options& o = a.spec.solver;
  nlohmann::json robust = nullptr;
  if (a.robust)
    robust = {{"required_probability", a.spec.robust.success_probability},
              {"probability", a.robust->probability},
              {"wilson95", {a.robust->wilson95.first, a.robust->wilson95.second}},
              {"samples", a.robust->samples},
              {"climbed", a.robust->climbed},
              {"quantile_score", FiniteOrNull(a.robust->quantile_score_m)},
              {"search_samples", a.spec.robust.search_samples},
              {"seed", a.spec.robust.seed},
              {"mujoco_check", a.robust_engine ? robust::ToJson(*a.robust_engine) : nlohmann::json(nullptr)}};
  return {{"kind", "optimise"},
          {"question", ToString(a.spec.question)},
          {"name", a.spec.name},
          {"success_probability", SuccessProbabilityJson(a)},
          {"robust", robust},
          {"objective", {{"kind", ToString(a.spec.objective)},
                         {"value", FiniteOrNull(ShownObjective(a.spec.objective, s.objective))},
                         {"sense", Maximised(a.spec.objective) ? "maximise" : "minimise"}}},
          {"status", optimize::ToString(s.status)},
          {"message", s.message},
          {"stopped_by", s.stopped_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.stopped_by)},
          // false when the wall-clock cap or a stop request, not counts or convergence, ended the search
          {"reproducible", s.stopped_by != "time" && s.stopped_by != "interrupt"},
          {"backend", s.backend},
          {"feasible", s.feasible},
          {"verified", a.verified},
          {"unverified_reason", a.verified ? nlohmann::json(nullptr) : nlohmann::json(ToString(a.unverified))},
          {"motor_requirement", MotorRequirementJson(a.verification)},
          {"mujoco_check", MujocoCheckJson(a)},
          {"verdict", a.verdict},
          {"optimality", OptimalityJson(a.optimality)},
          {"evaluations", s.evaluations},
          {"wall_time", s.wall_time_s},
          {"variables", vars},
          {"fixed", fixed},
          {"constraints", cons},
          {"history", history},
          {"history_evaluations", s.history.size()},
          {"starts", StartsJson(a.starts)},
          {"start_spread", a.starts.empty() ? nlohmann::json(nullptr) : nlohmann::json(StartSpread(a.starts))},
          {"problem",
           {{"base", a.spec.base_path},
            {"requirements",
             {{"climb_margin", req.climb_margin_m}, {"accel_limit", req.accel_limit_mps2},
              {"brake_limit", req.brake_limit_mps2}, {"rail_length", req.rail_length_m}, {"traction", req.traction}}},
            {"solver",
             {{"strategy", ToString(a.spec.strategy)},
              {"backend", o.backend == optimize::Backend::kNlopt ? "nlopt" : "ipopt"}, {"algorithm", o.algorithm},
              {"local_algorithm", o.local_algorithm}, {"polish", o.polish},
              {"synthesis_polish", ToString(a.spec.synthesis.polish)}, {"max_evaluations", o.max_evaluations},
              {"max_time", o.max_time_s}, {"starts", o.starts}, {"seed", o.seed}, {"threads", o.threads},
              {"confirm_with_mujoco", a.spec.confirm.required}}}}},
          {"scenario", ScenarioToJson(a.best)},
          {"scenario_toml", ScenarioToToml(a.best)},
          {"result", ResultToJson(a.result, a.best)},
          {"verification", BriefResult(a.verification)}};
}

namespace {

/// "optimality: VERDICT; active bounds ...; active constraints ...".
std::string OptimalityLine(const optimize::KktCheck& k) {
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("none") : s;
  };
  return fmt::format("optimality: {}; active bounds: {}; active constraints: {}\n", k.Verdict(), list(k.active_bounds),
                     list(k.active_constraints));
}

}  // namespace

std::string Answer::Report() const {
  // The summary's line with the objective in its unit (Summary::BriefReport
  // knows no units: it prints the minimised number alone).
  std::string out = fmt::format("{} - {}\n{}: ", ToString(spec.question), spec.name, optimize::ToString(summary.status));
  if (summary.x.empty()) {
    out += "no point evaluated";
  } else {
    out += fmt::format("{} {} at {} point", ToString(spec.objective),
                       ObjectiveText(spec.objective, ShownObjective(spec.objective, summary.objective), spec.units),
                       summary.feasible ? "a feasible" : "an infeasible");
    for (size_t i = 0; i < summary.constraint_names.size() && i < summary.constraints.size(); ++i)
      if (summary.constraint_names[i] == summary.worst_constraint_name)
        out += fmt::format(" (worst constraint {} = {:.4g}, normalised)", summary.worst_constraint_name, summary.constraints[i]);
  }
  out += fmt::format("; {} evaluations, {} start{}, {:.3f} s wall. {}\n", summary.evaluations, summary.starts_completed,
                     summary.starts_completed == 1 ? "" : "s", summary.wall_time_s, summary.message);
  const auto free = spec.Space().free();
  out += "design:\n";
  for (size_t i = 0; i < free.size() && i < summary.x.size(); ++i) {
    const DesignParameter& p = free[i];
    const char* near = NearBound(summary.x[i], p);
    const Dimension dim = FindParameter(p.key)->dimension;
    // The SI value (what the JSON and a scenario file hold), and a length (or,
    // in pounds, a mass) also as the printed system reads it.
    const std::string shown =
        dim == Dimension::kLength                                     ? " (" + ShowLength(summary.x[i], spec.units) + ")"
        : dim == Dimension::kMass && spec.units == UnitSystem::kImperial ? " (" + ShowMass(summary.x[i], spec.units) + ")"
                                                                       : "";
    out += fmt::format("  {:22s} {:12.6g} {:6s}{} in [{:.4g}, {:.4g}]{}\n", p.key, summary.x[i], SiUnit(dim), shown, p.lower,
                       p.upper, near ? fmt::format("  (within {:.0f} % of its {} bound)", 100 * kNearBoundShare, near) : "");
  }
  out += fmt::format("simulation: {}; climb margin {}\n", ToString(result.outcome),
                     ShowLength(result.margins.climb_margin_m, spec.units, true));
  out += fmt::format("verification (tolerances / 100): {}; climb margin {} -> {}\n", ToString(verification.outcome),
                     ShowLength(verification.margins.climb_margin_m, spec.units, true),
                     rigid_verified ? "passed" : "NOT passed");
  out += MotorRequirementLine(verification);
  if (optimality) out += OptimalityLine(*optimality);
  if (mujoco) out += "second opinion " + SecondOpinionLine(*mujoco, spec.units) + "\n";
  else if (!spec.confirm.required) out += "MuJoCo (second opinion): not asked (solver.confirm_with_mujoco = false)\n";
  if (spec.robust.enabled()) {
    const double p = spec.robust.success_probability;
    out += fmt::format("P(climbed) required >= {:.3f} under {} (rigid model: a sampled climb counts with {}):\n",
                       p, spec.robust.uncertainty_from_file ? "the problem's [uncertainty] table" : "the default scatter",
                       spec.robust.counting.Describe(spec.units));
    if (robust)
      out += fmt::format("  rigid model {:.3f} ({} of {} fresh samples; 95 % interval {:.3f} .. {:.3f}) -> {}\n",
                         robust->probability, robust->climbed, robust->samples, robust->wilson95.first,
                         robust->wilson95.second, robust->probability >= p ? "meets it" : "does NOT meet it");
    else
      out += "  rigid model: not measured\n";
    if (robust_engine) {
      const auto w = robust_engine->engine_wilson95();
      out += fmt::format("  {} {:.3f} ({} of the first {}; 95 % interval {:.3f} .. {:.3f}) -> {} (lower bound >= {:.3f})\n",
                         robust_engine->engine, robust_engine->engine_probability(), robust_engine->engine_climbed(),
                         robust_engine->samples, w.first, w.second,
                         w.first >= p - spec.robust.engine_allowance ? "meets it" : "does NOT meet it",
                         p - spec.robust.engine_allowance);
    } else {
      out += spec.confirm.required ? "  MuJoCo: not measured\n" : "  MuJoCo: not asked (solver.confirm_with_mujoco = false)\n";
    }
  }
  if (!starts.empty()) {
    long verified_starts = 0;
    for (const StartOutcome& s : starts) verified_starts += s.verified ? 1 : 0;
    out += fmt::format("starts: {} (seeds {} to {}), {} verified; spread of the feasible answers {:.1f} % ((max - min) / median):\n",
                       starts.size(), starts.front().seed, starts.back().seed, verified_starts, 100 * StartSpread(starts));
    for (const StartOutcome& s : starts)
      out += fmt::format("  seed {:<4d} {:12s} {:14s} {} {:>14s}{}{}  {:.0f} s\n", s.seed, s.status,
                         s.verified ? "verified" : "not verified", ToString(spec.objective),
                         std::isfinite(s.objective) ? ObjectiveText(spec.objective, s.objective, spec.units) : "-",
                         std::isfinite(s.rigid_probability) ? fmt::format("  P rigid {:.3f}", s.rigid_probability) : "",
                         std::isfinite(s.engine_probability) ? fmt::format(" MuJoCo {:.3f}", s.engine_probability) : "",
                         s.wall_time_s);
  }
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
                      {"objective", a.summary.x.empty() ? nlohmann::json(nullptr)
                                                        : FiniteOrNull(ShownObjective(a.spec.objective, a.summary.objective))},
                      {"verdict", a.verdict},
                      {"frontier_note", a.frontier_note.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.frontier_note)},
                      {"answer", a.summary.x.empty() ? nlohmann::json(nullptr) : AnswerToJson(a)}});
  }
  const bool any = !answers.empty();
  return {{"kind", "sweep"},
          {"name", any ? answers.front().spec.name : std::string()},
          {"objective", any ? ToString(answers.front().spec.objective) : "?"},
          {"sweep", {{"key", sweep.key}, {"from", sweep.from}, {"to", sweep.to}, {"step", sweep.step}}},
          {"frontier", points}};
}

std::string SweepTable(const std::vector<Answer>& answers) {
  const UnitSystem u = answers.empty() ? UnitSystem::kSi : answers.front().spec.units;
  std::string out = fmt::format("{:>12s}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", fmt::format("step [{}]", LengthUnit(u)),
                                "objective", "feasible", "MuJoCo", "verified", "verdict");
  for (const Answer& a : answers) {
    const bool height = a.spec.objective == Objective::kSliderHeight;
    const std::string obj = a.summary.x.empty() ? "-"
                            : height ? ShowLength(a.summary.objective, u)
                                     : fmt::format("{:.3f} m/s^2", a.summary.objective);
    out += fmt::format("{:12.3f}  {:>14s}  {:>9s}  {:>16s}  {:>9s}  {}\n", LengthIn(a.spec.base.step.height_m, u), obj,
                       a.summary.feasible ? "yes" : "no", a.mujoco ? ToString(a.mujoco->outcome) : "-",
                       a.verified ? "yes" : "no", a.verdict);
  }
  for (const Answer& a : answers)
    if (!a.frontier_note.empty())
      out += fmt::format("  {:.3f} in: {}\n", a.spec.base.step.height_m / 0.0254, a.frontier_note);
  return out;
}

}  // namespace stepsynth::problems
