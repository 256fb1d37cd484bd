find_package(Threads REQUIRED)
add_executable(aftc-sim main.cpp batch.cpp)
target_link_libraries(aftc-sim PRIVATE aftc_sim CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
