# The Python module `import stepsynth`: a pure-Python package (python/stepsynth/)
# over the extension `stepsynth._stepsynth` (python/bindings.cpp), both placed
# in <build>/python/stepsynth/ so that PYTHONPATH=<build>/python imports it.
# Built for Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "stepsynth: the Python module is not built: needs python3-dev and pybind11-dev "
                 "(scripts/install-deps.sh), or -DSTEPSYNTH_BUILD_PYTHON=OFF to silence this")
  return()
endif()

set(STEPSYNTH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(_stepsynth MODULE bindings.cpp)
target_link_libraries(_stepsynth PRIVATE stepsynth_commands)
set_target_properties(_stepsynth PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STEPSYNTH_PYTHON_DIR}/stepsynth)
configure_file(stepsynth/__init__.py ${STEPSYNTH_PYTHON_DIR}/stepsynth/__init__.py COPYONLY)
message(STATUS "stepsynth: Python module for ${Python_EXECUTABLE} (${Python_VERSION}) in ${STEPSYNTH_PYTHON_DIR}: "
               "PYTHONPATH=${STEPSYNTH_PYTHON_DIR} ${Python_EXECUTABLE} -c 'import stepsynth'")

if(STEPSYNTH_BUILD_TESTS)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m unittest discover -v -s ${PROJECT_SOURCE_DIR}/tests/python -p "*_test.py")
  set_tests_properties(python_module PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${STEPSYNTH_PYTHON_DIR};STEPSYNTH_CLI=$<TARGET_FILE:stepsynth>;STEPSYNTH_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  add_test(NAME python_example_sweep_slider
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/sweep_slider.py
            --points 4 --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_slider.png)
  set_tests_properties(python_example_sweep_slider PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${STEPSYNTH_PYTHON_DIR};MPLBACKEND=Agg")
endif()
