cmake_minimum_required(VERSION 3.22)
project(aftc VERSION 0.2.0 LANGUAGES C CXX Fortran)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AFTC_BUILD_TESTS "Build the test suite" ON)

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/common/cmake)
include(AftcDependencies)
# Installation layout (cmake --install BUILD --prefix P): executables in P/bin, their data in
# P/share/aftc, the documentation in P/share/doc/aftc.
include(GNUInstallDirs)

enable_testing()

add_subdirectory(common)
add_subdirectory(components)
add_subdirectory(examples)
add_subdirectory(deploy)
add_subdirectory(bench)
if(AFTC_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# cpack -G DEB: the Debian package of the installation above, prefix /usr.
include(AftcPackaging)
