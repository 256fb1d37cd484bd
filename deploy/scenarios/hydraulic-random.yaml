# The paper's random-road study on a vehicle whose actuators lag (vehicle-hydraulic.yaml): the
# observer models the lag, so the healthy vehicle shows no fault and the paper's fault is still
# detected and compensated.
name: hydraulic-random
description: The paper's random-road study (class C, 20 km/h, ramp fault 0 -> 4 -> 0 units) with hydraulic actuators (1/60 s lag) declared in the vehicle file
vehicle: ../config/vehicle-hydraulic.yaml
duration_s: 10
rate_hz: 1000
time_mode: sampled
seed: 1
road:
  type: random
  speed_kmh: 20
  iso_class: C
  cutoff_per_m: 0.011
  rear: identical
fault:
  unit: paper
  events:
    - {t: 1.0, actuator: both, kind: ramp, value: 2}
    - {t: 3.0, actuator: both, kind: ramp, value: -2}
    - {t: 5.0, actuator: both, kind: offset, value: 0}
diagnosis:
  signal: f_hat
  on_threshold: 0.25
  off_threshold: 0.1
  confirm_samples: 5
  release_s: 0.5
  fade_s: 0            # compensation steps in (bumpless fade off)
