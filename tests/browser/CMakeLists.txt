# The headless-Chromium end-to-end test of the HTML reports (report_e2e.mjs),
# registered only when Node.js and Chromium are found. It needs playwright-core
# from `npm ci` in this directory (scripts/install-deps.sh runs it); without it
# the test reports itself skipped (exit code 77).
find_program(STEPSYNTH_NODE node)
find_program(STEPSYNTH_CHROMIUM NAMES chromium chromium-browser PATHS /usr/bin)
if(STEPSYNTH_NODE AND STEPSYNTH_CHROMIUM)
  add_test(NAME browser_report_e2e
    COMMAND ${STEPSYNTH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_e2e.mjs
            --stepsynth $<TARGET_FILE:stepsynth>
            --examples ${PROJECT_SOURCE_DIR}/examples
            --out ${CMAKE_CURRENT_BINARY_DIR}/out
            --chromium ${STEPSYNTH_CHROMIUM}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(browser_report_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  message(STATUS "browser e2e test: node ${STEPSYNTH_NODE}, chromium ${STEPSYNTH_CHROMIUM}; screenshots in ${CMAKE_CURRENT_BINARY_DIR}/out")
else()
  message(STATUS "browser e2e test not registered: node or chromium not found")
endif()
