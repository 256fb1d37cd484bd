add_executable(aftc-observer main.cpp observer_node.cpp)
target_link_libraries(aftc-observer PRIVATE aftc_component)
