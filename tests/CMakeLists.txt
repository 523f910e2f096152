# One GoogleTest executable per *_test.cpp, mirroring the source tree
# (tests/core/sim/x_test.cpp tests core/sim/x.*). Each links only the library
# of the directory it tests (stepsynth_library_for below); tests that run the
# command-line program read its path from STEPSYNTH_CLI.
include(GoogleTest)

# The library a test directory tests (its path under tests/).
function(stepsynth_library_for rel out)
  if(rel MATCHES "^core/")
    set(lib stepsynth_core)
  elseif(rel MATCHES "^io/")
    set(lib stepsynth_io)
  elseif(rel MATCHES "^optimize/")
    set(lib stepsynth_optimize)
  elseif(rel MATCHES "^problems/")
    set(lib stepsynth_problems)
  elseif(rel MATCHES "^robust/")
    set(lib stepsynth_robust)
  elseif(rel MATCHES "^mujoco/")
    set(lib stepsynth_mujoco)
  elseif(rel MATCHES "^commands/")
    set(lib stepsynth_commands)
  elseif(rel MATCHES "^report/")
    set(lib stepsynth_report)
  elseif(rel MATCHES "^apps/")
    set(lib stepsynth_validation)
  elseif(rel MATCHES "^fuzz/")
    set(lib stepsynth_fuzz_entry)
  elseif(rel MATCHES "^cli/")
    # The CLI is tested end to end through the program; the tests read
    # scenarios and results with the core.
    set(lib stepsynth_core)
  else()
    message(FATAL_ERROR "tests/${rel}: no library is mapped to this directory (tests/CMakeLists.txt)")
  endif()
  set(${out} ${lib} PARENT_SCOPE)
endfunction()

# With STEPSYNTH_UNITY_BUILD (CMakeLists.txt) the tests of one directory of
# tests/ are one executable, <directory>_tests (tests/core/** -> core_tests),
# compiled in unity batches: the same tests under the same names, each still
# run alone by ctest (gtest_discover_tests), for a seventh of the links and
# the shared headers parsed once per batch. A test source that cannot join a
# batch (a helper's name in its anonymous namespace is another's) is listed in
# STEPSYNTH_TESTS_ALONE below. report_payloads_test, the one test that links a
# second library of ours (below), stays an executable of its own, so that no
# other test of problems/ can lean on report/. Without STEPSYNTH_UNITY_BUILD,
# one executable per *_test.cpp.
file(GLOB_RECURSE STEPSYNTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(STEPSYNTH_TEST_EXECUTABLES "")
foreach(src ${STEPSYNTH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  stepsynth_library_for(${rel} lib)
  if(STEPSYNTH_UNITY_BUILD AND NOT name STREQUAL "report_payloads_test")
    string(REGEX REPLACE "/.*" "" dir ${rel})
    set(exe ${dir}_tests)
  else()
    set(exe ${name})
  endif()
  # The executable that holds the test source `name` (for the links below).
  set(STEPSYNTH_EXECUTABLE_OF_${name} ${exe})
  if(NOT exe IN_LIST STEPSYNTH_TEST_EXECUTABLES)
    list(APPEND STEPSYNTH_TEST_EXECUTABLES ${exe})
    set(STEPSYNTH_LIBRARY_OF_${exe} ${lib})
    list(APPEND STEPSYNTH_TESTS_OF_${lib} ${exe})
    list(APPEND STEPSYNTH_TEST_LIBRARIES ${lib})
  endif()
  list(APPEND STEPSYNTH_SOURCES_OF_${exe} ${src})
endforeach()

foreach(exe ${STEPSYNTH_TEST_EXECUTABLES})
  set(lib ${STEPSYNTH_LIBRARY_OF_${exe}})
  add_executable(${exe} ${STEPSYNTH_SOURCES_OF_${exe}})
  target_link_libraries(${exe} PRIVATE ${lib} GTest::gtest_main)
  # A test's own code (GoogleTest's macros, set-ups) does little of the work:
  # the libraries it tests do, at the build type's level. -O1 compiles the
  # tests' sources in 0.86 of -O3's CPU time (seven of them measured,
  # 2026-12-25); all tests take the same level, so they still share one
  # precompiled header per library.
  target_compile_options(${exe} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(${exe} PRIVATE
    STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEPSYNTH_CLI="$<TARGET_FILE:stepsynth>")
  foreach(src ${STEPSYNTH_SOURCES_OF_${exe}})
    file(READ ${src} test_text)
    if(test_text MATCHES "STEPSYNTH_CLI")
      add_dependencies(${exe} stepsynth)
      break()
    endif()
  endforeach()
  if(STEPSYNTH_UNITY_BUILD)
    set_target_properties(${exe} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${STEPSYNTH_UNITY_BATCH})
  endif()
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Test sources compiled alone in a unity build, each with the names it shares
# with another test source of its directory.
set(STEPSYNTH_TESTS_ALONE
  cli/cli_test.cpp
  cli/output_paths_test.cpp
  core/integrator_physics_test.cpp
  core/model/corner_contact_test.cpp
  core/model/drivetrain_test.cpp
  core/model/foot_contact_test.cpp
  core/model/impact_test.cpp
  core/model/inclined_rail_test.cpp
  core/model/tyre_slip_test.cpp
  core/scenario/scenario_schema_test.cpp
  core/scenario/scenario_test.cpp
  core/scenario/scenario_toml_test.cpp
  core/sensitivity/replay_grid_test.cpp
  core/sensitivity/variational_segment_test.cpp
  core/sim/hybrid_simulator_test.cpp
  core/sim/result_test.cpp
  core/sim/rigid_foot_resets_test.cpp
  core/sim/rigid_guards_test.cpp
  core/sim/rigid_motor_resets_test.cpp
  core/sim/rigid_run_test.cpp
  core/sim/rigid_triggers_test.cpp
  core/sim/rk54_integrator_test.cpp
  core/thesis/thesis_model_test.cpp
  mujoco/mujoco_run_test.cpp
  problems/compare_gap_sweep_test.cpp
  problems/frontier_curves_test.cpp
  problems/multi_start_test.cpp
  problems/questions_test.cpp
  problems/report_payloads_test.cpp
  problems/robust_requirement_test.cpp
  problems/robust_synthesis_test.cpp
  problems/sweep_shards_test.cpp
  problems/synthesis_test.cpp
  problems/tallest_step_test.cpp
  report/svg_plot_test.cpp
  robust/uncertainty_test.cpp
  robust/uncertainty_trigger_test.cpp
)
if(STEPSYNTH_UNITY_BUILD AND STEPSYNTH_TESTS_ALONE)
  list(TRANSFORM STEPSYNTH_TESTS_ALONE PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  set_source_files_properties(${STEPSYNTH_TESTS_ALONE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()

# The design questions' payloads are checked rendered too (the size of the
# page of a 100,000-evaluation answer, issue 27): the one test that joins
# problems/ and report/.
target_link_libraries(${STEPSYNTH_EXECUTABLE_OF_report_payloads_test} PRIVATE stepsynth_report)

# Robustness: two shards through GNU parallel, merged, equal one run byte for byte.
add_test(NAME robustness_shard_merge_parallel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robust/shard_merge_parallel.sh $<TARGET_FILE:stepsynth>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/robust_shard_merge)
set_tests_properties(robustness_shard_merge_parallel PROPERTIES TIMEOUT 600)

# Sweeps: shards chained and through GNU parallel, merged, against one sweep (issue 25).
add_test(NAME sweep_shard_merge_parallel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/problems/sweep_shard_merge_parallel.sh $<TARGET_FILE:stepsynth>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_shard_merge)
set_tests_properties(sweep_shard_merge_parallel PROPERTIES TIMEOUT 600)

# The report's end-to-end test in headless Chromium.
add_subdirectory(browser)

# The tests of the Ipopt adapters' own pieces include Ipopt's headers, which
# need its compile definitions (-DHAVE_CSTDDEF); stepsynth_optimize links Ipopt privately.
target_link_libraries(${STEPSYNTH_EXECUTABLE_OF_ipopt_application_test} PRIVATE PkgConfig::IPOPT)
target_link_libraries(${STEPSYNTH_EXECUTABLE_OF_ipopt_tnlp_test} PRIVATE PkgConfig::IPOPT)

# Precompiled headers (STEPSYNTH_PRECOMPILE_HEADERS, CMakeLists.txt): the tests
# of one library share its first test's, since their flags and definitions are
# the same; the three tests above that link more than their library (other
# definitions) parse the headers themselves. In a unity build each library's
# tests are one executable, with its own set.
if(STEPSYNTH_PRECOMPILE_HEADERS)
  set(own_flags report_payloads_test ipopt_application_test ipopt_tnlp_test)
  if(STEPSYNTH_UNITY_BUILD)
    set(own_flags report_payloads_test)
  endif()
  list(REMOVE_DUPLICATES STEPSYNTH_TEST_LIBRARIES)
  foreach(lib ${STEPSYNTH_TEST_LIBRARIES})
    set(owner "")
    foreach(name ${STEPSYNTH_TESTS_OF_${lib}})
      if(name IN_LIST own_flags)
        continue()
      elseif(owner STREQUAL "")
        set(owner ${name})
        # Only what the library's own link brings: optimize/ has neither
        # toml++'s definitions nor Eigen's path, io/ no Eigen.
        if(lib STREQUAL "stepsynth_optimize")
          set(extra "")
        elseif(lib STREQUAL "stepsynth_io")
          set(extra <toml++/toml.h>)
        else()
          set(extra <toml++/toml.h> <Eigen/Dense>)
        endif()
        target_precompile_headers(${name} PRIVATE ${STEPSYNTH_PCH_HEADERS} <gtest/gtest.h> ${extra})
      else()
        target_precompile_headers(${name} REUSE_FROM ${owner})
      endif()
    endforeach()
  endforeach()
endif()
