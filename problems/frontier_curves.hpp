// Several sweeps as one frontier figure (issue 25: one curve per acceleration
// limit): `stepsynth plot SWEEP.json SWEEP.json ... --svg DIR` draws them as
// one frontier.svg (report/svg_plot.cpp), each sweep a labelled curve.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace stepsynth::problems {

/// The label of one sweep's curve, from the requirements its answers echo
/// (AnswerToJson: problem.requirements): "0.5 g" (accel_limit in standard
/// gravities, 3 significant digits), "accel 0.5 g, brake 0.7 g" when the two
/// limits differ, ", no slider" appended for a `--no-slider` sweep. A sweep
/// whose points hold no answer is labelled by its name.
std::string FrontierCurveLabel(const nlohmann::json& sweep);

/// A report payload of kind "sweep" with one curve per sweep JSON
/// (SweepToJson: `optimise --sweep --json` or `merge --json`), given as
/// (file name, contents) in the order drawn:
///   {"kind": "sweep", "title", "objective": "slider_height" | "peak_accel",
///    "curves": [{"label", "source": file name, "frontier": [the points of
///    SweepReportPayload, with "verified", "mujoco_confirmed" and "feasible"]},
///    ...]}.
/// `stepsynth plot` draws it as one frontier.svg, `stepsynth report` as one
/// page (report/report_html.hpp, kind "sweep" with "curves").
/// Two curves of the same label get their file names appended. Throws
/// std::invalid_argument naming the file (and its "kind", when it has one) for
/// a JSON that is not a sweep, and
/// naming the files of both questions when the sweeps ask different ones
/// (lowest slider against least acceleration: one figure has one y axis).
nlohmann::json FrontierCurvesPayload(const std::vector<std::pair<std::string, nlohmann::json>>& sweeps);

}  // namespace stepsynth::problems
