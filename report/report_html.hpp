// Self-contained HTML reports: one file holding the page (report/web/), the
// plotting library (uPlot, vendored in report/vendor/uplot/) and the data, with
// no network request. Every stepsynth command that writes `--report FILE.html`
// builds a payload (a JSON value, below) and calls WriteReportHtml.
//
// PAYLOAD SCHEMA. SI units everywhere (m, s, kg, N, rad), as in the result JSON.
// A "result" is a ResultToJson object (core/sim/result_io.hpp: outcome, message,
// end_time, margins, peaks, events, solver, scenario, trajectory,
// stepsynth_version), to which a producer may add
//   "label":        string, the design's name in legends (default: scenario.name),
//   "requirements": {margin name: required value}, e.g. {"climb_margin": 0.005};
//                   a margin is shown green when >= its requirement, red when
//                   below. Missing requirements are 0 (margins are negative
//                   when violated).
// Top level, every kind:
//   "kind":         "simulate" | "compare" | "sweep" | "optimise" | "robustness" | "crosscheck" |
//                   "sensitivities" (required),
//   "title":        string (optional; default from the kind and scenario name),
//   "requirements": as above, the default for every result of the payload.
// kind "simulate": the result's own keys at the top level, i.e.
//   ResultToJson(result, scenario) plus "kind": "simulate". A payload without a
//   "kind" but with an "outcome" (a plain result file) is read as "simulate".
//   A result may hold "mujoco_check" (problems/confirmation.hpp
//   SecondOpinionToJson: {"engine", "outcome", "confirmed", "margins", ...} or
//   null): MuJoCo's opinion, shown on the result's card beside its verdict.
// Every result's card, animation and plots come first; its parameter table
// follows collapsed, without the keys of the model family it did not run
// (thesis.* for a rigid run) and without keys whose value is null.
// kind "compare":  "results": [result, ...] (at least one). Plots overlay the
//   designs; the animations run side by side on one clock. Optional
//   "robustness": [{"label": string, "slider_height": m, "robust":
//   {"probability", "wilson95": [lo, hi], "samples", "climbed", "invalid"}}, ...]
//   (problems/compare_robustness.hpp) adds a table of P(climbed) per design.
//   Optional "gap_sweep": [{"label": string, "gap": m (the design's own start
//   gap), "sweep": {"gaps": [m, ...], "outcomes": [outcome name per gap],
//   "climbs": [[from, to], ...] (m), "widest": [from, to] or null, "climbed":
//   integer}}, ...] (problems/compare_gap_sweep.hpp) adds the start-gap ranges
//   that climb and a strip of the outcome at each gap, one row per design.
// kind "sweep":    "frontier": [point, ...] (at least one), a point being
//     {"step_height": m, "slider_height": m or null (lowest slider height that
//      climbs), "peak_accel": m/s^2 or null (least peak |drive acceleration|),
//      "label": string (optional), "result": result (optional: the climb of
//      that point; a point with one opens it when clicked), "verified": bool
//      and "mujoco_confirmed": bool or null (optional)}.
//   The page plots slider_height and peak_accel against step_height.
//   Several sweeps (problems/frontier_curves.hpp FrontierCurvesPayload) are
//   "curves": [{"label": string, "source": file name (optional), "frontier":
//   [point, ...] (at least one), a point also holding "feasible": bool
//   (optional)}, ...] (at least one) instead of "frontier", with
//   "objective": "slider_height" (the curves plot slider_height) or another
//   (they plot peak_accel). `stepsynth plot` draws them as one frontier.svg;
//   the page plots one series per curve (a point drawn open when not verified
//   or not confirmed by MuJoCo) and a table of each curve's points.
// kind "optimise": "history": [{"evaluation": integer, "objective": number or
//     null, "worst_constraint": number or null (the smallest constraint margin:
//     feasible when >= 0), "feasible": bool (optional)}, ...],
//   "objective_name": string (optional, default "objective"),
//   "designs": [{"label": string, "result": result (optional),
//     "variables": [{"name": string (a scenario key such as "slider.mass"),
//                    "unit": string, "initial": number, "value": number,
//                    "lower": number (optional), "upper": number (optional),
//                    "moved": bool (optional; default |value - initial| >
//                    1e-9 max(1, |initial|))}, ...],
//     "constraints": [{"name": string, "value": number (margin, >= 0 when
//                      satisfied), "unit": string (optional), "active": bool
//                      (optional; default |value| <= 1e-6)}, ...]}, ...].
//   Optional "verified": bool, "verdict": string, "mujoco_check": null or
//   {"outcome": string, "confirmed": bool, ...} (problems/confirmation.hpp):
//   shown as a line under the title.
//   The page shows the convergence history (objective and worst constraint per
//   evaluation) and, for the chosen design (the last by default), which
//   variables moved, which constraints are active, and its climb.
// kind "robustness": the summary of `stepsynth robustness` (robust/summary.hpp:
//   probability, wilson95, outcomes, margins, sensitivity, map, worst); the page
//   shows the probability, the outcome histogram, the margin quantiles, the
//   sensitivity ranking and the outcome map over two inputs.
// kind "crosscheck": the JSON of `stepsynth crosscheck --json`
//   (mujoco/crosscheck.hpp: "rigid" and "mujoco", each with outcome, message,
//   end_time, events, peaks, margins; "mujoco" also its trajectory); the page
//   shows both verdicts side by side and MuJoCo's pitch and speed. Embedded as
//   given (no result trajectories to thin).
// kind "sensitivities": the JSON of `stepsynth sensitivities --json`
//   (commands/sensitivity_run.hpp: "keys": [{"key", "value", "unit", "range"}],
//   "outputs": {NAME: {"value", "unit", "gradient": {KEY: d/dKEY or null},
//   "unknown", "note"}}, "event_sequence": [{"index", "name", "t"}], "outcome",
//   "warnings"); the page ranks, per margin, the keys by |d margin / d key| x
//   range (which key moves it most across its range) beside the derivative per
//   unit, and lists the event sequence the derivatives hold for.
//
// WHAT IS EMBEDDED (PrepareReportPayload): the payload as given, except that
// each result's trajectory is (1) thinned to at most
// ReportOptions::max_samples samples when longer (every phase change, the
// samples at event times and the first and last sample are always kept; the
// rest evenly), and (2) its columns other than t and phase are rounded to
// ReportOptions::digits significant digits (t, events, margins, peaks and the
// scenario stay exact). Each thinned result gets "report_samples":
// {"original": n, "embedded": m}, and each result whose scenario has the robot's
// geometry gets "drawing": its dimensioned SVG (report/design_drawing.hpp, in
// mm), shown beside its parameter table. Several results share a budget of
// ReportOptions::total_samples so that a sweep or an optimisation with many
// climbs stays small.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace stepsynth {

struct ReportOptions {
  std::size_t max_samples = 2500;     ///< per trajectory
  std::size_t total_samples = 12000;  ///< over all the payload's trajectories (at least 300 each)
  int digits = 6;                     ///< significant digits of the rounded columns; 0 = exact
};

/// The payload's kind, resolved as the page resolves it ("simulate" for a
/// plain result). Throws std::invalid_argument for an unknown or missing kind.
std::string ReportKind(const nlohmann::json& payload);

/// Checks the payload against the schema above (the parts the page needs) and
/// returns what the page embeds: kind resolved, trajectories thinned and
/// rounded. Throws std::invalid_argument naming the offending key.
nlohmann::json PrepareReportPayload(const nlohmann::json& payload, const ReportOptions& options = {});

/// The thinning alone: the indices kept out of a trajectory of `t.size()`
/// samples (sorted, unique) for at most `max_samples`.
std::vector<std::size_t> ThinTrajectoryIndices(const nlohmann::json& trajectory,
                                               const nlohmann::json& events,
                                               std::size_t max_samples);

/// The whole HTML page for a payload (PrepareReportPayload applied).
std::string RenderReportHtml(const nlohmann::json& payload, const ReportOptions& options = {});

/// RenderReportHtml written atomically (io/atomic_file.hpp), creating the
/// parent directory if needed.
void WriteReportHtml(const std::filesystem::path& path, const nlohmann::json& payload,
                     const ReportOptions& options = {});

/// The payload a rendered page embeds, parsed back (for tests and tools).
/// Throws std::invalid_argument if `html` holds none.
nlohmann::json ExtractReportPayload(std::string_view html);

}  // namespace stepsynth
