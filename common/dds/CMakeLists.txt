# The thin DDS layer: types generated from idl/ by fastddsgen at build time, the participant and
# typed endpoints. Everything DDS lives here and in the component nodes, nothing in the pure areas.
find_package(fastcdr QUIET)
aftc_require(fastcdr_FOUND "Fast CDR" libfastcdr-dev)
find_package(fastrtps 2.9 QUIET)
aftc_require(fastrtps_FOUND "Fast DDS 2.9" libfastrtps-dev)
find_program(FASTDDSGEN fastddsgen)
aftc_require(FASTDDSGEN "fastddsgen" fastddsgen)

set(AFTC_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${AFTC_GEN_DIR})
set(AFTC_IDL ${PROJECT_SOURCE_DIR}/idl/aftc.idl)
set(AFTC_GEN_SOURCES ${AFTC_GEN_DIR}/aftc.cxx ${AFTC_GEN_DIR}/aftcPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${AFTC_GEN_SOURCES} ${AFTC_GEN_DIR}/aftc.h ${AFTC_GEN_DIR}/aftcPubSubTypes.h
  COMMAND ${FASTDDSGEN} -cs -replace -d ${AFTC_GEN_DIR} -I ${PROJECT_SOURCE_DIR}/idl ${AFTC_IDL}
  DEPENDS ${AFTC_IDL}
  COMMENT "fastddsgen: generating aftc DDS types from idl/aftc.idl"
  VERBATIM)

# The run control's wire values and checks (aftc/dds/run_control.hpp): no generated types and no
# DDS, for pure code (the nodes' run lifecycle).
add_library(aftc_dds_wire INTERFACE)
target_include_directories(aftc_dds_wire INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

find_package(OpenSSL QUIET)
aftc_require(OpenSSL_FOUND "OpenSSL" libssl-dev)

add_library(aftc_dds src/participant.cpp src/security.cpp src/topics.cpp src/convert.cpp src/vehicle_filter.cpp ${AFTC_GEN_SOURCES})
target_include_directories(aftc_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${AFTC_GEN_DIR})
target_link_libraries(aftc_dds PUBLIC aftc_dds_wire aftc_runtime fastrtps fastcdr PRIVATE OpenSSL::Crypto)
# Generated code: keep our warnings for our files only.
set_source_files_properties(${AFTC_GEN_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
