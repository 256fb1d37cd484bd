# The node as a library of its own, so that the in-process DDS tests can drive it.
add_library(aftc_controller_node STATIC controller_node.cpp controller_options.cpp)
target_link_libraries(aftc_controller_node PUBLIC aftc_component)
target_include_directories(aftc_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(aftc-controller main.cpp)
target_link_libraries(aftc-controller PRIVATE aftc_controller_node)
