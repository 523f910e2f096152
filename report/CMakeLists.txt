# stepsynth_report: the self-contained HTML report writer (report_html.*) and
# the static SVG figures (svg_plot.*). The page's own JS/CSS (report/web/) and
# the vendored uPlot (report/vendor/uplot/) are compiled into the library as
# string constants by embed_assets.cmake, regenerated when any of them changes:
# the build needs no network and no npm.
set(STEPSYNTH_REPORT_ASSETS
  "kTemplateHtml=${CMAKE_CURRENT_SOURCE_DIR}/web/template.html"
  "kStyleCss=${CMAKE_CURRENT_SOURCE_DIR}/web/style.css"
  "kFormatJs=${CMAKE_CURRENT_SOURCE_DIR}/web/format.js"
  "kAnimationJs=${CMAKE_CURRENT_SOURCE_DIR}/web/animation.js"
  "kPlotsJs=${CMAKE_CURRENT_SOURCE_DIR}/web/plots.js"
  "kCompareJs=${CMAKE_CURRENT_SOURCE_DIR}/web/compare.js"
  "kAppJs=${CMAKE_CURRENT_SOURCE_DIR}/web/app.js"
  "kUplotJs=${CMAKE_CURRENT_SOURCE_DIR}/vendor/uplot/uPlot.iife.min.js"
  "kUplotCss=${CMAKE_CURRENT_SOURCE_DIR}/vendor/uplot/uPlot.min.css"
)
set(asset_files "")
foreach(entry ${STEPSYNTH_REPORT_ASSETS})
  string(REGEX REPLACE "^[^=]*=" "" file "${entry}")
  list(APPEND asset_files "${file}")
endforeach()
string(REPLACE ";" "|" assets_arg "${STEPSYNTH_REPORT_ASSETS}")
set(assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp")
add_custom_command(
  OUTPUT "${assets_cpp}"
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${assets_arg}" "-DOUT=${assets_cpp}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${asset_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding the report's web assets"
  VERBATIM)

add_library(stepsynth_report
  report_html.cpp
  svg_plot.cpp
  design_drawing.cpp
  "${assets_cpp}"
)
target_link_libraries(stepsynth_report PUBLIC stepsynth_core)
stepsynth_precompile_library(stepsynth_report <Eigen/Dense>)
stepsynth_unity(stepsynth_report)
