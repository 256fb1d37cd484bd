# docs/random_road_analysis.py (cmake -P) on one seed: it runs, writes its table, and rejects
# bad arguments with exit 2 naming them. Inputs: BUILD (build dir), SRC (source dir), WORK.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
python_test_setup("cmake -DBUILD=<build dir> -DSRC=<source dir> -DWORK=<scratch dir> -P test_random_road_analysis.cmake" BUILD SRC WORK)
set(script ${SRC}/docs/random_road_analysis.py)

expect_exit(0 ${PYTHON3} ${script} --build ${BUILD} --seeds 1 --out ${WORK}/analysis.md)
expect_contains("analysis output" "${last_out}" "| seed |" "\n| 1 | " "Bump study at the paper's fault size" "Superposition error")
file(READ ${WORK}/analysis.md written)
if(NOT written STREQUAL last_out)
  message(FATAL_ERROR "--out file differs from stdout:\n${written}")
endif()

expect_exit(2 ${PYTHON3} ${script} --build ${BUILD} --seeds 0)
expect_contains("error for --seeds 0" "${last_err}" "--seeds" "0")
expect_exit(2 ${PYTHON3} ${script} --build ${WORK}/no-such-build)
expect_contains("error for a missing build dir" "${last_err}" "--build" "no-such-build")
message(STATUS "random_road_analysis.py checks passed")
