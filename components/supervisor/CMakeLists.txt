add_executable(aftc-supervisor main.cpp run.cpp launch.cpp stages.cpp supervisor.cpp)
target_link_libraries(aftc-supervisor PRIVATE aftc_component)
