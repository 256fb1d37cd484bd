# Benchmarks: built with the project, run by hand (not tests). See bench/RESULTS.md.
add_executable(aftc-bench-design bench_design.cpp)
target_link_libraries(aftc-bench-design PRIVATE aftc_design)
