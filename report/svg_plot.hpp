// Static figures for documents: line plots as standalone SVG text, with no
// dependency (`stepsynth plot RESULT.json --svg DIR`, cli/plot_command.cpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace stepsynth {

struct SvgSeries {
  std::string label;
  std::vector<double> x, y;  ///< equal length; a non-finite y breaks the line
  bool points = false;       ///< draw markers (and a line through them)
  bool right_axis = false;   ///< use the plot's second y axis
  std::vector<bool> hollow;  ///< with `points`: per point, an open marker (empty: every marker filled)
};

/// A shaded interval of x (a contact phase), labelled in the legend by name.
struct SvgSpan {
  double x0 = 0.0, x1 = 0.0;
  std::string name;
};

struct SvgPlot {
  std::string title, x_label, y_label, y2_label;  ///< y2_label: the right axis, if any series uses it
  std::vector<SvgSeries> series;
  std::vector<SvgSpan> spans;     ///< phase shading
  std::vector<double> markers;    ///< vertical dashed lines (events)
  std::string hollow_note;        ///< the legend's entry for open markers (empty: none)
  double width = 720, height = 360;
};

/// The plot as a standalone SVG document.
std::string RenderSvgPlot(const SvgPlot& plot);

/// A horizontal bar chart: one labelled bar per entry, from a zero line (a
/// negative value to its left), its value written beside it.
struct SvgBars {
  std::string title, value_label;                 ///< value_label: what the bars measure, with its unit
  std::vector<std::pair<std::string, double>> bars;  ///< (label, value); a non-finite value draws no bar
  double width = 720;
};

/// The chart as a standalone SVG document (its height grows with the bars).
std::string RenderSvgBars(const SvgBars& chart);

/// The figures of a report payload (report_html.hpp; any JSON stepsynth
/// writes through problems/report_payloads.hpp ReportPayloadOf), as (file
/// name, SVG text): theta.svg and delta.svg for a result, a compare payload
/// (overlaid) or an optimisation's designs; frontier.svg for a sweep (for a
/// payload of "curves", problems/frontier_curves.hpp: one labelled curve per
/// sweep of its question against the step height, a point not verified or
/// not confirmed by MuJoCo an open circle, a curve with no feasible point
/// labelled "LABEL: none found");
/// convergence.svg (best so far against evaluations) for an optimisation;
/// outcomes.svg (samples per outcome) and sensitivity.svg (rank correlation
/// of each scattered input with the climb margin) for a robustness or merge
/// summary; theta.svg and delta.svg of MuJoCo's run, the rigid model's event
/// times marked, for a crosscheck; sensitivity_<margin>.svg (each key's
/// d margin / d key x range) for each margin with a gradient of a
/// sensitivities JSON; reliability.svg (each input's alpha at FORM's design
/// point) for a reliability JSON. Throws std::invalid_argument for a payload
/// of none of these forms.
std::vector<std::pair<std::string, std::string>> ResultFigures(const nlohmann::json& payload);

}  // namespace stepsynth
