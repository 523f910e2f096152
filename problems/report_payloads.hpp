// The report payloads (report/report_html.hpp: kind optimise, sweep, compare)
// of the design questions, built from the JSON their commands write, so that
// `--report` and `stepsynth report FILE.json` (any JSON stepsynth writes)
// draw the same page. cli/ only writes them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "problems/questions.hpp"

namespace stepsynth::problems {

/// kind "optimise" from an answer's JSON (AnswerToJson: `optimise --json`):
/// the convergence history and the optimum's result.
nlohmann::json OptimiseReportPayload(const nlohmann::json& answer);
/// kind "sweep" from SweepToJson (`optimise --sweep --json`): the frontier over the step height.
nlohmann::json SweepReportPayload(const nlohmann::json& sweep);
/// kind "compare" from CompareToJson (`compare --json`): the designs' results side by side.
nlohmann::json CompareReportPayload(const nlohmann::json& compare, const std::string& title);

/// The payload of any JSON stepsynth writes: an answer, a sweep or a
/// comparison becomes its report payload (above); a simulate result, a
/// robustness or merge summary, a crosscheck and a payload already made are
/// returned as they are (report_html.hpp reads them directly). Files without a
/// "kind" (written before it was added) are recognised by their keys.
/// `source` names the file in the title of a comparison.
nlohmann::json ReportPayloadOf(const nlohmann::json& written, const std::string& source);

/// The payload of `stepsynth report FILE.json...`, given (file name, contents)
/// in the order given: one file is ReportPayloadOf(contents, name); several
/// must all be sweeps (`optimise --sweep` or `merge` of a sweep) of one
/// question and become one frontier, a curve per file labelled by its
/// acceleration limit (problems/frontier_curves.hpp FrontierCurvesPayload).
/// Throws std::invalid_argument naming the file that is not a sweep (a
/// robustness summary among sweeps, say), or the files of two questions.
nlohmann::json ReportPayloadOfFiles(const std::vector<std::pair<std::string, nlohmann::json>>& files);

}  // namespace stepsynth::problems
