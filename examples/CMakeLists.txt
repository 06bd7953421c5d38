# Example programs: one directory per program, examples/<name>/ with main.cpp and a
# CMakeLists.txt that also builds it on its own against an installed icedem
# (common/example.cmake). Executables go to <build>/bin.
set(ICEDEM_EXAMPLE_BIN_DIR "${CMAKE_BINARY_DIR}/bin")
file(GLOB _example_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS _example_dirs)
  if(NOT IS_DIRECTORY "${dir}" OR NOT EXISTS "${dir}/CMakeLists.txt")
    continue()
  endif()
  get_filename_component(name "${dir}" NAME)
  add_subdirectory("${dir}")
  # the regression tests run the example programs (ICEDEM_BIN_DIR)
  if(TARGET icedem_regression_tests)
    add_dependencies(icedem_regression_tests ${name})
  endif()
endforeach()

# The main job: the cone ice-load example on its default scene.
add_custom_target(run_cone_ice
  COMMAND "$<TARGET_FILE:cone_ice>" --out "${CMAKE_BINARY_DIR}/out/cone_ice"
  DEPENDS cone_ice
  WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
  USES_TERMINAL
  COMMENT "Running cone_ice (output in ${CMAKE_BINARY_DIR}/out/cone_ice)")
