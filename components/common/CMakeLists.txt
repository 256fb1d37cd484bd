# Shared process helpers of the aftc executables (options, signals, logging, exit codes).
add_library(aftc_component STATIC process.cpp)
target_link_libraries(aftc_component PUBLIC aftc_dds aftc_sim CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(aftc_component PUBLIC AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
