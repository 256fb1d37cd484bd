# docs/random_road_analysis.py (cmake -P) on one seed: it runs, writes its table, measures the
# road it drove at its ISO 8608 class, and rejects bad arguments with exit 2 naming them. Inputs: BUILD (build dir), SRC (source dir), WORK.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
python_test_setup("cmake -DBUILD=<build dir> -DSRC=<source dir> -DWORK=<scratch dir> -P test_random_road_analysis.cmake" BUILD SRC WORK)
set(script ${SRC}/docs/random_road_analysis.py)

expect_exit(0 ${PYTHON3} ${script} --build ${BUILD} --seeds 1 --out ${WORK}/analysis.md)
expect_contains("analysis output" "${last_out}" "| seed |" "\n| 1 | " "Bump study at the paper's fault size" "Superposition error")
# A figure against an independent expectation: the roughness measured on the road profile the
# run drove equals its ISO 8608 class's Gq(n0) = 16e-6 m^3 x 4^(class - A) (class C: 256e-6) within
# 5 %. The estimate averages 10^4 one-sample increments (statistical spread 1.4 %); a road off by a
# factor 2 (one- against two-sided white noise) or a wrong class or speed is far outside.
if(NOT last_out MATCHES "Road roughness[^\n]*seeds 1\\.\\.1: ([0-9]+)\\.([0-9]) \\(class ([A-H]): ")
  message(FATAL_ERROR "analysis output lacks the road roughness line:\n${last_out}")
endif()
set(measured_tenths "${CMAKE_MATCH_1}${CMAKE_MATCH_2}")
set(measured "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}e-6 m^3")
set(printed_class "${CMAKE_MATCH_3}")
file(STRINGS ${SRC}/deploy/scenarios/paper-random.yaml class_line REGEX "^  iso_class: [A-H]$")
string(REGEX REPLACE ".*: " "" class "${class_line}")
if(NOT printed_class STREQUAL class)
  message(FATAL_ERROR "the roughness line names class '${printed_class}', paper-random.yaml has '${class}'")
endif()
string(FIND "ABCDEFGH" "${class}" class_index)
math(EXPR expected "16 * (1 << (2 * ${class_index}))")  # Gq(n0) in 1e-6 m^3
math(EXPR expected_tenths "${expected} * 10")
math(EXPR low "${expected_tenths} * 95 / 100")
math(EXPR high "${expected_tenths} * 105 / 100")
if(measured_tenths LESS low OR measured_tenths GREATER high)
  message(FATAL_ERROR "road roughness ${measured} is not within 5 % of ISO 8608 class ${class}'s ${expected}e-6 m^3")
endif()
message(STATUS "road roughness ${measured}, ISO 8608 class ${class}: ${expected}e-6 m^3")
file(READ ${WORK}/analysis.md written)
if(NOT written STREQUAL last_out)
  message(FATAL_ERROR "--out file differs from stdout:\n${written}")
endif()

expect_exit(2 ${PYTHON3} ${script} --build ${BUILD} --seeds 0)
expect_contains("error for --seeds 0" "${last_err}" "--seeds" "0")
expect_exit(2 ${PYTHON3} ${script} --build ${WORK}/no-such-build)
expect_contains("error for a missing build dir" "${last_err}" "--build" "no-such-build")
message(STATUS "random_road_analysis.py checks passed")
