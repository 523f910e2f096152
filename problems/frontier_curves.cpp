#include "problems/frontier_curves.hpp"

#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "io/units.hpp"
#include "problems/report_payloads.hpp"

namespace stepsynth::problems {

namespace {

using nlohmann::json;

bool IsSweepJson(const json& j) {
  return j.is_object() && j.contains("sweep") && j.contains("frontier") && j["frontier"].is_array() &&
         !j.contains("results");
}

/// The requirements the first point with an answer echoes, or null.
const json* EchoedRequirements(const json& sweep) {
  for (const json& pt : sweep["frontier"]) {
    if (!pt.is_object() || !pt.contains("answer") || !pt["answer"].is_object()) continue;
    const json& answer = pt["answer"];
    if (answer.contains("problem") && answer["problem"].is_object() && answer["problem"].contains("requirements") &&
        answer["problem"]["requirements"].is_object())
      return &answer["problem"]["requirements"];
  }
  return nullptr;
}

std::string InG(double mps2) { return fmt::format("{:.3g} g", mps2 / kStandardGravity); }

}  // namespace

std::string FrontierCurveLabel(const json& sweep) {
  std::string label;
  const json* req = IsSweepJson(sweep) ? EchoedRequirements(sweep) : nullptr;
  if (req && req->contains("accel_limit") && (*req)["accel_limit"].is_number()) {
    const double accel = (*req)["accel_limit"].get<double>();
    const json& brake = req->contains("brake_limit") ? (*req)["brake_limit"] : json(nullptr);
    label = brake.is_number() && InG(brake.get<double>()) != InG(accel)
                ? fmt::format("accel {}, brake {}", InG(accel), InG(brake.get<double>()))
                : InG(accel);
  } else {
    label = sweep.is_object() && sweep.contains("name") && sweep["name"].is_string() ? sweep["name"].get<std::string>()
                                                                                      : std::string("sweep");
  }
  if (sweep.is_object() && sweep.value("no_slider", false)) label += ", no slider";
  return label;
}

json FrontierCurvesPayload(const std::vector<std::pair<std::string, json>>& sweeps) {
  if (sweeps.empty()) throw std::invalid_argument("no sweep to draw");
  std::string objective, objective_file;
  json curves = json::array();
  std::map<std::string, int> uses;
  for (const auto& [file, sweep] : sweeps) {
    if (!IsSweepJson(sweep)) {
      throw std::invalid_argument(fmt::format(
          "{}: not a sweep{} (the JSON of `optimise --sweep` or `merge`); several files are drawn together only as "
          "one frontier, each a sweep",
          file,
          sweep.is_object() && sweep.contains("kind") && sweep["kind"].is_string()
              ? fmt::format(" but of kind \"{}\"", sweep["kind"].get<std::string>())
              : std::string()));
    }
    const std::string asked = sweep.value("objective", std::string("?"));
    if (objective_file.empty()) {
      objective = asked;
      objective_file = file;
    } else if (asked != objective) {
      throw std::invalid_argument(fmt::format(
          "{} is a frontier of {} and {} of {}: one frontier figure draws one question (plot them apart)",
          objective_file, objective, file, asked));
    }
    const std::string label = FrontierCurveLabel(sweep);
    ++uses[label];
    json points = SweepReportPayload(sweep)["frontier"];
    for (std::size_t i = 0; i < points.size(); ++i) {  // the report's table of points shows it
      const json& written = sweep["frontier"][i];
      points[i]["feasible"] = written.is_object() && written.value("feasible", false) == true;
    }
    curves.push_back({{"label", label}, {"source", file}, {"frontier", std::move(points)}});
  }
  for (json& c : curves)
    if (uses[c["label"].get<std::string>()] > 1)
      c["label"] = fmt::format("{} ({})", c["label"].get<std::string>(), c["source"].get<std::string>());
  return {{"kind", "sweep"},
          {"title", fmt::format("frontier: the {} that climbs each step", objective == "slider_height" ? "lowest slider"
                                                                           : objective == "accel_squared"
                                                                               ? "least integral of a^2"
                                                                               : "least peak acceleration")},
          {"objective", objective},
          {"curves", curves}};
}

}  // namespace stepsynth::problems
