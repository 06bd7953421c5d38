# Refuses test case names that Catch2 2.x's CTest discovery cannot carry: it reads the names as
# a CMake list, so ';' splits a name in two (each half then matches no test) and an unmatched
# '[' or ']' joins the names after it. -D EXES="exe1;exe2;..."
set(bad "")
foreach(exe IN LISTS EXES)
  execute_process(COMMAND "${exe}" --list-test-names-only
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # (Catch2 2.x exits with the number of names it listed)
  if(NOT rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "${exe} --list-test-names-only failed (${rc}): ${err}")
  endif()
  # one name per line; look at the raw text line by line (not as a CMake list)
  string(REGEX MATCHALL "[^\n]*[][;][^\n]*" hits "${out}")
  foreach(h IN LISTS hits)
    string(APPEND bad "  ${exe}: ${h}\n")
  endforeach()
endforeach()
if(NOT bad STREQUAL "")
  message(FATAL_ERROR "test names with ';', '[' or ']' (CTest discovery would cut them):\n${bad}")
endif()
message(STATUS "test names: none with ';', '[' or ']'")
