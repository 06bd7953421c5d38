# icedem test suite.
#
# Test categories (CTest labels): unit, property, regression, package.
# Catch2 test cases tagged [slow] are registered with the name prefix
# "slow:" and the extra label "slow"; the test presets exclude label "slow".
# Cases tagged [heavy] (physics oracles of a minute or more under the sanitizers, whose code
# paths cheaper tests cover) get the extra label "heavy": the optimised presets run them, the
# asan preset leaves them out.

find_package(Catch2 REQUIRED)
include(Catch)

# Python interpreter for tests that drive plotting / analysis scripts.
# Prefer the system one (/usr/bin/python3 has matplotlib; a pyenv python3 on
# PATH may not).
find_program(ICEDEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ICEDEM_PYTHON)
  find_program(ICEDEM_PYTHON NAMES python3 python)
endif()
if(NOT ICEDEM_PYTHON)
  set(_icedem_python "python3")
else()
  set(_icedem_python "${ICEDEM_PYTHON}")
endif()

set(ICEDEM_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(ICEDEM_TEST_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY "${ICEDEM_TEST_OUTPUT_DIR}")

# ---------------------------------------------------------------------------
# Shared Catch2 main
# ---------------------------------------------------------------------------
add_library(icedem_catch_main STATIC catch_main.cpp)
target_link_libraries(icedem_catch_main PUBLIC Catch2::Catch2)
target_compile_features(icedem_catch_main PUBLIC cxx_std_20)
icedem_target_sanitizers(icedem_catch_main)

# ---------------------------------------------------------------------------
# Discovery helper: registers the Catch2 test cases of <target> in two groups,
#   non-slow, non-hidden cases  -> labels "<category>"
#   [slow] cases (also [.][slow]) -> name "slow:<case>", labels "<category>;slow"
# Hidden ([.]) cases without [slow] are not registered (Catch2 semantics: they
# only run when asked for explicitly).
# Catch2 2.x's catch_discover_tests() cannot pass a list-valued property
# (LABELS "a;b") through its PROPERTIES argument, so the labels are applied by
# an extra CTest include file that runs after the discovered-tests file.
# (Catch2 2.x discovery runs POST_BUILD and has no DISCOVERY_TIMEOUT option.)
# ---------------------------------------------------------------------------
# Each registered test runs with --warn NoTests: a name that matches no test case fails instead
# of passing with nothing run. Catch2 2.x's discovery splits its list of names as a CMake list,
# so a test name with ';' or '[' / ']' would be cut or swallow its neighbours:
# package.test_names_discoverable refuses such names.
function(icedem_discover_tests tgt category)
  catch_discover_tests(${tgt}
    TEST_SPEC "~[slow]~[.]~[heavy]"
    EXTRA_ARGS --warn NoTests
    TEST_LIST ${tgt}_FAST_TESTS)
  catch_discover_tests(${tgt}
    TEST_SPEC "[heavy]~[slow]~[.]"
    EXTRA_ARGS --warn NoTests
    TEST_LIST ${tgt}_HEAVY_TESTS)
  catch_discover_tests(${tgt}
    TEST_SPEC "[slow]"
    TEST_PREFIX "slow:"
    EXTRA_ARGS --warn NoTests
    TEST_LIST ${tgt}_SLOW_TESTS)
  # (COST: the heavy tests start first, so that a minute-long one runs beside the many short
  # ones instead of alone at the end of a fresh clone's run, which has no timings yet)
  set(_labels_file "${CMAKE_CURRENT_BINARY_DIR}/${tgt}_labels.cmake")
  file(WRITE "${_labels_file}"
    "if(${tgt}_FAST_TESTS)\n"
    "  set_tests_properties(\${${tgt}_FAST_TESTS} PROPERTIES LABELS \"${category}\")\n"
    "endif()\n"
    "if(${tgt}_HEAVY_TESTS)\n"
    "  set_tests_properties(\${${tgt}_HEAVY_TESTS} PROPERTIES LABELS \"${category};heavy\" COST 100)\n"
    "endif()\n"
    "if(${tgt}_SLOW_TESTS)\n"
    "  set_tests_properties(\${${tgt}_SLOW_TESTS} PROPERTIES LABELS \"${category};slow\")\n"
    "endif()\n")
  # Must come after the include files added by catch_discover_tests().
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_labels_file}")
endfunction()

# ---------------------------------------------------------------------------
# Test executables: one per category, built from a glob of its directory
# ---------------------------------------------------------------------------
# (unit tests mirror the library tree: tests/unit/<folder>/test_<header>.cpp)
foreach(category IN ITEMS unit property regression)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${category}/*.cpp")
  if(NOT _sources)
    message(STATUS "icedem: no ${category} tests found, skipping icedem_${category}_tests")
    continue()
  endif()
  set(tgt icedem_${category}_tests)
  add_executable(${tgt} ${_sources})
  target_link_libraries(${tgt} PRIVATE icedem::icedem icedem_catch_main)
  if(TARGET icedem_instances)
    target_link_libraries(${tgt} PRIVATE icedem_instances)
  endif()
  target_compile_definitions(${tgt} PRIVATE
    ICEDEM_TEST_DATA_DIR="${ICEDEM_TEST_DATA_DIR}"
    ICEDEM_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    $<$<BOOL:${ICEDEM_SANITIZE}>:ICEDEM_SANITIZED>
    ICEDEM_TEST_OUTPUT_DIR="${ICEDEM_TEST_OUTPUT_DIR}"
    ICEDEM_PYTHON="${_icedem_python}"
    ICEDEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    ICEDEM_HAVE_EXAMPLES=$<BOOL:${ICEDEM_BUILD_EXAMPLES}>)
  icedem_target_warnings(${tgt})
  # Catch2's single header, Eigen and the library parse in ~8 s per test file: precompiled
  # once per test executable (docs/architecture.md, build times)
  if(ICEDEM_TEST_PCH)
    target_precompile_headers(${tgt} PRIVATE <catch2/catch.hpp> <icedem/icedem.hpp>
                              <filesystem> <fstream> <sstream> <string> <vector>)
  endif()
  icedem_discover_tests(${tgt} ${category})
  list(APPEND _icedem_test_exes "$<TARGET_FILE:${tgt}>")
endforeach()
add_test(NAME package.test_names_discoverable
         COMMAND "${CMAKE_COMMAND}" "-DEXES=${_icedem_test_exes}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake")
set_tests_properties(package.test_names_discoverable PROPERTIES LABELS "unit" TIMEOUT 120)

# ---------------------------------------------------------------------------
# Header self-containment: every public header must compile on its own.
# One generated .cpp per header, all compiled into an OBJECT library in ALL.
# ---------------------------------------------------------------------------
set(_icedem_include_root "${PROJECT_SOURCE_DIR}/include")
file(GLOB_RECURSE _icedem_headers CONFIGURE_DEPENDS
     RELATIVE "${_icedem_include_root}"
     "${_icedem_include_root}/icedem/*.hpp")
list(FILTER _icedem_headers INCLUDE REGEX "^icedem/[^/]+/")
# the MPI layer's headers need MPI: checked below with icedem::mpi, where it exists
set(_icedem_mpi_headers ${_icedem_headers})
list(FILTER _icedem_mpi_headers INCLUDE REGEX "^icedem/mpi/")
list(FILTER _icedem_headers EXCLUDE REGEX "^icedem/mpi/")
# the top-level headers are forwarders (one-line includes of the folders' headers, kept for
# code written against the first version) and the umbrella: one file includes them all
file(GLOB _icedem_forwarders CONFIGURE_DEPENDS RELATIVE "${_icedem_include_root}"
     "${_icedem_include_root}/icedem/*.hpp")
set(_fwd "")
foreach(hdr IN LISTS _icedem_forwarders)
  string(APPEND _fwd "#include <${hdr}>\n")
endforeach()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/header_compile/icedem_forwarders.cpp"
     CONTENT "${_fwd}" @ONLY)
if(_icedem_headers AND ICEDEM_HEADER_CHECK)
  set(_hdr_dir "${CMAKE_CURRENT_BINARY_DIR}/header_compile")
  set(_hdr_sources)
  foreach(hdr IN LISTS _icedem_headers)
    string(MAKE_C_IDENTIFIER "${hdr}" _stem)
    set(_src "${_hdr_dir}/${_stem}.cpp")
    # file(CONFIGURE) only rewrites when the content changes -> no spurious rebuilds.
    file(CONFIGURE OUTPUT "${_src}" CONTENT "#include <${hdr}>\n" @ONLY)
    list(APPEND _hdr_sources "${_src}")
  endforeach()
  list(APPEND _hdr_sources "${CMAKE_CURRENT_BINARY_DIR}/header_compile/icedem_forwarders.cpp")
  add_library(icedem_header_compile OBJECT ${_hdr_sources})
  target_link_libraries(icedem_header_compile PRIVATE icedem::icedem)
  icedem_target_warnings(icedem_header_compile)
  if(TARGET icedem::mpi AND _icedem_mpi_headers)
    set(_mpi_hdr_sources)
    foreach(hdr IN LISTS _icedem_mpi_headers)
      string(MAKE_C_IDENTIFIER "${hdr}" _stem)
      set(_src "${_hdr_dir}/${_stem}.cpp")
      file(CONFIGURE OUTPUT "${_src}" CONTENT "#include <${hdr}>\n" @ONLY)
      list(APPEND _mpi_hdr_sources "${_src}")
    endforeach()
    add_library(icedem_mpi_header_compile OBJECT ${_mpi_hdr_sources})
    target_link_libraries(icedem_mpi_header_compile PRIVATE icedem::mpi)
    icedem_target_warnings(icedem_mpi_header_compile)
    add_dependencies(icedem_header_compile icedem_mpi_header_compile)
  endif()

  add_test(NAME package.headers_compile
           COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}"
                   --target icedem_header_compile --config $<CONFIG>)
  set_tests_properties(package.headers_compile PROPERTIES LABELS "unit" TIMEOUT 600)
endif()

# ---------------------------------------------------------------------------
# MPI tests (tests/mpi/*.cpp, where icedem::mpi and mpiexec exist): each program on 2 ranks
# and on 4 (oversubscribed on a 2-core machine); a program checks collectively and exits
# non-zero on any rank's failure.
# ---------------------------------------------------------------------------
file(GLOB _mpi_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp")
# Open MPI refuses root without these (CI runs as root); its own allocations are not ours to
# leak-check. On 4 ranks (oversubscribed) a rank yields its core while it waits: busy-polling
# ranks run the per-step collectives 4x slower there; on 2 ranks yielding to another process
# costs a time slice per collective, so they poll.
set(_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
if(TARGET icedem::mpi AND MPIEXEC_EXECUTABLE AND _mpi_tests)
  foreach(src IN LISTS _mpi_tests)
    get_filename_component(_name "${src}" NAME_WE)
    add_executable(icedem_mpi_${_name} "${src}")
    target_link_libraries(icedem_mpi_${_name} PRIVATE icedem::mpi)
    target_compile_definitions(icedem_mpi_${_name} PRIVATE
      ICEDEM_TEST_OUTPUT_DIR="${ICEDEM_TEST_OUTPUT_DIR}")
    icedem_target_warnings(icedem_mpi_${_name})
    if(_name STREQUAL "fault_restart")  # two mpirun calls of its own (fault_restart.cmake)
      add_test(NAME mpi.fault_restart.kill_one_of_4_resume_on_3
               COMMAND "${CMAKE_COMMAND}" -D "MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       -D "EXE=$<TARGET_FILE:icedem_mpi_${_name}>"
                       -D "FILE=${ICEDEM_TEST_OUTPUT_DIR}/fault_restart.ickp"
                       -P "${CMAKE_CURRENT_SOURCE_DIR}/mpi/fault_restart.cmake")
      set_tests_properties(mpi.fault_restart.kill_one_of_4_resume_on_3 PROPERTIES
        LABELS "mpi" TIMEOUT 300 ENVIRONMENT "${_mpi_env};OMPI_MCA_mpi_yield_when_idle=1")
      continue()
    endif()
    foreach(np IN ITEMS 2 4)
      add_test(NAME mpi.${_name}.np${np}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                       ${MPIEXEC_PREFLAGS} $<TARGET_FILE:icedem_mpi_${_name}> ${MPIEXEC_POSTFLAGS})
      set(_env "${_mpi_env}")
      if(np GREATER 2)
        list(APPEND _env "OMPI_MCA_mpi_yield_when_idle=1")
      endif()
      # the contact scenes on 4 oversubscribed ranks take minutes under the sanitizers; their
      # code paths run on 2 ranks there (heavy: left out of the asan workflow)
      set(_labels "mpi")
      if(_name STREQUAL "test_contact_run" AND np GREATER 2)
        set(_labels "mpi;heavy")
      endif()
      set_tests_properties(mpi.${_name}.np${np} PROPERTIES LABELS "${_labels}" TIMEOUT 300
        ENVIRONMENT "${_env}")
    endforeach()
  endforeach()
  # the programs under mpirun: cone_ice, multi_leg and benchmark_plate, the same bits on 1 and
  # 2 ranks
  if(ICEDEM_BUILD_EXAMPLES AND ICEDEM_EXAMPLES_MPI)
    add_test(NAME mpi.programs.cone_ice_multi_leg_benchmark_plate_np1_np2
             COMMAND "${CMAKE_COMMAND}" -D "MPIEXEC=${MPIEXEC_EXECUTABLE}"
                     -D "BIN=${CMAKE_BINARY_DIR}/bin"
                     -D "WORK=${ICEDEM_TEST_OUTPUT_DIR}/mpi_programs"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/mpi/programs.cmake")
    # (heavy: a minute under the sanitizers, where test_contact_run.np2 runs the same library
    # paths)
    set_tests_properties(mpi.programs.cone_ice_multi_leg_benchmark_plate_np1_np2 PROPERTIES
      LABELS "mpi;heavy" TIMEOUT 300 ENVIRONMENT "${_mpi_env}")
  endif()
elseif(_mpi_tests)
  message(STATUS "icedem: MPI not found, the MPI tests are not built")
endif()

# ---------------------------------------------------------------------------
# Compile-fail tests: a wrong policy stops with the readable message of its slot's check (the
# first line of each source says which).
# ---------------------------------------------------------------------------
file(GLOB _compile_fail CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp")
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _eigen_inc 0 _eigen_inc)
foreach(src IN LISTS _compile_fail)
  get_filename_component(_name "${src}" NAME_WE)
  add_test(NAME compile_fail.${_name}
           COMMAND "${CMAKE_COMMAND}" -D "SOURCE=${src}" -D "CXX=${CMAKE_CXX_COMPILER}"
                   -D "INCLUDE=${PROJECT_SOURCE_DIR}/include" -D "EIGEN=${_eigen_inc}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/check_compile_fail.cmake")
  # (label compile_fail: left out of the asan workflow, where it would only re-run the
  # compiler's verdict with the sanitizer flags, ~35 s)
  set_tests_properties(compile_fail.${_name} PROPERTIES LABELS "unit;compile_fail" TIMEOUT 300)
endforeach()

# ---------------------------------------------------------------------------
# Package test: install into a temporary prefix and build a find_package()
# consumer against it.
# ---------------------------------------------------------------------------
add_test(NAME package.find_package_consumer
         COMMAND "${CMAKE_COMMAND}"
           -D "ICEDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
           -D "CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer"
           -D "EXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/cone_ice"
           -D "WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test"
           -D "GENERATOR=${CMAKE_GENERATOR}"
           -D "CXX_COMPILER=${CMAKE_CXX_COMPILER}"
           -D "USE_OPENMP=${ICEDEM_USE_OPENMP}"
           -D "EXPECTED_VERSION=${PROJECT_VERSION}"
           -P "${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake")
set_tests_properties(package.find_package_consumer PROPERTIES LABELS "package" TIMEOUT 600
  COST 100)
