# benchmark_plate: the standard bonded plate of shared/reference/benchmark_plate.md, the scene
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_benchmark_plate LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(benchmark_plate MPI)
