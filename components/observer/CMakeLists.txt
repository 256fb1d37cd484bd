# The node as a library of its own, so that the in-process DDS tests can drive it.
add_library(aftc_observer_node STATIC observer_node.cpp observer_options.cpp)
target_link_libraries(aftc_observer_node PUBLIC aftc_component)
target_include_directories(aftc_observer_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(aftc-observer main.cpp)
target_link_libraries(aftc-observer PRIVATE aftc_observer_node)
