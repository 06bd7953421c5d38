# multi_leg: level ice drifting against a jacket of 2-4 upward-breaking cones (Di et al. 2017,
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_multi_leg LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(multi_leg MPI)
