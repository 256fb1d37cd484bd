# The dashboard's pure parts (decimation, replay of a run directory, request checks, its
# configuration): no DDS and no HTTP, unit-tested on their own.
add_library(aftc_dashboard_core STATIC dashboard/decimator.cpp dashboard/replay.cpp dashboard/requests.cpp
  dashboard/dashboard_config.cpp fault_request.cpp)
target_link_libraries(aftc_dashboard_core PUBLIC aftc_component nlohmann_json::nlohmann_json)
target_include_directories(aftc_dashboard_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The recorder of a run's cases (streaming, bounded memory) and the stage figures: no DDS
# entity and no clock, unit-tested on their own.
add_library(aftc_supervisor_core STATIC case_recorder.cpp stages.cpp)
target_link_libraries(aftc_supervisor_core PUBLIC aftc_component nlohmann_json::nlohmann_json)
target_include_directories(aftc_supervisor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(aftc-supervisor main.cpp run.cpp launch.cpp supervisor.cpp
  dashboard/dashboard.cpp dashboard/live.cpp dashboard/server.cpp)
target_link_libraries(aftc-supervisor PRIVATE aftc_supervisor_core aftc_dashboard_core aftc_component PkgConfig::HTTPLIB)
