# three_point_bending: the numerical three-point bending test of Di et al. 2017 (Ocean
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_three_point_bending LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(three_point_bending)
