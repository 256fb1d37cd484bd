# libFuzzer targets over the input parsers and the sample handling. A separate CMake project,
# configured with clang++ by tests/fuzz/run_fuzz.sh (CTest test `fuzz.parsers`).
cmake_minimum_required(VERSION 3.22)
project(aftc_fuzz LANGUAGES C CXX Fortran)
set(CMAKE_CXX_STANDARD 17)
set(AFTC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
list(APPEND CMAKE_MODULE_PATH ${AFTC}/common/cmake)
set(AFTC_BUILD_TESTS OFF)
include(AftcDependencies)
set(AFTC_AREAS config model design runtime sim)
set(AFTC_SOURCES)
set(AFTC_INCLUDES)
# Sources no fuzzer links (the batch and recording formats, the designs no parser reaches): left
# out of the build, which dominates the test's time. A fuzzer that comes to need one fails to
# link, naming the symbol.
set(AFTC_NOT_FUZZED sim/src/batch_summary.cpp sim/src/mat_recording.cpp sim/src/record_columns.cpp
  sim/src/run_report.cpp sim/src/shard.cpp config/src/component_settings.cpp
  design/src/body_acceleration_gain.cpp design/src/user_gains.cpp)
foreach(area ${AFTC_AREAS})
  file(GLOB area_sources ${AFTC}/common/${area}/src/*.cpp)
  list(APPEND AFTC_SOURCES ${area_sources})
  list(APPEND AFTC_INCLUDES ${AFTC}/common/${area}/include)
endforeach()
foreach(source ${AFTC_NOT_FUZZED})
  list(REMOVE_ITEM AFTC_SOURCES ${AFTC}/common/${source})
endforeach()
add_library(aftc_fuzz_core STATIC ${AFTC_SOURCES})
target_include_directories(aftc_fuzz_core PUBLIC ${AFTC_INCLUDES} PRIVATE ${DSDP_INCLUDE_DIR})
# Line tables are enough for ASan's stack traces and much cheaper to build than full -g; the
# heavy headers are precompiled once (the build dominates the test's time).
target_compile_options(aftc_fuzz_core PUBLIC -fsanitize=fuzzer-no-link,address -gline-tables-only -O1)
target_precompile_headers(aftc_fuzz_core PRIVATE <Eigen/Dense> <yaml-cpp/yaml.h> <nlohmann/json.hpp>
  <string> <vector> <map> <functional> <memory> <stdexcept>)
target_link_libraries(aftc_fuzz_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
  ${SLICOT_LIBRARY} ${DSDP_LIBRARY} ${LAPACK_LIBRARIES} gfortran m)
foreach(t config scenario gains sample)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE aftc_fuzz_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address)
endforeach()
