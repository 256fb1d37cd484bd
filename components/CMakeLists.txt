add_subdirectory(common)
add_subdirectory(design)
add_subdirectory(sim)
add_subdirectory(plant)
add_subdirectory(observer)
add_subdirectory(controller)
add_subdirectory(node)
add_subdirectory(supervisor)

# The executables of an installation; their default files come from <datadir>/aftc (deploy/).
install(TARGETS aftc-design aftc-sim aftc-plant aftc-observer aftc-controller aftc-node aftc-supervisor
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
