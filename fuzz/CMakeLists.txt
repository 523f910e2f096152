# The readers of hostile input as one library (entry_points.*), which the
# corpus replay test (tests/fuzz/) links in every build; and, with
# -DSTEPSYNTH_BUILD_FUZZ=ON (clang only: fuzz/run.sh configures it in
# build-fuzz/), one libFuzzer binary per reader: fuzz_scenario, fuzz_problem,
# fuzz_designs, fuzz_payload, fuzz_merge, fuzz_mjcf.
add_library(stepsynth_fuzz_entry STATIC entry_points.cpp)
target_link_libraries(stepsynth_fuzz_entry PUBLIC stepsynth_problems stepsynth_report stepsynth_mujoco)
target_compile_definitions(stepsynth_fuzz_entry PRIVATE STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(STEPSYNTH_BUILD_FUZZ)
  foreach(target scenario problem designs payload merge mjcf)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE STEPSYNTH_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE stepsynth_fuzz_entry)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
