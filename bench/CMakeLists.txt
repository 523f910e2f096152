file(GLOB STEPSYNTH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${STEPSYNTH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE stepsynth_core benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE STEPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Not a benchmark: one simulation, for callgrind and for diffing results (see its header).
add_executable(simulate_once simulate_once.cpp)
target_link_libraries(simulate_once PRIVATE stepsynth_core)

# Not a benchmark: one sensitivity run, for callgrind and for diffing gradients (see its header).
add_executable(sensitivities_once sensitivities_once.cpp)
target_link_libraries(sensitivities_once PRIVATE stepsynth_core)
