add_executable(aftc-controller main.cpp controller_node.cpp)
target_link_libraries(aftc-controller PRIVATE aftc_component)
