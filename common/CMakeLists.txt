# Pure libraries (no DDS): model, design, verification, configuration.
add_library(aftc_design
  src/state_space.cpp
  src/yaml_fields.cpp
  src/vehicle_config.cpp
  src/component_settings.cpp
  src/halfcar_model.cpp
  src/hinf_norm.cpp
  src/controller_synthesis.cpp
  src/comfort_synthesis.cpp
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
  PUBLIC nlohmann_json::nlohmann_json PRIVATE ${SLICOT_LIBRARY} ${DSDP_LIBRARY} ${LAPACK_LIBRARIES} gfortran m)
target_sources(aftc_design PRIVATE src/ode_integrator.cpp src/plant_core.cpp src/observer_core.cpp src/controller_core.cpp src/scenario.cpp src/simulation.cpp src/run_report.cpp src/comfort_compare.cpp)
target_link_libraries(aftc_design PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
target_sources(aftc_design PRIVATE src/road.cpp src/fault_schedule.cpp src/metrics.cpp)
add_subdirectory(dds)
