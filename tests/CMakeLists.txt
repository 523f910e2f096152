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

file(GLOB_RECURSE STEPSYNTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${STEPSYNTH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  stepsynth_library_for(${rel} lib)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main)
  # A test's own code (GoogleTest's macros, set-ups) does little of the work:
  # the libraries it tests do, at the build type's level. -O1 compiles the
  # tests' sources in 0.86 of -O3's CPU time (seven of them measured,
  # 2026-12-25); all tests take the same level, so they still share one
  # precompiled header per library.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(${name} PRIVATE
    STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEPSYNTH_CLI="$<TARGET_FILE:stepsynth>")
  file(READ ${src} test_text)
  if(test_text MATCHES "STEPSYNTH_CLI")
    add_dependencies(${name} stepsynth)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  list(APPEND STEPSYNTH_TESTS_OF_${lib} ${name})
  list(APPEND STEPSYNTH_TEST_LIBRARIES ${lib})
endforeach()

# The design questions' payloads are checked rendered too (the size of the
# page of a 100,000-evaluation answer, issue 27): the one test that joins
# problems/ and report/.
target_link_libraries(report_payloads_test PRIVATE stepsynth_report)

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
target_link_libraries(ipopt_application_test PRIVATE PkgConfig::IPOPT)
target_link_libraries(ipopt_tnlp_test PRIVATE PkgConfig::IPOPT)

# Precompiled headers (STEPSYNTH_PRECOMPILE_HEADERS, CMakeLists.txt): the tests
# of one library share its first test's, since their flags and definitions are
# the same; the three tests above that link more than their library (other
# definitions) parse the headers themselves.
if(STEPSYNTH_PRECOMPILE_HEADERS)
  set(own_flags report_payloads_test ipopt_application_test ipopt_tnlp_test)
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
