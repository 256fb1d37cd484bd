# The pure libraries of aftc (no DDS), one target per area, dependencies in one direction:
#
#   config   errors, YAML fields, vehicle parameters, component settings
#   model    half-car, state space, discretization, gains types, ISO 2631 weighting  (-> config)
#   design   syntheses (SLICOT, DSDP), norms, verification, gains files             (-> model)
#   runtime  plant/observer/controller cores, CVODE integrator, roads, faults       (-> model)
#   sim      scenarios, the single-process run, metrics, reports          (-> runtime, design)
#   study    the comfort design comparison                                          (-> sim)
#   dds      the thin DDS layer: generated types, participant, endpoints         (-> runtime)
#
# design and runtime never include each other: the cores take their gains as model types.
# Each area keeps its headers under <area>/include/aftc/<area>/.
function(aftc_area name)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(aftc_${name} ${A_SOURCES})
  target_include_directories(aftc_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include>)
  target_link_libraries(aftc_${name} PUBLIC ${A_PUBLIC} PRIVATE ${A_PRIVATE})
endfunction()

aftc_area(config
  SOURCES config/src/yaml_fields.cpp config/src/vehicle_config.cpp config/src/component_settings.cpp
  PUBLIC yaml-cpp)
aftc_area(model
  SOURCES model/src/state_space.cpp model/src/halfcar_model.cpp model/src/discretize.cpp model/src/sampled_gains.cpp
          model/src/iso2631.cpp
  PUBLIC aftc_config Eigen3::Eigen)
aftc_area(design
  SOURCES design/src/hinf_norm.cpp design/src/controller_synthesis.cpp design/src/comfort_synthesis.cpp design/src/body_acceleration_gain.cpp
          design/src/observer_synthesis.cpp design/src/observer_lmi.cpp design/src/design.cpp design/src/gains_file.cpp
          design/src/single_actuator.cpp design/src/single_actuator_comfort.cpp design/src/matrix_yaml.cpp
          design/src/user_gains.cpp
          design/src/anti_windup.cpp design/src/riccati.cpp design/src/wheelbase_preview.cpp design/src/gains_preview.cpp
  PUBLIC aftc_model
  PRIVATE nlohmann_json::nlohmann_json ${SLICOT_LIBRARY} ${DSDP_LIBRARY} ${LAPACK_LIBRARIES} gfortran m)
target_include_directories(aftc_design PRIVATE ${DSDP_INCLUDE_DIR})
aftc_area(runtime
  SOURCES runtime/src/ode_integrator.cpp runtime/src/exact_integrator.cpp runtime/src/plant_core.cpp runtime/src/observer_core.cpp
          runtime/src/controller_core.cpp runtime/src/isolation_pipeline.cpp runtime/src/fault_isolation.cpp runtime/src/single_actuator_control.cpp runtime/src/wheelbase_preview.cpp runtime/src/wheelbase_delay.cpp runtime/src/road.cpp runtime/src/fault_schedule.cpp
  PUBLIC aftc_model
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
aftc_area(sim
  SOURCES sim/src/scenario.cpp sim/src/sweep.cpp sim/src/batch_summary.cpp sim/src/simulation.cpp sim/src/case_metrics.cpp sim/src/metrics.cpp
          sim/src/run_report.cpp sim/src/record_columns.cpp sim/src/mat_recording.cpp sim/src/shard.cpp
  PUBLIC aftc_runtime aftc_design nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MATIO)
aftc_area(study
  SOURCES study/src/comfort_compare.cpp
  PUBLIC aftc_sim)

add_subdirectory(dds)
