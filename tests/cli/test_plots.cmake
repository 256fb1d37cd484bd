# Figures from a run directory (cmake -P): a short bump run through docs/plot_study.py.
# Inputs: SIM (aftc-sim), SRC (source dir), WORK (scratch dir, recreated).
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
# plot_study.py falls back to /usr/bin/python3 by itself when this python3 lacks matplotlib.
python_test_setup("cmake -DSIM=<aftc-sim> -DSRC=<source dir> -DWORK=<scratch dir> -P test_plots.cmake" SIM SRC WORK)

# The paper's bump study (deploy/scenarios/paper-bump.yaml) squeezed into 2 s: the same bump and
# ramp slopes (+5 then -5 units/s), the triangle peaking at 3.5 units at 1.0 s and ending at 1.7 s.
file(WRITE ${WORK}/short-bump.yaml
"name: short-bump
description: paper-bump shortened to 2 s for the plot test
vehicle: ${SRC}/deploy/config/vehicle.yaml
duration_s: 2
rate_hz: 1000
time_mode: sampled
seed: 1
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 0, rear: identical}
fault:
  unit: paper
  events:
    - {t: 0.3, actuator: both, kind: ramp, value: 5}
    - {t: 1.0, actuator: both, kind: ramp, value: -5}
    - {t: 1.7, actuator: both, kind: offset, value: 0}
diagnosis: {signal: f_hat, on_threshold: 0.25, off_threshold: 0.1, confirm_samples: 5, release_s: 0.5, fade_s: 0}
cases:
  - {controller: I, fault: false}
  - {controller: I, fault: true}
  - {controller: II, fault: true}
  - {controller: passive, fault: false}
")
expect_exit(0 ${SIM} --scenario ${WORK}/short-bump.yaml --out ${WORK}/run)
foreach(name I_nofault I_fault II_fault passive_nofault)
  if(NOT EXISTS ${WORK}/run/${name}.csv)
    message(FATAL_ERROR "aftc-sim wrote no ${name}.csv\nstdout: ${last_out}\nstderr: ${last_err}")
  endif()
endforeach()

expect_exit(0 ${PYTHON3} ${SRC}/docs/plot_study.py ${WORK}/run)
foreach(png fault_estimation responses control_forces)
  set(f ${WORK}/run/${png}.png)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "plot_study.py did not write ${f}\nstdout: ${last_out}\nstderr: ${last_err}")
  endif()
  file(SIZE ${f} size)
  if(size LESS_EQUAL 10240)
    message(FATAL_ERROR "${f} is only ${size} bytes (expected > 10 kB)\nstdout: ${last_out}\nstderr: ${last_err}")
  endif()
  string(FIND "${last_out}" "${png}.png" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "plot_study.py did not list ${png}.png on stdout:\n${last_out}")
  endif()
endforeach()

# Not a run directory: exit 2, and the message names report.json.
file(MAKE_DIRECTORY ${WORK}/empty)
expect_exit(2 ${PYTHON3} ${SRC}/docs/plot_study.py ${WORK}/empty)
string(FIND "${last_err}" "report.json" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "error for an empty directory does not name report.json:\n${last_err}")
endif()
file(GLOB stray ${WORK}/empty/*)
if(stray)
  message(FATAL_ERROR "plot_study.py wrote into an empty directory it rejected: ${stray}")
endif()
message(STATUS "plot_study.py checks passed")
