# The programs under mpirun (issue 18), 1 thread a rank: cone_ice on the regression tests' tiny
# scene on 1 rank, on 2 with checkpoints and frames, and restarted on 1 from the 2 ranks'
# checkpoint; multi_leg's tiny jacket (and its isolated cone) on 1 and 2 ranks; benchmark_plate
# on a small plate on 1 and 2 ranks: the same state hash, the load CSVs byte for byte. A plain
# command (no launcher) is the serial program, whose sums go in another order: its hash is not
# compared.
#   cmake -D MPIEXEC=... -D BIN=<dir of the examples> -D WORK=<dir> -P programs.cmake
set(scene --waterline-diameter 0.6 --neck-diameter 0.2 --cone-depth 0.3 --leg-height 0.5
          --ice-thickness 0.1 --particle-diameter 0.1 --gap 0.02 --threads 1 --quiet --no-plot)
set(tiny ${scene} --duration 0.4)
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

function(same_file name f1 f2)
  file(SHA256 "${f1}" s1)
  file(SHA256 "${f2}" s2)
  if(NOT s1 STREQUAL s2)
    message(FATAL_ERROR "programs: ${name}: ${f1} and ${f2} differ")
  endif()
endfunction()

# cone_ice: 16086 steps; a checkpoint at step 9000 (a multiple of the 25-step migrations: the
# same neighbour-list builds as a run without), frames every 4000 steps
run_ranks(1 "${BIN}/cone_ice" "${WORK}/cone_np1" ${tiny})
run_ranks(2 "${BIN}/cone_ice" "${WORK}/cone_np2" ${tiny} --checkpoint-every 9000 --vtk-every 4000)
same_hash(cone_ice "${WORK}/cone_np1" "${WORK}/cone_np2" h)
same_file(cone_ice "${WORK}/cone_np1/loads.csv" "${WORK}/cone_np2/loads.csv")
file(STRINGS "${WORK}/cone_np1/loads.csv" rows)
list(LENGTH rows n)
if(n LESS 100)
  message(FATAL_ERROR "programs: cone_ice's loads.csv has ${n} lines")
endif()
file(GLOB frames "${WORK}/cone_np2/vtk/particles_*.vtp")
list(LENGTH frames nf)
if(NOT nf EQUAL 4 OR NOT EXISTS "${WORK}/cone_np2/particles.pvd")
  message(FATAL_ERROR "programs: cone_ice on 2 ranks wrote ${nf} particle frames, not 4")
endif()
file(COPY_FILE "${WORK}/cone_np2/checkpoint.ickp" "${WORK}/cone_9000.ickp")
run_ranks(1 "${BIN}/cone_ice" "${WORK}/cone_restart_np1" ${tiny} --checkpoint-every 9000
          --restart "${WORK}/cone_9000.ickp")
same_hash(cone_ice "${WORK}/cone_np1" "${WORK}/cone_restart_np1" hr)
same_file(cone_ice "${WORK}/cone_np1/loads.csv" "${WORK}/cone_restart_np1/loads.csv")
file(READ "${WORK}/cone_restart_np1/summary.json" json)
if(NOT json MATCHES "\"restart_step\": 9000")
  message(FATAL_ERROR "programs: cone_ice's restart did not start at step 9000")
endif()
message(STATUS "cone_ice: state hash ${h} and loads.csv (${n} lines) the same on 1 rank, on 2 "
               "(checkpoints, ${nf} frames) and restarted on 1 from the 2 ranks' step 9000")

# cone_ice with a compliant cone (the mount moves alike on every rank, under the load summed
# inside the step): the same, response.csv too, across a restart on another rank count; the
# mount's energies booked once (rank 0's), so the same digits as on 1 rank
set(compliant ${tiny} --structure-frequency 5 --structure-mass 2000)
run_ranks(1 "${BIN}/cone_ice" "${WORK}/mount_np1" ${compliant})
run_ranks(2 "${BIN}/cone_ice" "${WORK}/mount_np2" ${compliant} --checkpoint-every 9000)
file(COPY_FILE "${WORK}/mount_np2/checkpoint.ickp" "${WORK}/mount_9000.ickp")
run_ranks(1 "${BIN}/cone_ice" "${WORK}/mount_restart_np1" ${compliant} --checkpoint-every 9000
          --restart "${WORK}/mount_9000.ickp")
same_hash(cone_ice "${WORK}/mount_np1" "${WORK}/mount_np2" m)
same_hash(cone_ice "${WORK}/mount_np1" "${WORK}/mount_restart_np1" mr)
foreach(run IN ITEMS mount_np2 mount_restart_np1)
  foreach(csv IN ITEMS loads.csv response.csv)
    same_file(cone_ice "${WORK}/mount_np1/${csv}" "${WORK}/${run}/${csv}")
  endforeach()
endforeach()
file(READ "${WORK}/mount_np1/summary.json" j1)
file(READ "${WORK}/mount_np2/summary.json" j2)
foreach(key IN ITEMS energy_structure_kinetic_j energy_structure_spring_j
                     energy_dissipated_structure_j)
  string(REGEX MATCH "\"${key}\": ([-0-9.e+]+)" _ "${j1}")
  set(v1 "${CMAKE_MATCH_1}")
  string(REGEX MATCH "\"${key}\": ([-0-9.e+]+)" _ "${j2}")
  if(v1 STREQUAL "" OR NOT v1 STREQUAL CMAKE_MATCH_1)
    message(FATAL_ERROR "programs: cone_ice's ${key} is '${v1}' on 1 rank, '${CMAKE_MATCH_1}' on 2")
  endif()
endforeach()
message(STATUS "cone_ice, compliant cone: state hash ${m}, loads.csv and response.csv the same on "
               "1 rank, on 2 and restarted on 1; the mount's energies as on 1 rank")

# cone_ice --inflow (ice enters upstream, leaves downstream: BondedRun::reshape at each event)
# on a sheet 0.8 m long for 1 s (the sheet travels its own length): the same on 1 and 2 ranks and
# restarted on 1 from the 2 ranks' step 25000
set(open ${scene} --duration 1.0 --inflow --sheet-length 0.8 --sheet-width 1.2
         --outflow-distance 0.6 --checkpoint-every 25000)
run_ranks(1 "${BIN}/cone_ice" "${WORK}/open_np1" ${open})
run_ranks(2 "${BIN}/cone_ice" "${WORK}/open_np2" ${open})
file(COPY_FILE "${WORK}/open_np2/checkpoint.ickp" "${WORK}/open_25000.ickp")
run_ranks(1 "${BIN}/cone_ice" "${WORK}/open_restart_np1" ${open} --restart
          "${WORK}/open_25000.ickp")
same_hash(cone_ice "${WORK}/open_np1" "${WORK}/open_np2" o)
same_hash(cone_ice "${WORK}/open_np1" "${WORK}/open_restart_np1" or)
same_file(cone_ice "${WORK}/open_np1/loads.csv" "${WORK}/open_np2/loads.csv")
same_file(cone_ice "${WORK}/open_np1/loads.csv" "${WORK}/open_restart_np1/loads.csv")
file(READ "${WORK}/open_np2/summary.json" jo)
string(REGEX MATCH "\"energy_carried_in_j\": ([-0-9.e+]+)" _ "${jo}")
if(NOT CMAKE_MATCH_1 GREATER 1)  # ice entered (41.9 J on this scene)
  message(FATAL_ERROR "programs: cone_ice --inflow on 2 ranks carried in '${CMAKE_MATCH_1}' J")
endif()
message(STATUS "cone_ice --inflow: state hash ${o} and loads.csv the same on 1 rank, on 2 and "
               "restarted on 1 (${CMAKE_MATCH_1} J carried in)")

# multi_leg: two legs 0.9 m apart, then the isolated cone
set(jacket ${scene} --spacing 0.9 --duration 0.3)
run_ranks(1 "${BIN}/multi_leg" "${WORK}/jacket_np1" ${jacket})
run_ranks(2 "${BIN}/multi_leg" "${WORK}/jacket_np2" ${jacket})
same_hash(multi_leg "${WORK}/jacket_np1" "${WORK}/jacket_np2" j)
foreach(csv IN ITEMS loads_leg1.csv loads_leg2.csv loads_isolated.csv)
  same_file(multi_leg "${WORK}/jacket_np1/${csv}" "${WORK}/jacket_np2/${csv}")
endforeach()
message(STATUS "multi_leg: state hash ${j} and the legs' and the isolated cone's CSVs the same "
               "on 1 and 2 ranks")

set(plate --nx 24 --ny 16 --steps 1500 --threads 1 --quiet)
run_ranks(1 "${BIN}/benchmark_plate" "${WORK}/plate_np1" ${plate})
run_ranks(2 "${BIN}/benchmark_plate" "${WORK}/plate_np2" ${plate})
same_hash(benchmark_plate "${WORK}/plate_np1" "${WORK}/plate_np2" p)
message(STATUS "benchmark_plate: state hash ${p} on 1 and 2 ranks")
