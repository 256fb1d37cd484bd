# aftc-design --compare end to end (run with cmake -P): the table, compare.json's keys, the
# frequency response and its plot, and exit code 2 for bad options.
# Inputs: EXE (aftc-design), SRC (source dir), WORK (scratch dir, recreated).
if(NOT DEFINED EXE OR NOT DEFINED SRC OR NOT DEFINED WORK)
  message(FATAL_ERROR "usage: cmake -DEXE=<aftc-design> -DSRC=<source dir> -DWORK=<scratch dir> -P test_aftc_design_compare.cmake")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)

# The shortest comparison (10 s random roads): readable table on stdout, files written.
expect_exit(0 ${EXE} --compare --config ${SRC}/deploy/config/vehicle-comfort.yaml --duration 10 --out ${WORK}/cmp)
expect_contains("compare table" "${last_out}" "C_20kmh" "C_72kmh_delayed" "paper_bump" "iso_h2" "paper_hinf"
                "passive" "actuator_lag_10ms" "body_mass_plus_20pct" "simulation vs exact covariance")
file(READ ${WORK}/cmp/compare.json json)
expect_json_keys("compare.json" "${json}" rows designs iso_h2_vs_passive iso_h2_vs_passive_all_met robustness
                 simulation_vs_covariance rattle_space_m)
string(JSON nrows LENGTH "${json}" rows)
if(NOT nrows EQUAL 20)  # 5 road cases x 4 designs
  message(FATAL_ERROR "compare.json has ${nrows} rows, expected 20")
endif()
set(JSON_PATH rows 0)
expect_json_keys("compare.json rows[0]" "${json}" wk_rms vdv zs_ddot_rms phi_ddot_rms defl_rms defl_peak
                 defl_peak_vs_rattle tyre_load_rel_rms force_rms exact)
unset(JSON_PATH)
# Passive uses no force; the comfort design does.
string(JSON f_passive GET "${json}" rows 0 force_rms 0)
string(JSON f_h2 GET "${json}" rows 2 force_rms 0)
string(JSON name_h2 GET "${json}" rows 2 design)
if(NOT f_passive EQUAL 0 OR NOT f_h2 GREATER 1 OR NOT name_h2 STREQUAL "iso_h2")
  message(FATAL_ERROR "unexpected forces: passive ${f_passive}, ${name_h2} ${f_h2}")
endif()
file(STRINGS ${WORK}/cmp/frequency_response.csv csv_lines)
list(GET csv_lines 0 header)
if(NOT header STREQUAL "frequency_hz,passive,paper_hinf,iso_h2,iso_hinf")
  message(FATAL_ERROR "frequency_response.csv header: ${header}")
endif()
list(LENGTH csv_lines nlines)
if(nlines LESS 100)
  message(FATAL_ERROR "frequency_response.csv has only ${nlines} lines")
endif()

# The plot (python3-matplotlib; the script re-runs itself with /usr/bin/python3 if needed).
find_program(PYTHON3 NAMES python3)
if(PYTHON3)
  expect_exit(0 ${PYTHON3} ${SRC}/docs/plot_compare.py ${WORK}/cmp)
  file(SIZE ${WORK}/cmp/body_acceleration_gain.png size)
  if(size LESS_EQUAL 10240)
    message(FATAL_ERROR "body_acceleration_gain.png is only ${size} bytes")
  endif()
  file(MAKE_DIRECTORY ${WORK}/empty)
  expect_exit(2 ${PYTHON3} ${SRC}/docs/plot_compare.py ${WORK}/empty)
  string(FIND "${last_err}" "frequency_response.csv" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "plot_compare.py error does not name the missing file:\n${last_err}")
  endif()
endif()

# Bad options: exit 2.
expect_exit(2 ${EXE} --compare)                       # no --out directory
expect_exit(2 ${EXE} --compare --duration 5 --out ${WORK}/short)  # below 10 s
expect_exit(2 ${EXE} --compare --duration abc --out ${WORK}/nan)
file(WRITE ${WORK}/bad-method.yaml "design:\n  controller:\n    method: fuzzy\n")
expect_exit(2 ${EXE} --compare --config ${WORK}/bad-method.yaml --out ${WORK}/bad)
string(FIND "${last_err}" "design.controller.method" pos_field)
string(FIND "${last_err}" "fuzzy" pos_value)
if(pos_field EQUAL -1 OR pos_value EQUAL -1)
  message(FATAL_ERROR "unclear error for a bad method: ${last_err}")
endif()
file(WRITE ${WORK}/blocker "not a directory")
expect_exit(2 ${EXE} --compare --out ${WORK}/blocker)
message(STATUS "aftc-design --compare checks passed")

# SIGTERM during the simulations (an hour of random road): exit 130 within 10 s, nothing written.
find_program(PYTHON3 NAMES python3 REQUIRED)
expect_exit(130 ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/signal_after.py --text "aftc-design: simulating" --signal TERM
            --after 1 --start-timeout 120 --bound 10 --log ${WORK}/term -- ${EXE} --compare --duration 3600 --out ${WORK}/term_cmp)
file(READ ${WORK}/term.err err)
expect_contains("aftc-design stderr" "${err}" "interrupted")
if(EXISTS ${WORK}/term_cmp/compare.json OR EXISTS ${WORK}/term_cmp/frequency_response.csv)
  message(FATAL_ERROR "an interrupted comparison wrote its results")
endif()
