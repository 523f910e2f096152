// The report payloads (report/report_html.hpp: kind optimise, sweep, compare)
// of the design questions, built from their answers. cli/ only writes them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "problems/questions.hpp"

namespace stepsynth::problems {

/// kind "optimise": the convergence history and the optimum's result.
nlohmann::json OptimiseReportPayload(const Answer& answer);
/// kind "sweep": the frontier over the step height (`name`: the problem's name).
nlohmann::json SweepReportPayload(const std::vector<Answer>& answers, Objective objective, const std::string& name);
/// kind "compare": the designs' results side by side (`title`: what is compared).
nlohmann::json CompareReportPayload(const std::vector<ComparedDesign>& designs, const std::string& title);

}  // namespace stepsynth::problems
