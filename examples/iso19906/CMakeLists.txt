# iso19906: the standard's estimate of the ice action on an upward-breaking cone, both methods of
# Builds inside the icedem tree, or on its own against an installed icedem (common/example.cmake).
cmake_minimum_required(VERSION 3.20)
project(icedem_example_iso19906 LANGUAGES CXX)
include("${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake")
icedem_example(iso19906)
