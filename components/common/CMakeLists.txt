# The nodes' run lifecycle and loop-rate meter (run_lifecycle.hpp, rate_meter.hpp): pure, no DDS
# and no clock, unit-tested on their own.
add_library(aftc_run_lifecycle STATIC run_lifecycle.cpp)
target_link_libraries(aftc_run_lifecycle PUBLIC aftc_dds_wire)
target_include_directories(aftc_run_lifecycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Shared process helpers of the aftc executables (options, signals, logging, exit codes).
add_library(aftc_component STATIC process.cpp)
target_link_libraries(aftc_component PUBLIC aftc_run_lifecycle aftc_dds aftc_sim CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(aftc_component PUBLIC AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
