# aftc-sim stops on SIGINT within a case (cmake -P): a 600 s scenario is interrupted once its
# cases run; it must exit 130 within 10 s and leave report.json and the CSVs of what ran.
# Inputs: EXE (aftc-sim), SRC, WORK.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
python_test_setup("cmake -DEXE=aftc-sim -DSRC=repo -DWORK=dir -P test_aftc_sim_sigint.cmake" EXE SRC WORK)

file(WRITE ${WORK}/long.yaml "name: long\nvehicle: ${SRC}/deploy/config/vehicle.yaml\nduration_s: 600\n"
     "road: {type: random, speed_kmh: 72}\n"
     "fault: {events: [{t: 1, actuator: both, kind: offset, value: 2}]}\n")
expect_exit(130 ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/signal_after.py --text "aftc-sim: running" --signal INT --after 1
            --start-timeout 120 --bound 10 --log ${WORK}/sim -- ${EXE} --scenario ${WORK}/long.yaml --out ${WORK}/run)
file(READ ${WORK}/sim.err err)
expect_contains("aftc-sim stderr" "${err}" "interrupted")

if(NOT EXISTS ${WORK}/run/report.json)
  message(FATAL_ERROR "no report.json after the interrupt:\n${err}")
endif()
file(READ ${WORK}/run/report.json report)
string(JSON ncases LENGTH "${report}" cases)
if(ncases LESS 1)
  message(FATAL_ERROR "report.json lists no case: the running ones must be reported as interrupted")
endif()
math(EXPR last "${ncases} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${report}" cases ${i} name)
  string(JSON status GET "${report}" cases ${i} status)
  string(JSON samples GET "${report}" cases ${i} samples)
  if(NOT status STREQUAL "interrupted")
    message(FATAL_ERROR "case ${name}: status '${status}', expected 'interrupted' (600 s cannot have finished)")
  endif()
  if(samples GREATER_EQUAL 600000)
    message(FATAL_ERROR "case ${name}: ${samples} samples, the whole run: not cut short")
  endif()
  # The CSV holds exactly what ran: header + one line per recorded sample.
  if(NOT EXISTS ${WORK}/run/${name}.csv)
    message(FATAL_ERROR "missing ${name}.csv")
  endif()
  file(STRINGS ${WORK}/run/${name}.csv lines)
  list(LENGTH lines nlines)
  math(EXPR expected "${samples} + 1")
  if(NOT nlines EQUAL expected)
    message(FATAL_ERROR "${name}.csv has ${nlines} lines, report says ${samples} samples")
  endif()
endforeach()
