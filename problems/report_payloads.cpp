#include "problems/report_payloads.hpp"

#include <fmt/format.h>

#include "core/sim/result_io.hpp"

namespace stepsynth::problems {

nlohmann::json OptimiseReportPayload(const Answer& a) {
  nlohmann::json answer = AnswerToJson(a);
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : answer["history"])
    history.push_back({{"evaluation", h["evaluation"]}, {"objective", h["objective"]},
                       {"worst_constraint", h["worst_constraint"]},
                       {"best_objective", h["best_objective"]},
                       {"best_worst_constraint", h["best_worst_constraint"]},
                       {"feasible", h["worst_constraint"].is_number() && h["worst_constraint"].get<double>() >= 0}});
  nlohmann::json result = answer["result"];
  result["label"] = a.best.name;
  result["requirements"] = {{"climb_margin", a.spec.requirements.climb_margin_m}};
  return {{"kind", "optimise"},
          {"title", fmt::format("{}: {}", ToString(a.spec.question), a.spec.name)},
          {"objective_name", ToString(a.spec.objective)},
          {"verified", a.verified},
          {"verdict", a.verdict},
          {"mujoco_check", answer["mujoco_check"]},
          {"success_probability", answer["success_probability"]},
          {"evaluations", answer["evaluations"]},
          {"history", history},
          {"designs", {{{"label", a.best.name}, {"result", result}, {"variables", answer["variables"]},
                        {"constraints", answer["constraints"]}}}}};
}

nlohmann::json SweepReportPayload(const std::vector<Answer>& answers, Objective objective, const std::string& name) {
  nlohmann::json frontier = nlohmann::json::array();
  for (const Answer& ans : answers) {
    nlohmann::json point = {{"step_height", ans.spec.base.step.height_m}, {"label", ans.verdict}};
    const bool ok = ans.summary.feasible && !ans.summary.x.empty();
    const double value = ans.summary.objective;
    const bool height = objective == Objective::kSliderHeight;
    point["slider_height"] = ok && height ? nlohmann::json(value) : nlohmann::json(nullptr);
    point["peak_accel"] = ok && !height ? nlohmann::json(value) : nlohmann::json(nullptr);
    if (!ans.summary.x.empty()) point["result"] = ResultToJson(ans.result, ans.best);
    frontier.push_back(point);
  }
  return {{"kind", "sweep"}, {"title", "frontier: " + name}, {"frontier", frontier}};
}

nlohmann::json CompareReportPayload(const std::vector<ComparedDesign>& designs, const std::string& title) {
  nlohmann::json results = nlohmann::json::array(), robustness = nlohmann::json::array(),
                 gap_sweep = nlohmann::json::array();
  for (const ComparedDesign& d : designs) {
    nlohmann::json r = ResultToJson(d.result, d.scenario);
    r["label"] = d.name;
    results.push_back(r);
    if (d.robust)
      robustness.push_back({{"label", d.name}, {"slider_height", d.scenario.slider.height_m}, {"robust", RobustToJson(d.robust)}});
    if (d.gap_sweep)
      gap_sweep.push_back({{"label", d.name}, {"gap", d.scenario.step.gap_m}, {"sweep", GapSweepToJson(*d.gap_sweep)}});
  }
  nlohmann::json payload = {{"kind", "compare"}, {"title", title}, {"results", results}};
  if (!robustness.empty()) payload["robustness"] = robustness;
  if (!gap_sweep.empty()) payload["gap_sweep"] = gap_sweep;
  return payload;
}

}  // namespace stepsynth::problems
