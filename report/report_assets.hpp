// The report page's assets, compiled in from report/web/ and
// report/vendor/uplot/ by report/embed_assets.cmake (see report/CMakeLists.txt).
#pragma once

#include <string_view>

namespace stepsynth::report_assets {

extern const std::string_view kTemplateHtml;  ///< web/template.html, with @@STYLE@@, @@SCRIPT@@, @@PAYLOAD@@, @@TITLE@@
extern const std::string_view kStyleCss;      ///< web/style.css
extern const std::string_view kFormatJs;      ///< web/format.js (units, number formatting)
extern const std::string_view kAnimationJs;   ///< web/animation.js (the climb, drawn on a canvas)
extern const std::string_view kPlotsJs;       ///< web/plots.js (uPlot charts, phases, events, cursor)
extern const std::string_view kCompareJs;     ///< web/compare.js (a compare payload's P(climbed) and start-gap tables)
extern const std::string_view kAppJs;         ///< web/app.js (the page for each payload kind)
extern const std::string_view kUplotJs;       ///< vendor/uplot/uPlot.iife.min.js (MIT)
extern const std::string_view kUplotCss;      ///< vendor/uplot/uPlot.min.css

}  // namespace stepsynth::report_assets
