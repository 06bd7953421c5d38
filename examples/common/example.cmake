# What every example's CMakeLists.txt includes: inside the icedem tree it uses the icedem::icedem
# target of the tree; built on its own it finds an installed icedem, e.g.
#   cmake -S examples/cone_ice -B build/cone_ice -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build/cone_ice && build/cone_ice/cone_ice --help
# icedem_example(<name> [MPI]) builds <name> from the .cpp files of the calling directory, with
# examples/ on the include path (examples/common: the command-line and output helpers); MPI
# links icedem::mpi too where it exists (the program then runs distributed under mpirun).
if(NOT TARGET icedem::icedem)
  find_package(icedem 0.1 REQUIRED)
endif()
set(_icedem_examples_dir "${CMAKE_CURRENT_LIST_DIR}/..")

function(icedem_example name)
  cmake_parse_arguments(_ex "MPI" "" "" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  add_executable(${name} ${_srcs})
  target_link_libraries(${name} PRIVATE icedem::icedem)
  # MPI: the program also runs distributed under mpirun, where icedem::mpi exists (and the tree
  # does not leave it out: ICEDEM_EXAMPLES_MPI=OFF, as the sanitizer build does)
  if(_ex_MPI AND TARGET icedem::mpi AND (NOT DEFINED ICEDEM_EXAMPLES_MPI OR ICEDEM_EXAMPLES_MPI))
    target_link_libraries(${name} PRIVATE icedem::mpi)
    target_compile_definitions(${name} PRIVATE ICEDEM_EXAMPLE_MPI=1)
  endif()
  if(TARGET icedem_instances)  # in the tree: the shared configurations, compiled once
    target_link_libraries(${name} PRIVATE icedem_instances)
  endif()
  target_include_directories(${name} PRIVATE "${_icedem_examples_dir}")
  # the example's own directory (plot.py; the calibration files are found from it)
  target_compile_definitions(${name} PRIVATE ICEDEM_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  if(COMMAND icedem_target_warnings)  # the tree's strict warnings (and sanitizers)
    icedem_target_warnings(${name})
  endif()
  if(DEFINED ICEDEM_EXAMPLE_BIN_DIR)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${ICEDEM_EXAMPLE_BIN_DIR}")
  endif()
endfunction()
