cmake_minimum_required(VERSION 3.25)
project(stepsynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STEPSYNTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STEPSYNTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STEPSYNTH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(STEPSYNTH_BUILD_FUZZ "Build the libFuzzer targets (clang only; fuzz/run.sh)" OFF)
# The Python module `import stepsynth` (python/): ON by default when pybind11
# and Python's headers are found (python/CMakeLists.txt says where it is).
# Off in sanitizer builds: an instrumented extension cannot load into the
# uninstrumented Debian python3 without preloading the sanitizer runtime.
if(STEPSYNTH_SANITIZE OR STEPSYNTH_BUILD_FUZZ)
  set(STEPSYNTH_PYTHON_DEFAULT OFF)
else()
  set(STEPSYNTH_PYTHON_DEFAULT ON)
endif()
option(STEPSYNTH_BUILD_PYTHON "Build the Python module (pybind11; skipped with a message when not found)"
       ${STEPSYNTH_PYTHON_DEFAULT})
if(STEPSYNTH_BUILD_PYTHON)
  # The static libraries are linked into the module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_compile_options(-Wall -Wextra)
if(STEPSYNTH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STEPSYNTH_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STEPSYNTH_BUILD_FUZZ needs clang (libFuzzer): CXX=clang++; see fuzz/run.sh")
  endif()
  # Coverage for libFuzzer in every library; the fuzz binaries add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Precompiled headers: the standard and third-party headers nearly every test
# and command source includes (Eigen, fmt and nlohmann/json alone take 1.3-2.8 s
# each to parse) are parsed once per group of sources instead of once per
# source. Measured (2026-12-24, g++ 12, CPU time): a test source compiles in
# 0.63-0.66 of its time, a library source in 0.87-0.91, and a header set costs
# about 9.5 s to precompile. So the tests share one per library they test
# (tests/CMakeLists.txt: 12 sets for 134 sources) and the program's 15
# sources one; a library gets its own with clang only (below).
option(STEPSYNTH_PRECOMPILE_HEADERS "Precompile the common headers of the tests and the program" ON)
set(STEPSYNTH_PCH_HEADERS <algorithm> <cmath> <filesystem> <functional> <map> <memory> <optional>
    <sstream> <stdexcept> <string> <vector> <fmt/format.h> <nlohmann/json.hpp>)
# stepsynth_precompile(TARGET [HEADER...]): the common headers and these.
function(stepsynth_precompile target)
  if(STEPSYNTH_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${STEPSYNTH_PCH_HEADERS} ${ARGN})
  endif()
endfunction()
# The same for a library, with clang only: clang reads a precompiled set
# lazily (a test source compiles in 0.48-0.49 of its time with one, where
# g++ 12 needs 0.63-0.66), so there a set pays for a library's sources too
# (their own headers are 28 % of their time); with g++ it does not.
function(stepsynth_precompile_library target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    stepsynth_precompile(${target} ${ARGN})
  endif()
endfunction()

# Unity builds: each library's sources are compiled in batches of
# STEPSYNTH_UNITY_BATCH, one translation unit per batch, so the headers and
# templates they share are parsed and instantiated once per batch instead of
# once per source (CMake's UNITY_BUILD). A source that cannot join a batch (a
# name it shares with another source in an anonymous namespace) is marked
# SKIP_UNITY_BUILD_INCLUSION beside its library. OFF compiles one source at a
# time, the faster choice when editing and rebuilding one file.
option(STEPSYNTH_UNITY_BUILD "Compile the libraries' sources in batches (unity build)" ON)
set(STEPSYNTH_UNITY_BATCH 8 CACHE STRING "Sources per unity batch (STEPSYNTH_UNITY_BUILD)")
# stepsynth_unity(TARGET [SOURCE...]): TARGET in batches, each SOURCE on its own.
function(stepsynth_unity target)
  if(STEPSYNTH_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${STEPSYNTH_UNITY_BATCH})
    if(ARGN)
      set_source_files_properties(${ARGN} TARGET_DIRECTORY ${target} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Debian 12 ships two configs: cmake/nlopt (target NLopt::nlopt, the C
# library; <nlopt.hpp> is header-only over it) and cmake/nlopt_cxx
# (NLopt::nlopt_cxx, the build with the C++ algorithms). Either serves.
find_package(NLopt 2.7 REQUIRED)
find_package(PkgConfig REQUIRED)
# The imported target carries -DHAVE_CSTDDEF and puts coin/ on the SYSTEM path.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Readers and writers that know no physics: quantities with units, the TOML
# reader with file:line:column errors, bounded JSON input, atomic files.
add_library(stepsynth_io
  io/units.cpp
  io/unit_system.cpp
  io/toml_reader.cpp
  io/json_input.cpp
  io/atomic_file.cpp
  io/digest.cpp
  io/suggest.cpp
  io/xml_text.cpp
)
target_include_directories(stepsynth_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stepsynth_io PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
stepsynth_precompile_library(stepsynth_io <toml++/toml.h>)
stepsynth_unity(stepsynth_io)

# The simulator: core/scenario (the immutable input and its schema), core/model
# (dynamics, contacts, impacts), core/sim (integrators, the event loop, the
# guard/reset table, results), core/thesis (the thesis's equations).
add_library(stepsynth_core
  core/scenario/profile.cpp
  core/scenario/scenario.cpp
  core/scenario/scenario_schema.cpp
  core/scenario/scenario_toml.cpp
  core/scenario/scenario_json.cpp
  core/scenario/drive_phases.cpp
  core/scenario/drive_phases_toml.cpp
  core/model/phase.cpp
  core/model/step_geometry.cpp
  core/model/corner_contact.cpp
  core/model/corner_phase.cpp
  core/model/compliant_corner.cpp
  core/model/foot_contact.cpp
  core/model/rigid_model.cpp
  core/model/drivetrain.cpp
  core/model/phase_dynamics.cpp
  core/model/impact.cpp
  core/model/rest_criterion.cpp
  core/model/tyre_slip.cpp
  core/sim/cvode_integrator.cpp
  core/sim/euler_integrator.cpp
  core/sim/rk54_integrator.cpp
  core/sim/integrator_factory.cpp
  core/sim/event_loop.cpp
  core/sim/rigid_guards.cpp
  core/sim/rigid_resets.cpp
  core/sim/rigid_step_resets.cpp
  core/sim/rigid_compliant_resets.cpp
  core/sim/rigid_foot_resets.cpp
  core/sim/rigid_slip_resets.cpp
  core/sim/rigid_motor_resets.cpp
  core/sim/rigid_triggers.cpp
  core/sim/rigid_rail_resets.cpp
  core/sim/trigger_guards.cpp
  core/sim/phase_replay.cpp
  core/sim/rigid_run.cpp
  core/sim/hybrid_simulator.cpp
  core/sim/failure_margins.cpp
  core/sim/step_touch.cpp
  core/sim/batch_simulator.cpp
  core/sim/result.cpp
  core/sim/result_io.cpp
  core/sensitivity/run_recording.cpp
  core/sensitivity/discrete_values.cpp
  core/sensitivity/run_family.cpp
  core/sensitivity/margin_functions.cpp
  core/sensitivity/trajectory_sensitivity.cpp
  core/sensitivity/variational_segment.cpp
  core/sensitivity/difference_check.cpp
  core/thesis/thesis_model.cpp
  core/thesis/thesis_equations.cpp
)
target_include_directories(stepsynth_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# core/version.hpp reads it; results carry it as stepsynth_version.
target_compile_definitions(stepsynth_core PUBLIC STEPSYNTH_VERSION="${PROJECT_VERSION}")
target_link_libraries(stepsynth_core PUBLIC
  Eigen3::Eigen
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  stepsynth_io)
stepsynth_precompile_library(stepsynth_core <Eigen/Dense> <toml++/toml.h>)
# core/model/: the contact sources each keep their own Coordinate enum and
# SurfaceOfWheel and Flat helpers (anonymous namespaces), so four of them compile alone.
stepsynth_unity(stepsynth_core core/model/corner_contact.cpp core/model/foot_contact.cpp core/model/rigid_model.cpp
  core/model/tyre_slip.cpp)

# Optimisation back-ends (NLopt, Ipopt) behind optimize/solver.hpp; knows no
# simulator: problems/ adapts simulations to optimize::Problem.
add_library(stepsynth_optimize
  optimize/solver.cpp
  optimize/history.cpp
  optimize/stop.cpp
  optimize/report.cpp
  optimize/thread_pool.cpp
  optimize/evaluator.cpp
  optimize/finite_difference.cpp
  optimize/nlopt_backend.cpp
  optimize/ipopt_backend.cpp
  optimize/ipopt_application.cpp
  optimize/ipopt_tnlp.cpp
  optimize/sobol.cpp
  optimize/differential_evolution.cpp
  optimize/local_polish.cpp
  optimize/gradient_polish.cpp
  optimize/polish_trials.cpp
  optimize/ipopt_subsolve.cpp
  optimize/kkt_check.cpp
  optimize/nonnegative_least_squares.cpp
  optimize/nlopt_call.cpp
)
target_include_directories(stepsynth_optimize PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET NLopt::nlopt)
  set(STEPSYNTH_NLOPT_TARGET NLopt::nlopt)
else()
  set(STEPSYNTH_NLOPT_TARGET NLopt::nlopt_cxx)
endif()
target_link_libraries(stepsynth_optimize
  PUBLIC fmt::fmt Threads::Threads
  PRIVATE ${STEPSYNTH_NLOPT_TARGET} PkgConfig::IPOPT Eigen3::Eigen)
stepsynth_precompile_library(stepsynth_optimize <Eigen/Dense>)
stepsynth_unity(stepsynth_optimize)

# The design questions (shortest slider, least acceleration, frontier,
# comparison) as optimize::Problem instances over simulations.
add_library(stepsynth_problems
  problems/design_space.cpp
  problems/confirmation.cpp
  problems/phase_parameters.cpp
  problems/climb_problem.cpp
  problems/problem_spec.cpp
  problems/questions.cpp
  problems/input_files.cpp
  problems/answer_io.cpp
  problems/compare_designs.cpp
  problems/report_payloads.cpp
  problems/progress.cpp
  problems/synthesis.cpp
  problems/synthesis_phases.cpp
  problems/design_gradients.cpp
  problems/robust_synthesis.cpp
  problems/thesis_procedure.cpp
  problems/method_designs.cpp
  problems/gap_parametrisation.cpp
  problems/continuation.cpp
  problems/multi_start.cpp
  problems/frontier.cpp
  problems/frontier_curves.cpp
  problems/no_slider.cpp
  problems/sweep_pass.cpp
  problems/sweep_shards.cpp
  problems/robust_requirement.cpp
  problems/compare_robustness.cpp
  problems/compare_gap_sweep.cpp
)
target_include_directories(stepsynth_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stepsynth_problems PUBLIC stepsynth_core stepsynth_optimize stepsynth_robust)
stepsynth_precompile_library(stepsynth_problems <Eigen/Dense> <toml++/toml.h>)
stepsynth_unity(stepsynth_problems)

# Robustness under uncertainty: the [uncertainty] model, deterministic
# sampling, evaluation on a thread pool, summaries, shards and robust margins.
add_library(stepsynth_robust
  robust/statistics.cpp
  robust/sampling.cpp
  robust/uncertainty.cpp
  robust/phase_uncertainty.cpp
  robust/uncertainty_toml.cpp
  robust/evaluation.cpp
  robust/summary.cpp
  robust/shards.cpp
  robust/robust_margin.cpp
  robust/climb_counting.cpp
  robust/standard_space.cpp
  robust/form.cpp
  robust/climb_reliability.cpp
  robust/importance_sampling.cpp
  robust/engine_agreement.cpp
)
target_include_directories(stepsynth_robust PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stepsynth_robust PUBLIC stepsynth_core stepsynth_optimize)
stepsynth_precompile_library(stepsynth_robust <Eigen/Dense> <toml++/toml.h>)
stepsynth_unity(stepsynth_robust)
# MuJoCo 2.2.2 (Debian's libmujoco-dev) as a second opinion: export-mjcf and
# crosscheck. find_path/find_library, not find_package: the Debian config
# names libqhull_r's include directory, which breaks without libqhull-dev.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(stepsynth_mujoco
  mujoco/mujoco_model.cpp
  mujoco/mjcf_export.cpp
  mujoco/mjcf_option_set.cpp
  mujoco/mujoco_run.cpp
  mujoco/crosscheck.cpp
)
target_include_directories(stepsynth_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(stepsynth_mujoco SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(stepsynth_mujoco PUBLIC stepsynth_core ${MUJOCO_LIBRARY})
stepsynth_precompile_library(stepsynth_mujoco <Eigen/Dense>)
stepsynth_unity(stepsynth_mujoco)

# The subcommands' work as library functions, without flags or files: what
# cli/ and the Python module (python/) both run. The one library that joins
# problems/ and mujoco/ (MuJoCo as the second-opinion engine).
add_library(stepsynth_commands
  commands/mujoco_opinion.cpp
  commands/scenario_overrides.cpp
  commands/simulate_run.cpp
  commands/output_units.cpp
  commands/robustness_run.cpp
  commands/reliability_run.cpp
  commands/optimise_run.cpp
  commands/sweep_shard_run.cpp
  commands/drive_export.cpp
  commands/sensitivity_run.cpp
)
target_include_directories(stepsynth_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stepsynth_commands PUBLIC stepsynth_problems stepsynth_robust stepsynth_mujoco)
stepsynth_precompile_library(stepsynth_commands <Eigen/Dense> <toml++/toml.h>)
stepsynth_unity(stepsynth_commands)

# The HTML report writer and SVG figures (report/CMakeLists.txt).
add_subdirectory(report)

# One source per subcommand (cli/<name>_command.cpp), registered in cli/main.cpp.
add_executable(stepsynth
  cli/main.cpp
  cli/simulate_command.cpp
  cli/optimise_command.cpp
  cli/report_command.cpp
  cli/plot_command.cpp
  cli/robustness_command.cpp
  cli/merge_command.cpp
  cli/export_mjcf_command.cpp
  cli/export_profile_command.cpp
  cli/crosscheck_command.cpp
  cli/sensitivities_command.cpp
  cli/draw_command.cpp
  cli/output_paths.cpp
  cli/output_plan.cpp
  cli/number_option.cpp
)
target_link_libraries(stepsynth PRIVATE stepsynth_core stepsynth_optimize stepsynth_problems stepsynth_robust
  stepsynth_report stepsynth_mujoco stepsynth_commands CLI11::CLI11)
stepsynth_precompile(stepsynth <Eigen/Dense> <toml++/toml.h> <CLI/CLI.hpp>)
stepsynth_unity(stepsynth)

# apps/thesis_validation: the numbers and plots of docs/validation.md
# (scripts/validation.py runs it). An application over the core (it reads
# examples/ and writes Markdown), so it is its own library, not part of stepsynth_core.
add_library(stepsynth_validation apps/thesis_validation/thesis_validation.cpp)
target_link_libraries(stepsynth_validation PUBLIC stepsynth_core)
add_executable(thesis_validation apps/thesis_validation/main.cpp)
target_link_libraries(thesis_validation PRIVATE stepsynth_validation)
target_compile_definitions(thesis_validation PRIVATE STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The readers as fuzz entry points (fuzz/CMakeLists.txt), for the fuzz targets
# and the corpus replay test.
if(STEPSYNTH_BUILD_TESTS OR STEPSYNTH_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(STEPSYNTH_BUILD_TESTS)
  enable_testing()
endif()
if(STEPSYNTH_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(STEPSYNTH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(STEPSYNTH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
