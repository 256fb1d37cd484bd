# Finds every dependency of aftc among Debian 12 packages. A missing one stops the
# configuration with the name of the Debian package that provides it.

macro(aftc_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "aftc: ${what} not found. Install the Debian package: apt-get install ${package}")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
aftc_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(yaml-cpp QUIET)
aftc_require(yaml-cpp_FOUND "yaml-cpp" libyaml-cpp-dev)

find_package(nlohmann_json 3 QUIET)
aftc_require(nlohmann_json_FOUND "nlohmann-json" nlohmann-json3-dev)

find_package(spdlog QUIET)
aftc_require(spdlog_FOUND "spdlog" libspdlog-dev)

find_package(CLI11 QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
  aftc_require(CLI11_INCLUDE_DIR "CLI11" libcli11-dev)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  set_target_properties(CLI11::CLI11 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${CLI11_INCLUDE_DIR})
endif()

find_package(SUNDIALS 6 QUIET)
aftc_require(SUNDIALS_FOUND "SUNDIALS 6 (CVODE)" libsundials-dev)

# SLICOT has no CMake or pkg-config file on Debian; it needs LAPACK/BLAS and gfortran's runtime.
find_library(SLICOT_LIBRARY NAMES slicot)
aftc_require(SLICOT_LIBRARY "SLICOT" libslicot-dev)
find_package(LAPACK QUIET)
aftc_require(LAPACK_FOUND "LAPACK" liblapack-dev)

# DSDP 5.8: header dsdp/dsdp5.h, library libdsdp.so, no CMake/pkg-config file.
find_path(DSDP_INCLUDE_DIR dsdp/dsdp5.h)
find_library(DSDP_LIBRARY NAMES dsdp)
aftc_require(DSDP_INCLUDE_DIR "DSDP 5.8 headers" libdsdp-dev)
aftc_require(DSDP_LIBRARY "DSDP 5.8 library" libdsdp-dev)

# pkg-config finds matio (the MAT recordings MATLAB and Octave load) and cpp-httplib (the
# dashboard's HTTP server: Debian builds it as a library with its pkg-config file, and the compile
# definitions must match the library's).
find_package(PkgConfig QUIET)
aftc_require(PKG_CONFIG_FOUND "pkg-config" pkg-config)
pkg_check_modules(MATIO QUIET IMPORTED_TARGET matio)
aftc_require(MATIO_FOUND "matio" libmatio-dev)
pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
aftc_require(HTTPLIB_FOUND "cpp-httplib" libcpp-httplib-dev)

if(AFTC_BUILD_TESTS)
  find_package(GTest QUIET)
  aftc_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
