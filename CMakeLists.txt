cmake_minimum_required(VERSION 3.20)

project(icedem
  VERSION 0.1.0
  DESCRIPTION "Header-only bonded-particle DEM of sea ice"
  LANGUAGES CXX)

# Are we the top-level project (not pulled in via add_subdirectory/FetchContent)?
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ICEDEM_IS_TOP_LEVEL ON)
else()
  set(ICEDEM_IS_TOP_LEVEL OFF)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

# Our own targets use -std=c++20, not -std=gnu++20 (overridable from the cache).
if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
find_package(benchmark QUIET)
if(ICEDEM_IS_TOP_LEVEL AND benchmark_FOUND)
  set(_icedem_bench_default ON)
else()
  set(_icedem_bench_default OFF)
endif()

option(ICEDEM_USE_OPENMP "Use OpenMP (if found) for parallel loops" ON)
option(ICEDEM_USE_MPI "Provide icedem::mpi, the MPI layer (if MPI is found)" ON)
option(ICEDEM_BUILD_TESTS "Build the icedem test suite" ${ICEDEM_IS_TOP_LEVEL})
option(ICEDEM_BUILD_EXAMPLES "Build the icedem example programs" ${ICEDEM_IS_TOP_LEVEL})
option(ICEDEM_EXAMPLES_MPI "Build the example programs' distributed path (where icedem::mpi is)"
       ON)
option(ICEDEM_BUILD_BENCH "Build the icedem micro-benchmarks (needs google benchmark)"
       ${_icedem_bench_default})
option(ICEDEM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in icedem's own targets" OFF)
option(ICEDEM_SANITIZE "Build icedem's own targets with ASan + UBSan" OFF)
option(ICEDEM_HEADER_CHECK "Compile every public header on its own (a test of self-containment)"
       ON)
option(ICEDEM_SHARED_INSTANCES
       "Compile the simulation configurations the in-tree programs share once (icedem_instances)"
       ON)
option(ICEDEM_TEST_PCH "Precompile Catch2, Eigen and the library headers for the test executables"
       ON)
option(ICEDEM_INSTALL "Generate install rules for icedem" ${ICEDEM_IS_TOP_LEVEL})
set(ICEDEM_INSTALL_CMAKEDIR "lib/cmake/icedem" CACHE STRING
    "Install directory (relative to the prefix) for icedemConfig.cmake")

include(icedemWarnings)

# ---------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(ICEDEM_WITH_OPENMP OFF)
if(ICEDEM_USE_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    set(ICEDEM_WITH_OPENMP ON)
  else()
    message(STATUS "icedem: OpenMP not found, building without it")
  endif()
endif()

# MPI: only the optional icedem::mpi target uses it; nothing else in the library does, and a
# build without it is the same build
set(ICEDEM_WITH_MPI OFF)
if(ICEDEM_USE_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(ICEDEM_WITH_MPI ON)
  else()
    message(STATUS "icedem: MPI not found, icedem::mpi not provided")
  endif()
endif()

# ---------------------------------------------------------------------------
# The library (header-only INTERFACE target)
# ---------------------------------------------------------------------------
include(GNUInstallDirs)

add_library(icedem INTERFACE)
add_library(icedem::icedem ALIAS icedem)
target_compile_features(icedem INTERFACE cxx_std_20)
target_include_directories(icedem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(icedem INTERFACE Eigen3::Eigen)
if(ICEDEM_WITH_OPENMP)
  target_link_libraries(icedem INTERFACE OpenMP::OpenMP_CXX)
endif()

# The MPI layer (include/icedem/mpi/): icedem plus MPI's C API.
if(ICEDEM_WITH_MPI)
  add_library(icedem_mpi INTERFACE)
  add_library(icedem::mpi ALIAS icedem_mpi)
  set_target_properties(icedem_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(icedem_mpi INTERFACE icedem MPI::MPI_CXX)
endif()

# ---------------------------------------------------------------------------
# Install / package config
# ---------------------------------------------------------------------------
if(ICEDEM_INSTALL)
  include(CMakePackageConfigHelpers)

  install(DIRECTORY include/icedem
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
  install(TARGETS icedem EXPORT icedemTargets)
  install(EXPORT icedemTargets
          NAMESPACE icedem::
          FILE icedemTargets.cmake
          DESTINATION ${ICEDEM_INSTALL_CMAKEDIR})
  # its own export set: icedemConfig.cmake loads it only where the consumer finds MPI too
  if(ICEDEM_WITH_MPI)
    install(TARGETS icedem_mpi EXPORT icedemMpiTargets)
    install(EXPORT icedemMpiTargets
            NAMESPACE icedem::
            FILE icedemMpiTargets.cmake
            DESTINATION ${ICEDEM_INSTALL_CMAKEDIR})
  endif()

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/icedemConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/icedemConfig.cmake"
    INSTALL_DESTINATION ${ICEDEM_INSTALL_CMAKEDIR})
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/icedemConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMinorVersion
    ARCH_INDEPENDENT)
  install(FILES
            "${PROJECT_BINARY_DIR}/icedemConfig.cmake"
            "${PROJECT_BINARY_DIR}/icedemConfigVersion.cmake"
          DESTINATION ${ICEDEM_INSTALL_CMAKEDIR})
  if(EXISTS "${PROJECT_SOURCE_DIR}/LICENSE")
    install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/icedem)
  endif()
endif()

# ---------------------------------------------------------------------------
# The in-tree programs, tests and benchmarks run a few simulation configurations many times
# over: each is compiled once here (explicit instantiations) and declared extern in every other
# translation unit that links icedem_instances. Not installed: a user's build instantiates
# what it uses, header-only.
# ---------------------------------------------------------------------------
if(ICEDEM_SHARED_INSTANCES AND (ICEDEM_BUILD_TESTS OR ICEDEM_BUILD_EXAMPLES OR ICEDEM_BUILD_BENCH))
  file(GLOB _icedem_instance_sources CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/examples/common/instances/instances_*.cpp")
  add_library(icedem_instances STATIC ${_icedem_instance_sources})
  target_link_libraries(icedem_instances PUBLIC icedem::icedem)
  target_compile_definitions(icedem_instances PUBLIC
    ICEDEM_EXTERN_INSTANCES_HEADER="${PROJECT_SOURCE_DIR}/examples/common/instances/instances.hpp")
  icedem_target_warnings(icedem_instances)
endif()

# ---------------------------------------------------------------------------
# Sub-projects
# ---------------------------------------------------------------------------
if(ICEDEM_BUILD_TESTS AND EXISTS "${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt")
  enable_testing()
  add_subdirectory(tests)
endif()

if(ICEDEM_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()

if(ICEDEM_BUILD_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

if(ICEDEM_IS_TOP_LEVEL)
  message(STATUS "icedem ${PROJECT_VERSION}: OpenMP=${ICEDEM_WITH_OPENMP} MPI=${ICEDEM_WITH_MPI} "
                 "tests=${ICEDEM_BUILD_TESTS} examples=${ICEDEM_BUILD_EXAMPLES} "
                 "bench=${ICEDEM_BUILD_BENCH} Werror=${ICEDEM_WARNINGS_AS_ERRORS} "
                 "sanitize=${ICEDEM_SANITIZE}")
endif()
