#include "problems/report_payloads.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "problems/frontier_curves.hpp"

namespace stepsynth::problems {

namespace {

using nlohmann::json;

/// `j[key]`, or null when `j` is not an object or lacks it.
const json& At(const json& j, const char* key) {
  static const json kNull = nullptr;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

std::string StringAt(const json& j, const char* key, const std::string& fallback) {
  const json& v = At(j, key);
  return v.is_string() ? v.get<std::string>() : fallback;
}

bool IsAnswer(const json& j) { return j.contains("question") && j.contains("history") && j.contains("result"); }
bool IsSweep(const json& j) { return j.contains("sweep") && j.contains("frontier") && !j.contains("results"); }
bool IsCompare(const json& j) {
  return j.contains("designs") && j["designs"].is_array() && !j.contains("results") && !j.contains("history");
}

}  // namespace

json OptimiseReportPayload(const json& answer) {
  json history = json::array();
  for (const json& h : At(answer, "history")) {
    const json& worst = At(h, "worst_constraint");
    history.push_back({{"evaluation", At(h, "evaluation")}, {"objective", At(h, "objective")},
                       {"worst_constraint", worst}, {"best_objective", At(h, "best_objective")},
                       {"best_worst_constraint", At(h, "best_worst_constraint")},
                       {"feasible", worst.is_number() && worst.get<double>() >= 0}});
  }
  const std::string label = StringAt(At(answer, "scenario"), "name", "optimum");
  json result = At(answer, "result");
  if (result.is_object()) {
    result["label"] = label;
    result["requirements"] = {{"climb_margin", At(At(At(answer, "problem"), "requirements"), "climb_margin")}};
  }
  json design = {{"label", label}, {"variables", At(answer, "variables")}, {"constraints", At(answer, "constraints")}};
  if (result.is_object()) design["result"] = std::move(result);
  return {{"kind", "optimise"},
          {"title", fmt::format("{}: {}", StringAt(answer, "question", "optimise"), StringAt(answer, "name", ""))},
          {"objective_name", StringAt(At(answer, "objective"), "kind", "objective")},
          {"verified", At(answer, "verified")},
          {"verdict", At(answer, "verdict")},
          {"mujoco_check", At(answer, "mujoco_check")},
          {"success_probability", At(answer, "success_probability")},
          {"optimality", At(answer, "optimality")},
          {"evaluations", At(answer, "evaluations")},
          {"history", history},
          {"designs", json::array({design})}};
}

json SweepReportPayload(const json& sweep) {
  const std::string objective = StringAt(sweep, "objective", "");
  json frontier = json::array();
  for (const json& pt : At(sweep, "frontier")) {
    json point = {{"step_height", At(pt, "step_height")}, {"label", At(pt, "verdict")},
                  {"verified", At(pt, "verified")}, {"mujoco_confirmed", At(pt, "mujoco_confirmed")}};
    const json& answer = At(pt, "answer");
    const json& value = At(pt, "objective");
    const bool ok = At(pt, "feasible") == true && !answer.is_null() && value.is_number();
    point["slider_height"] = ok && objective == "slider_height" ? value : json(nullptr);
    point["peak_accel"] = ok && objective != "slider_height" ? value : json(nullptr);
    if (answer.is_object() && answer.contains("result")) point["result"] = answer["result"];
    frontier.push_back(std::move(point));
  }
  return {{"kind", "sweep"}, {"title", "frontier: " + StringAt(sweep, "name", "")}, {"frontier", frontier}};
}

json CompareReportPayload(const json& compare, const std::string& title) {
  json results = json::array(), robustness = json::array(), gap_sweep = json::array();
  for (const json& d : At(compare, "designs")) {
    const std::string name = StringAt(d, "name", "design");
    json r = At(d, "result");
    if (r.is_object()) {
      r["label"] = name;
      r["mujoco_check"] = At(d, "mujoco_check");  // MuJoCo's opinion of a climb, shown on its card
      results.push_back(std::move(r));
    }
    if (At(d, "robust").is_object())
      robustness.push_back({{"label", name}, {"slider_height", At(d, "slider_height")}, {"robust", d["robust"]}});
    if (At(d, "gap_sweep").is_object())
      gap_sweep.push_back({{"label", name}, {"gap", At(At(At(At(d, "result"), "scenario"), "step"), "gap")},
                           {"sweep", d["gap_sweep"]}});
  }
  json payload = {{"kind", "compare"}, {"title", title}, {"results", results}};
  if (!robustness.empty()) payload["robustness"] = robustness;
  if (!gap_sweep.empty()) payload["gap_sweep"] = gap_sweep;
  return payload;
}

json ReportPayloadOf(const json& written, const std::string& source) {
  if (!written.is_object()) return written;  // report_html.hpp says what is wrong with it
  const std::string kind = StringAt(written, "kind", "");
  if ((kind == "optimise" || kind.empty()) && IsAnswer(written)) return OptimiseReportPayload(written);
  if ((kind == "sweep" || kind.empty()) && IsSweep(written)) return SweepReportPayload(written);
  if ((kind == "compare" || kind.empty()) && IsCompare(written)) return CompareReportPayload(written, "compare: " + source);
  return written;
}

json ReportPayloadOfFiles(const std::vector<std::pair<std::string, json>>& files) {
  if (files.empty()) throw std::invalid_argument("no file to report");
  if (files.size() == 1) return ReportPayloadOf(files[0].second, files[0].first);
  return FrontierCurvesPayload(files);  // refuses a file that is not a sweep, naming it
}

}  // namespace stepsynth::problems
