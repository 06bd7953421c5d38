# cone_ice: level ice drifting against a narrow upward-breaking cone (Di et al. 2017, section 4).
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_cone_ice LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(cone_ice MPI)
