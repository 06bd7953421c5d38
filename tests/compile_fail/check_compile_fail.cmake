# A compile-fail test: SOURCE must not compile, and the compiler's output must contain the text
# of its first line's "// expect: ..." (the readable message of the static_assert it trips).
# -D SOURCE=... -D CXX=... -D INCLUDE=... -D EIGEN=...
file(STRINGS "${SOURCE}" first LIMIT_COUNT 1)
string(REGEX REPLACE "^// expect: " "" expect "${first}")
execute_process(
  COMMAND "${CXX}" -std=c++20 -fsyntax-only -I "${INCLUDE}" -isystem "${EIGEN}" "${SOURCE}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled, but it must not")
endif()
string(FIND "${err}${out}" "${expect}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${SOURCE}: the compiler did not say '${expect}':\n${err}")
endif()
message(STATUS "${SOURCE}: refused with '${expect}'")
