# The programs under mpirun (issue 18): cone_ice on the regression tests' tiny scene and
# benchmark_plate on a small plate, each on 1 and on 2 ranks (1 thread each): the same state
# hash, and cone_ice's loads.csv byte for byte. A plain command (no launcher) is the serial
# program, whose sums go in another order: its hash is not compared.
#   cmake -D MPIEXEC=... -D BIN=<dir of the examples> -D WORK=<dir> -P programs.cmake
set(tiny --waterline-diameter 0.6 --neck-diameter 0.2 --cone-depth 0.3 --leg-height 0.5
         --ice-thickness 0.1 --particle-diameter 0.1 --gap 0.02 --duration 0.4 --threads 1
         --quiet --no-plot)
function(hash_of file out)
  file(READ "${file}" json)
  string(REGEX MATCH "\"state_hash\": \"([0-9a-f]+)\"" _ "${json}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "programs: no state_hash in ${file}")
  endif()
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
function(run_ranks np exe dir)
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND "${MPIEXEC}" -np ${np} "${exe}" ${ARGN} --out "${dir}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "programs: ${exe} on ${np} ranks exited ${rc}\n${out}\n${err}")
  endif()
endfunction()

function(same_hash name d1 d2 out)
  hash_of("${d1}/summary.json" h1)
  hash_of("${d2}/summary.json" h2)
  if(NOT h1 STREQUAL h2)
    message(FATAL_ERROR "programs: ${name} state hash ${h1} on 1 rank, ${h2} on 2")
  endif()
  set(${out} "${h1}" PARENT_SCOPE)
endfunction()

run_ranks(1 "${BIN}/cone_ice" "${WORK}/cone_np1" ${tiny})
run_ranks(2 "${BIN}/cone_ice" "${WORK}/cone_np2" ${tiny})
same_hash(cone_ice "${WORK}/cone_np1" "${WORK}/cone_np2" h)
file(SHA256 "${WORK}/cone_np1/loads.csv" l1)
file(SHA256 "${WORK}/cone_np2/loads.csv" l2)
if(NOT l1 STREQUAL l2)
  message(FATAL_ERROR "programs: cone_ice's loads.csv differs between 1 and 2 ranks")
endif()
file(STRINGS "${WORK}/cone_np1/loads.csv" rows)
list(LENGTH rows n)
if(n LESS 100)
  message(FATAL_ERROR "programs: cone_ice's loads.csv has ${n} lines")
endif()
message(STATUS "cone_ice: state hash ${h} and loads.csv (${n} lines) the same on 1 and 2 ranks")

set(plate --nx 24 --ny 16 --steps 1500 --threads 1 --quiet)
run_ranks(1 "${BIN}/benchmark_plate" "${WORK}/plate_np1" ${plate})
run_ranks(2 "${BIN}/benchmark_plate" "${WORK}/plate_np2" ${plate})
same_hash(benchmark_plate "${WORK}/plate_np1" "${WORK}/plate_np2" p)
message(STATUS "benchmark_plate: state hash ${p} on 1 and 2 ranks")
