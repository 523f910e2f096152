# One GoogleTest executable per *_test.cpp, mirroring the source tree
# (tests/core/x_test.cpp tests core/x.*). Each is registered with ctest.
include(GoogleTest)
file(GLOB_RECURSE STEPSYNTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${STEPSYNTH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE stepsynth_core stepsynth_optimize stepsynth_problems stepsynth_robust GTest::gtest_main)
  if(name STREQUAL "thesis_validation_test")
    target_link_libraries(${name} PRIVATE stepsynth_validation)
  endif()
  target_compile_definitions(${name} PRIVATE
    STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEPSYNTH_CLI="$<TARGET_FILE:stepsynth>")
  add_dependencies(${name} stepsynth)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Robustness: two shards through GNU parallel, merged, equal one run byte for byte.
add_test(NAME robustness_shard_merge_parallel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robust/shard_merge_parallel.sh $<TARGET_FILE:stepsynth>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/robust_shard_merge)
set_tests_properties(robustness_shard_merge_parallel PROPERTIES TIMEOUT 600)

# The report writer's tests link stepsynth_report; the headless-Chromium test.
add_subdirectory(report)
add_subdirectory(browser)
