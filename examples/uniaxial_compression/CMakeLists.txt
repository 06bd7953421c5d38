# uniaxial_compression: the numerical uniaxial compression test of Di et al. 2017 (Ocean
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_uniaxial_compression LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(uniaxial_compression)
