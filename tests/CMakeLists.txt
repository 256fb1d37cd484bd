# Every GoogleTest binary prints a skipped test's reason as its last line (skip_reasons.cpp).
add_library(aftc_skip_reasons OBJECT skip_reasons.cpp)
target_link_libraries(aftc_skip_reasons PUBLIC GTest::gtest)

# Tier 1: pure unit tests (no DDS).
file(GLOB_RECURSE AFTC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(aftc_unit_tests ${AFTC_UNIT_TEST_SOURCES})
target_link_libraries(aftc_unit_tests PRIVATE aftc_skip_reasons aftc_study aftc_run_lifecycle aftc_dashboard_core aftc_supervisor_core aftc_composition spdlog::spdlog
                      GTest::gtest_main PkgConfig::MATIO)  # MATIO: reads the MAT recordings back
# Pure parts of the components (no DDS), e.g. components/plant/realtime_schedule.hpp.
target_include_directories(aftc_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/components)
target_compile_definitions(aftc_unit_tests PRIVATE
  AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AFTC_DESIGN_EXE="$<TARGET_FILE:aftc-design>")
include(GoogleTest)
gtest_discover_tests(aftc_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The aftc-design CLI end to end (exit codes, report, gains file).
add_test(NAME cli.aftc_design
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aftc-design> -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_design -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_aftc_design.cmake)
set_tests_properties(cli.aftc_design PROPERTIES LABELS cli)
add_test(NAME cli.aftc_design_compare
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aftc-design> -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_design_compare -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_aftc_design_compare.cmake)
set_tests_properties(cli.aftc_design_compare PROPERTIES LABELS cli TIMEOUT 300)

# The paper's studies end to end (single process, no DDS): the claims of docs/results.md.
add_executable(aftc_study_tests study/test_paper_study.cpp study/test_shipped_scenarios.cpp study/test_fault_tolerance.cpp
               study/test_isolation.cpp study/test_takeover.cpp study/test_preview.cpp)
target_link_libraries(aftc_study_tests PRIVATE aftc_skip_reasons aftc_sim GTest::gtest_main)
target_compile_definitions(aftc_study_tests PRIVATE AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(aftc_study_tests PROPERTIES LABELS study DISCOVERY_TIMEOUT 60)

add_test(NAME cli.aftc_sim
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aftc-sim> -DDESIGN=$<TARGET_FILE:aftc-design> -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_sim -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_aftc_sim.cmake)
set_tests_properties(cli.aftc_sim PROPERTIES LABELS cli)
# SIGINT during a long case: exit 130 within 10 s, report.json and the CSVs of what ran.
add_test(NAME cli.aftc_sim_sigint
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aftc-sim> -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_sim_sigint -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_aftc_sim_sigint.cmake)
set_tests_properties(cli.aftc_sim_sigint PROPERTIES LABELS cli TIMEOUT 180)

# Figures like the paper's 4-9 from a run directory (python3-matplotlib).
add_test(NAME cli.plots
  COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:aftc-sim> -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_plots -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plots.cmake)
set_tests_properties(cli.plots PROPERTIES LABELS cli)

# The random-road analysis of README (docs/random_road_analysis.py) on one seed.
add_test(NAME cli.random_road_analysis
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_random_road_analysis -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_random_road_analysis.cmake)
set_tests_properties(cli.random_road_analysis PROPERTIES LABELS cli TIMEOUT 120)

# Tier 2: in-process DDS tests.
add_executable(aftc_dds_tests dds/test_dds_inprocess.cpp dds/test_convert.cpp)
target_link_libraries(aftc_dds_tests PRIVATE aftc_skip_reasons aftc_dds GTest::gtest_main)
target_compile_definitions(aftc_dds_tests PRIVATE AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(aftc_dds_tests PROPERTIES LABELS dds DISCOVERY_TIMEOUT 60)
# The nodes themselves, fed over DDS in process (the observer's lost-sample rules against the
# pure core; run control, lockstep stepping, commands against the pure core, joining a run).
add_executable(aftc_node_tests dds/test_observer_node.cpp dds/test_nodes.cpp dds/test_runner.cpp)
target_link_libraries(aftc_node_tests PRIVATE aftc_skip_reasons aftc_observer_node aftc_plant_node aftc_controller_node GTest::gtest_main)
target_compile_definitions(aftc_node_tests PRIVATE AFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(aftc_node_tests PROPERTIES LABELS dds DISCOVERY_TIMEOUT 60)

# Tier 3: multi-process tests over loopback DDS, each with its own domain id and topic prefix.
add_executable(aftc-test-rogue-sensor dds/rogue_sensor.cpp)
target_link_libraries(aftc-test-rogue-sensor PRIVATE aftc_dds)
add_executable(aftc-test-rogue dds/rogue_participant.cpp)
target_link_libraries(aftc-test-rogue PRIVATE aftc_dds)
set(AFTC_DDS_TEST_DOMAIN 60)
foreach(t lockstep_equals_sim realtime_inject stopped_writer supervisor_cli controller_lost observer_lost recording_survives_kill second_controller bad_samples
          detection_bounds plant_lost supervisor_lost run_control plant_failure realtime_isolation plant_replaced)
  add_test(NAME dds.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_${t}.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${AFTC_DDS_TEST_DOMAIN})
  set_tests_properties(dds.${t} PROPERTIES LABELS multiprocess TIMEOUT 300)
  math(EXPR AFTC_DDS_TEST_DOMAIN "${AFTC_DDS_TEST_DOMAIN} + 1")
endforeach()
# The same lockstep run with the comfort controller's gains (deploy/config/vehicle-comfort.yaml):
# the components run it unchanged, only the gains file differs.
add_test(NAME dds.lockstep_equals_sim_comfort
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_lockstep_equals_sim.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${AFTC_DDS_TEST_DOMAIN} ${PROJECT_SOURCE_DIR}/deploy/config/vehicle-comfort.yaml)
set_tests_properties(dds.lockstep_equals_sim_comfort PROPERTIES LABELS multiprocess TIMEOUT 300)
math(EXPR AFTC_DDS_TEST_DOMAIN "${AFTC_DDS_TEST_DOMAIN} + 1")
# The shipped fault scenarios beyond the paper's, in lockstep over DDS, each equal to aftc-sim.
foreach(s loss-of-effectiveness stuck-rear iso-class-a ramp-then-stuck stuck-rear-takeover)
  add_test(NAME dds.lockstep_equals_sim_${s}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_lockstep_equals_sim.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${AFTC_DDS_TEST_DOMAIN} "" ${PROJECT_SOURCE_DIR}/deploy/scenarios/${s}.yaml)
  set_tests_properties(dds.lockstep_equals_sim_${s} PROPERTIES LABELS multiprocess TIMEOUT 300)
  math(EXPR AFTC_DDS_TEST_DOMAIN "${AFTC_DDS_TEST_DOMAIN} + 1")
endforeach()
# The real-actuator scenarios (their own vehicle files: the gains are designed for them): the
# lagged actuator modelled by the observer, the comfort controller's anti-windup on a stuck one.
foreach(pair "hydraulic-random:vehicle-hydraulic" "comfort-stuck-rear-bump:vehicle-comfort" "preview-random:vehicle-preview"
             "preview-stuck-front:vehicle-preview")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 s)
  list(GET pair 1 v)
  add_test(NAME dds.lockstep_equals_sim_${s}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_lockstep_equals_sim.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${AFTC_DDS_TEST_DOMAIN} ${PROJECT_SOURCE_DIR}/deploy/config/${v}.yaml ${PROJECT_SOURCE_DIR}/deploy/scenarios/${s}.yaml)
  set_tests_properties(dds.lockstep_equals_sim_${s} PROPERTIES LABELS multiprocess TIMEOUT 300)
  math(EXPR AFTC_DDS_TEST_DOMAIN "${AFTC_DDS_TEST_DOMAIN} + 1")
endforeach()

# The wheelbase preview live over DDS: its status, the believed speed and on/off by mode commands.
add_test(NAME dds.preview_live
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_preview_live.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${AFTC_DDS_TEST_DOMAIN} ${PROJECT_SOURCE_DIR}/deploy/config/vehicle-preview.yaml)
set_tests_properties(dds.preview_live PROPERTIES LABELS multiprocess TIMEOUT 300)
math(EXPR AFTC_DDS_TEST_DOMAIN "${AFTC_DDS_TEST_DOMAIN} + 1")

# Process layouts (aftc-node, `launch --layout`): domains 170-179. The lockstep run equals aftc-sim
# in each layout; a killed ECU process (observer and controller) puts the plant in the safe state.
set(AFTC_LAYOUT_TEST_DOMAIN 170)
foreach(layout separate ecu single)
  add_test(NAME dds.lockstep_equals_sim_layout_${layout}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_lockstep_equals_sim.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${AFTC_LAYOUT_TEST_DOMAIN} "" "" "" ${layout})
  set_tests_properties(dds.lockstep_equals_sim_layout_${layout} PROPERTIES LABELS multiprocess TIMEOUT 300)
  math(EXPR AFTC_LAYOUT_TEST_DOMAIN "${AFTC_LAYOUT_TEST_DOMAIN} + 1")
endforeach()
add_test(NAME dds.ecu_lost COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_ecu_lost.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 173)
add_test(NAME dds.node_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_node_cli.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 174)
set_tests_properties(dds.ecu_lost dds.node_cli PROPERTIES LABELS multiprocess TIMEOUT 300)
# RUN_SERIAL: it saturates both cores on purpose (a rate the composed layouts cannot keep).
add_test(NAME dds.composed_overload COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_composed_overload.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 175)
set_tests_properties(dds.composed_overload PROPERTIES LABELS multiprocess TIMEOUT 300 RUN_SERIAL TRUE)

# A user's own Controller I and observer gain (aftc-design --controller-file, docs/own_gains.md):
# refusals and aftc-sim runs, and a lockstep run over DDS of a static controller (domain 152).
# Studies over seeds (aftc-sim --seeds, sweep:) against single runs, bad studies, the exact integrator.
add_test(NAME cli.aftc_sim_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_aftc_sim_study.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.aftc_sim_study PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli.own_gains COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_own_gains.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.own_gains PROPERTIES LABELS cli TIMEOUT 300)
# docs/own_gains_example.m writes K.yaml from an Octave ss object (skipped without octave-control).
add_test(NAME cli.octave_controller COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_octave_controller.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.octave_controller PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
# MAT recordings in Octave against the CSVs and report.json: aftc-sim (both, mat, a failing
# plant, SIGINT) and supervisor run --format mat over DDS (domain 185; skipped without octave).
add_test(NAME cli.mat_recording
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mat_recording.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 185)
set_tests_properties(cli.mat_recording PROPERTIES LABELS "cli;multiprocess" TIMEOUT 600 SKIP_RETURN_CODE 77)
add_test(NAME dds.lockstep_equals_sim_own_controller
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_lockstep_equals_sim.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          152 "" "" ${CMAKE_CURRENT_SOURCE_DIR}/cli/skyhook.yaml)
set_tests_properties(dds.lockstep_equals_sim_own_controller PROPERTIES LABELS multiprocess TIMEOUT 300)

# Components of another DDS implementation (Cyclone DDS: examples/, docs/interface.md), when it
# is installed: domains 150-159. Without it the same tests report a skip (77) naming what is missing.
set(AFTC_INTEROP_TESTS dds.cyclone_controller dds.interop_mismatches dds.cyclone_controller_own_controller)
if(NOT AFTC_HAVE_CYCLONE)
  foreach(t ${AFTC_INTEROP_TESTS})
    add_test(NAME ${t} COMMAND sh -c "echo \"SKIP: $1 not installed (deploy/setup.sh installs it)\"; exit 77" sh
             "${AFTC_CYCLONE_MISSING}")
  endforeach()
  set_tests_properties(${AFTC_INTEROP_TESTS} PROPERTIES LABELS "multiprocess;interop" SKIP_RETURN_CODE 77)
else()
  find_package(CycloneDDS REQUIRED)
  idlc_generate(TARGET aftc_probe_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/interop/probe_types.idl DEFAULT_EXTENSIBILITY final)
  add_executable(aftc-interop-probe interop/cyclone_probe.c)
  target_link_libraries(aftc-interop-probe PRIVATE aftc_cyclone_types aftc_probe_types CycloneDDS::ddsc)
  target_compile_definitions(aftc-interop-probe PRIVATE _DEFAULT_SOURCE)
  add_test(NAME dds.cyclone_controller COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_cyclone_controller.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 150)
  add_test(NAME dds.interop_mismatches COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop/test_mismatches.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 151)
  set_tests_properties(dds.cyclone_controller dds.interop_mismatches PROPERTIES LABELS "multiprocess;interop" TIMEOUT 300)
  # The same with a user's static controller (order 0: the example holds any order).
  add_test(NAME dds.cyclone_controller_own_controller
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_cyclone_controller.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 153
            "" "" ${CMAKE_CURRENT_SOURCE_DIR}/cli/skyhook.yaml)
  set_tests_properties(dds.cyclone_controller_own_controller PROPERTIES LABELS "multiprocess;interop" TIMEOUT 300)
endif()

# Timing: deadline monitoring cross-checked against the recorded stamps, two vehicles on one
# domain (domains 190-199).
add_test(NAME dds.deadline_crosscheck COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_deadline_crosscheck.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 190)
add_test(NAME dds.fleet COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_fleet.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 191)
add_test(NAME dds.fleet_node COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_fleet_node.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 192)
set_tests_properties(dds.deadline_crosscheck dds.fleet dds.fleet_node PROPERTIES LABELS multiprocess TIMEOUT 300)

# Several hosts and DDS Security: domains 100-129.
add_test(NAME dds.security COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_security.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 100)
set_tests_properties(dds.security PROPERTIES LABELS "multiprocess;security" TIMEOUT 300)
# Needs root (network namespaces): skipped (exit 77) otherwise.
add_test(NAME dds.multihost COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_multihost.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 101)
set_tests_properties(dds.multihost PROPERTIES LABELS "multiprocess;multihost" TIMEOUT 400 SKIP_RETURN_CODE 77)

# The live dashboard (aftc-supervisor dashboard): domains 160-169. Over HTTP (stream, controls,
# 401/400/413, read-only, replay) and in headless chromium (skipped, 77, only without chromium,
# chromium-driver or python3-selenium; deploy/setup.sh installs them).
add_test(NAME dds.dashboard_http COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_dashboard_http.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 160)
set_tests_properties(dds.dashboard_http PROPERTIES LABELS "multiprocess;dashboard" TIMEOUT 300)
add_test(NAME dds.dashboard_browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_dashboard_browser.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 161)
# RUN_SERIAL: chromium beside another multi-process test starves the page's script on 2 cores
# (selenium calls then take tens of seconds); alone it takes about 15 s.
set_tests_properties(dds.dashboard_browser PROPERTIES LABELS "multiprocess;dashboard;browser" TIMEOUT 300 SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE)

add_test(NAME deploy.tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/test_deploy_tools.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.tools PROPERTIES LABELS deploy TIMEOUT 120 SKIP_RETURN_CODE 77)
# An installation (cmake --install, moved elsewhere) runs on its own files: design and a short
# lockstep run over DDS (domain 140) from PREFIX/share/aftc, never from the source tree.
add_test(NAME dds.bench_ping COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/test_bench_ping.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 141)
set_tests_properties(dds.bench_ping PROPERTIES LABELS multiprocess TIMEOUT 180)
add_test(NAME deploy.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 140)
set_tests_properties(deploy.install PROPERTIES LABELS deploy TIMEOUT 300)
# cpack -G DEB: the package's files and Depends line; as root, apt-get install and remove of it.
add_test(NAME deploy.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/test_deb.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.deb PROPERTIES LABELS deploy TIMEOUT 300 SKIP_RETURN_CODE 77)

# A campaign on a private one-node Slurm cluster (deploy/slurm/): 4 array tasks and the merge
# equal the single-host study byte for byte; a task cancelled mid-run is named with its runs and
# --resume re-runs only its shard. Root and slurm-wlm/munge only, skipped (77) otherwise.
add_test(NAME deploy.slurm_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/test_slurm_campaign.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.slurm_campaign PROPERTIES LABELS "deploy;slurm" TIMEOUT 240 SKIP_RETURN_CODE 77)

# libFuzzer over the config/scenario/gains parsers and the sample handling (clang + ASan, a
# separate build), bounded in time; crashes found are fixed and kept in tests/fuzz/regressions/.
add_test(NAME fuzz.parsers_and_samples
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} 30000)
# RUN_SERIAL: its clang build must not steal the cores from the real-time tests.
set_tests_properties(fuzz.parsers_and_samples PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)

# The shape of the source tree: layering of common/, file and function lengths, the words users
# read (tests/structure/check_structure.py; its self-test plants one violation of each rule).
add_test(NAME structure.self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_structure.py --self-test)
add_test(NAME structure.source_tree COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_structure.py ${PROJECT_SOURCE_DIR})
set_tests_properties(structure.self_test structure.source_tree PROPERTIES LABELS structure)
