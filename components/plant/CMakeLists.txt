# The node as a library of its own, so that the in-process DDS tests can drive it.
add_library(aftc_plant_node STATIC plant_node.cpp plant_commands.cpp plant_health.cpp plant_options.cpp)
target_link_libraries(aftc_plant_node PUBLIC aftc_component)
target_include_directories(aftc_plant_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(aftc-plant main.cpp)
target_link_libraries(aftc-plant PRIVATE aftc_plant_node)
