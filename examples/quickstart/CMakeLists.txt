# The README's usage sketch, compiled as an example so it cannot rot: a bonded ice beam on two
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_quickstart LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(quickstart)
