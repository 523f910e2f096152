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
  double width = 720, height = 360;
};

/// The plot as a standalone SVG document.
std::string RenderSvgPlot(const SvgPlot& plot);

/// The figures of a result file or report payload (report_html.hpp), as
/// (file name, SVG text): theta.svg and delta.svg for a result, a compare
/// payload (overlaid) or an optimisation's designs; frontier.svg for a sweep;
/// convergence.svg for an optimisation. Throws std::invalid_argument for a
/// payload of none of these forms.
std::vector<std::pair<std::string, std::string>> ResultFigures(const nlohmann::json& payload);

}  // namespace stepsynth
