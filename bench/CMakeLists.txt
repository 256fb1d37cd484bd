# Benchmarks: built with the project, run by hand (not tests). See bench/RESULTS.md.
add_executable(aftc-bench-design bench_design.cpp)
target_link_libraries(aftc-bench-design PRIVATE aftc_design)
add_executable(aftc-bench-sim bench_sim.cpp)
target_link_libraries(aftc-bench-sim PRIVATE aftc_sim)
target_compile_definitions(aftc-bench-sim PRIVATE AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The DDS floor: round trip of a sample-sized message with aftc's QoS profiles and transport.
add_executable(aftc-bench-ping bench_ping.cpp)
target_link_libraries(aftc-bench-ping PRIVATE aftc_component nlohmann_json::nlohmann_json)
# A fleet's vehicles kept apart by aftc's content filter, by partitions, or not at all (readers drop).
add_executable(aftc-bench-vehicle-filter bench_vehicle_filter.cpp)
target_link_libraries(aftc-bench-vehicle-filter PRIVATE aftc_component nlohmann_json::nlohmann_json)
# The supervisor's recorder: CPU per recorded sample (CSV, stamps, metrics, stage figures).
add_executable(aftc-bench-recorder bench_recorder.cpp)
target_link_libraries(aftc-bench-recorder PRIVATE aftc_supervisor_core)
