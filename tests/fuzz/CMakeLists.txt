# libFuzzer targets over the input parsers and the sample handling. A separate CMake project,
# configured with clang++ by tests/fuzz/run_fuzz.sh (CTest test `fuzz.parsers`).
cmake_minimum_required(VERSION 3.22)
project(aftc_fuzz LANGUAGES C CXX Fortran)
set(CMAKE_CXX_STANDARD 17)
set(AFTC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
list(APPEND CMAKE_MODULE_PATH ${AFTC}/common/cmake)
set(AFTC_BUILD_TESTS OFF)
include(AftcDependencies)
file(GLOB AFTC_SOURCES ${AFTC}/common/src/*.cpp)
add_library(aftc_fuzz_core STATIC ${AFTC_SOURCES})
target_include_directories(aftc_fuzz_core PUBLIC ${AFTC}/common/include PRIVATE ${DSDP_INCLUDE_DIR})
target_compile_options(aftc_fuzz_core PUBLIC -fsanitize=fuzzer-no-link,address -g -O1)
target_link_libraries(aftc_fuzz_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
  ${SLICOT_LIBRARY} ${DSDP_LIBRARY} ${LAPACK_LIBRARIES} gfortran m)
foreach(t config scenario gains sample)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE aftc_fuzz_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address)
endforeach()
