# One GoogleTest executable per *_test.cpp, mirroring the source tree
# (tests/core/x_test.cpp tests core/x.*). Each is registered with ctest.
include(GoogleTest)
file(GLOB_RECURSE STEPSYNTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${STEPSYNTH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE stepsynth_core stepsynth_optimize stepsynth_problems GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEPSYNTH_CLI="$<TARGET_FILE:stepsynth>")
  add_dependencies(${name} stepsynth)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The report writer's tests link stepsynth_report; the headless-Chromium test.
add_subdirectory(report)
add_subdirectory(fuzz)
add_subdirectory(browser)
