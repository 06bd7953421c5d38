# icedem micro-benchmarks: one executable bench_<stem> per bench/<stem>.cpp.
# Every file provides its own BENCHMARK_MAIN().
find_package(benchmark REQUIRED)

file(GLOB _icedem_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS _icedem_bench_sources)
  get_filename_component(stem "${src}" NAME_WE)
  set(tgt bench_${stem})
  add_executable(${tgt} "${src}")
  target_link_libraries(${tgt} PRIVATE icedem::icedem benchmark::benchmark)
  if(TARGET icedem_instances)
    target_link_libraries(${tgt} PRIVATE icedem_instances)
  endif()
  icedem_target_warnings(${tgt})
endforeach()

# The MPI layer's scaling program (a plain MPI program timed with MPI_Wtime: Google Benchmark
# does not run under mpirun), where icedem::mpi exists.
if(TARGET icedem::mpi)
  add_executable(bench_mpi_bonded_block mpi/bonded_block.cpp)
  target_link_libraries(bench_mpi_bonded_block PRIVATE icedem::mpi)
  icedem_target_warnings(bench_mpi_bonded_block)
endif()
