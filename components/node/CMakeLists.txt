# aftc-node: plant, observer and controller nodes (any of them) in one process.
add_library(aftc_composition STATIC composition.cpp)
target_link_libraries(aftc_composition PUBLIC aftc_config)
target_include_directories(aftc_composition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(aftc-node main.cpp)
target_link_libraries(aftc-node PRIVATE aftc_composition aftc_plant_node aftc_observer_node aftc_controller_node)
