# Components written with another DDS implementation, from idl/aftc.idl and docs/interface.md
# alone: built when that implementation is installed (deploy/setup.sh installs it).
find_package(CycloneDDS QUIET)
find_package(cJSON QUIET)
if(CycloneDDS_FOUND AND cJSON_FOUND)
  add_subdirectory(cyclone-controller)
  set(AFTC_HAVE_CYCLONE ON PARENT_SCOPE)
else()
  message(STATUS "Cyclone DDS or cJSON not found: examples/cyclone-controller is not built")
  set(AFTC_HAVE_CYCLONE OFF PARENT_SCOPE)
endif()
