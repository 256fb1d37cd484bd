# Pure libraries (no DDS): model, design, verification, configuration.
add_library(aftc_design
  src/state_space.cpp
  src/yaml_fields.cpp
  src/vehicle_config.cpp
  src/halfcar_model.cpp
  src/hinf_norm.cpp
  src/controller_synthesis.cpp
  src/observer_synthesis.cpp
  src/observer_lmi.cpp
  src/discretize.cpp
  src/design.cpp
  src/gains_file.cpp
)
target_include_directories(aftc_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${DSDP_INCLUDE_DIR})
target_link_libraries(aftc_design
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json ${SLICOT_LIBRARY} ${DSDP_LIBRARY} ${LAPACK_LIBRARIES} gfortran m)
