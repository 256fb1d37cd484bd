add_executable(aftc-design main.cpp compare.cpp report.cpp user.cpp)
target_link_libraries(aftc-design PRIVATE aftc_study CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
