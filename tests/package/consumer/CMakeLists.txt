# Minimal downstream project used by the package test: it must be able to use
# an *installed* icedem through find_package() alone.
cmake_minimum_required(VERSION 3.20)
project(icedem_consumer LANGUAGES CXX)

find_package(icedem 0.1 REQUIRED)
message(STATUS "icedem_consumer: using icedem ${icedem_VERSION} from ${icedem_DIR}")

add_executable(app main.cpp)
target_link_libraries(app PRIVATE icedem::icedem)

# the MPI layer, where the installed icedem has it and this build finds MPI
if(icedem_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    if(NOT TARGET icedem::mpi)
      message(FATAL_ERROR "icedem_consumer: icedem was installed with MPI but icedem::mpi is missing")
    endif()
    add_executable(app_mpi main_mpi.cpp)
    target_link_libraries(app_mpi PRIVATE icedem::mpi)
    message(STATUS "icedem_consumer: icedem::mpi found")
  endif()
endif()
