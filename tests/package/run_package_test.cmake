# Package test for icedem, run as
#   cmake -D ICEDEM_SOURCE_DIR=... -D CONSUMER_SOURCE_DIR=... -D WORK_DIR=...
#         [-D GENERATOR=...] [-D CXX_COMPILER=...] [-D USE_OPENMP=ON|OFF]
#         -D EXPECTED_VERSION=x.y.z -P run_package_test.cmake
#
# 1. configures a fresh build of the icedem source tree (tests/examples/bench
#    OFF) and installs it into ${WORK_DIR}/prefix,
# 2. configures + builds tests/package/consumer against that prefix,
# 3. runs the consumer and checks that it prints the expected version,
# 4. builds a real example program, examples/cone_ice, on its own against the same prefix (its
#    CMakeLists.txt is a find_package consumer too) and runs a tiny scene with it.
cmake_minimum_required(VERSION 3.20)

foreach(var IN ITEMS ICEDEM_SOURCE_DIR CONSUMER_SOURCE_DIR WORK_DIR EXPECTED_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_package_test.cmake: -D ${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED USE_OPENMP)
  set(USE_OPENMP ON)
endif()

set(_lib_build "${WORK_DIR}/icedem-build")
set(_prefix "${WORK_DIR}/prefix")
set(_consumer_build "${WORK_DIR}/consumer-build")

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(_gen_args)
if(DEFINED GENERATOR AND NOT GENERATOR STREQUAL "")
  list(APPEND _gen_args -G "${GENERATOR}")
endif()
if(DEFINED CXX_COMPILER AND NOT CXX_COMPILER STREQUAL "")
  list(APPEND _gen_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()

function(run_step what)
  message(STATUS "[package test] ${what}")
  execute_process(COMMAND ${ARGN}
                  RESULT_VARIABLE _rc
                  OUTPUT_VARIABLE _out
                  ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "[package test] ${what} failed (exit ${_rc}):\n${_out}")
  endif()
  set(step_output "${_out}" PARENT_SCOPE)
endfunction()

# --- 1. configure + install icedem -------------------------------------------
run_step("configure icedem"
  "${CMAKE_COMMAND}" -S "${ICEDEM_SOURCE_DIR}" -B "${_lib_build}" ${_gen_args}
    -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_INSTALL_PREFIX=${_prefix}"
    -DICEDEM_BUILD_TESTS=OFF
    -DICEDEM_BUILD_EXAMPLES=OFF
    -DICEDEM_BUILD_BENCH=OFF
    -DICEDEM_SANITIZE=OFF
    "-DICEDEM_USE_OPENMP=${USE_OPENMP}")
run_step("build icedem" "${CMAKE_COMMAND}" --build "${_lib_build}")
run_step("install icedem" "${CMAKE_COMMAND}" --install "${_lib_build}")

foreach(f IN ITEMS include/icedem/version.hpp
                   lib/cmake/icedem/icedemConfig.cmake
                   lib/cmake/icedem/icedemConfigVersion.cmake
                   lib/cmake/icedem/icedemTargets.cmake)
  if(NOT EXISTS "${_prefix}/${f}")
    message(FATAL_ERROR "[package test] expected installed file missing: ${_prefix}/${f}")
  endif()
endforeach()

# --- 2. configure + build the consumer -------------------------------------
run_step("configure consumer"
  "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${_consumer_build}" ${_gen_args}
    -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${_prefix}"
    -DCMAKE_FIND_PACKAGE_PREFER_CONFIG=ON)
# The consumer must have picked up the freshly installed package, nothing else.
file(STRINGS "${_consumer_build}/CMakeCache.txt" _icedem_dir_line REGEX "^icedem_DIR:")
string(REGEX REPLACE "^icedem_DIR:[A-Z]+=" "" _icedem_dir "${_icedem_dir_line}")
get_filename_component(_icedem_dir "${_icedem_dir}" REALPATH)
get_filename_component(_expected_dir "${_prefix}/lib/cmake/icedem" REALPATH)
if(NOT _icedem_dir STREQUAL _expected_dir)
  message(FATAL_ERROR "[package test] consumer found icedem in '${_icedem_dir}', "
                      "expected '${_expected_dir}'")
endif()
run_step("build consumer" "${CMAKE_COMMAND}" --build "${_consumer_build}" --parallel 2)

# --- 3. run it ----------------------------------------------------------------
find_program(_app NAMES app PATHS "${_consumer_build}" "${_consumer_build}/Release"
             NO_DEFAULT_PATH NO_CACHE)
if(NOT _app)
  message(FATAL_ERROR "[package test] consumer executable not found in ${_consumer_build}")
endif()
run_step("run consumer" "${_app}")
string(STRIP "${step_output}" _app_out)
message(STATUS "[package test] consumer printed: ${_app_out}")
string(FIND "${step_output}" "${EXPECTED_VERSION}" _pos)
if(_pos EQUAL -1)
  message(FATAL_ERROR "[package test] consumer output does not contain version "
                      "'${EXPECTED_VERSION}':\n${step_output}")
endif()

# --- 4. a real example through find_package ----------------------------------
if(DEFINED EXAMPLE_SOURCE_DIR AND NOT EXAMPLE_SOURCE_DIR STREQUAL "")
  set(_example_build "${WORK_DIR}/example-build")
  # Debug (-O0): the fastest to compile; the scene below is a few hundred steps
  run_step("configure example"
    "${CMAKE_COMMAND}" -S "${EXAMPLE_SOURCE_DIR}" -B "${_example_build}" ${_gen_args}
      -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_PREFIX_PATH=${_prefix}" -DCMAKE_FIND_PACKAGE_PREFER_CONFIG=ON)
  run_step("build example" "${CMAKE_COMMAND}" --build "${_example_build}" --parallel 2)
  get_filename_component(_name "${EXAMPLE_SOURCE_DIR}" NAME)
  find_program(_ex NAMES ${_name} PATHS "${_example_build}" NO_DEFAULT_PATH NO_CACHE)
  if(NOT _ex)
    message(FATAL_ERROR "[package test] example executable ${_name} not found in ${_example_build}")
  endif()
  run_step("run example" "${_ex}" --duration 0.05 --gap 0.02 --sheet-length 0.8 --sheet-width 0.6
           --quiet --no-plot --out "${WORK_DIR}/example-out")
  string(FIND "${step_output}" "\"state_hash\"" _pos)
  if(_pos EQUAL -1 OR NOT EXISTS "${WORK_DIR}/example-out/summary.json")
    message(FATAL_ERROR "[package test] ${_name} wrote no summary:\n${step_output}")
  endif()
  message(STATUS "[package test] ${_name} built through find_package ran a scene")
endif()
message(STATUS "[package test] OK")
