# The nodes' run lifecycle and loop-rate meter (run_lifecycle.hpp, rate_meter.hpp): pure, no DDS
# and no clock, unit-tested on their own.
add_library(aftc_run_lifecycle STATIC run_lifecycle.cpp)
target_link_libraries(aftc_run_lifecycle PUBLIC aftc_dds_wire)
target_include_directories(aftc_run_lifecycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Shared process helpers of the aftc executables (options, signals, logging, exit codes) and the
# data directory lookup (data_dir.hpp), and the runner that drives the nodes (runner.hpp).
add_library(aftc_component STATIC process.cpp data_dir.cpp runner.cpp)
target_link_libraries(aftc_component PUBLIC aftc_run_lifecycle aftc_dds aftc_sim CLI11::CLI11 spdlog::spdlog)
# The data directory of an installation relative to its executables (GNUInstallDirs), and the
# one of the build tree: deploy/ of these sources.
file(RELATIVE_PATH AFTC_INSTALL_DATA_REL "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/aftc")
target_compile_definitions(aftc_component PRIVATE
  AFTC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/deploy" AFTC_INSTALL_DATA_REL="${AFTC_INSTALL_DATA_REL}")
