add_executable(aftc-plant main.cpp plant_node.cpp)
target_link_libraries(aftc-plant PRIVATE aftc_component)
