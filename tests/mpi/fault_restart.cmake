# The fault test (fault_restart.cpp): a 4-rank run of the plate whose rank 1 is killed with
# SIGKILL at step 750 must fail; its last checkpoint (step 600) must then resume on 3 ranks to
# the hash of an uninterrupted run.
#   cmake -D MPIEXEC=... -D EXE=... -D FILE=... -P fault_restart.cmake
file(REMOVE "${FILE}")
execute_process(COMMAND "${MPIEXEC}" -np 4 --oversubscribe "${EXE}" fail "${FILE}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "fault_restart: the run that loses a rank exited 0\n${out}\n${err}")
endif()
if(NOT EXISTS "${FILE}")
  message(FATAL_ERROR "fault_restart: no checkpoint was left behind\n${out}\n${err}")
endif()
execute_process(COMMAND "${MPIEXEC}" -np 3 --oversubscribe "${EXE}" resume "${FILE}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fault_restart: the resumed run failed (exit ${rc})\n${out}\n${err}")
endif()
