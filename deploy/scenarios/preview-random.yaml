# Wheelbase preview (beyond the paper): ISO class C at 72 km/h with the rear wheel on the front's
# track, (a + b)/v = 0.135 s later. The comfort controller with and without the preview, and
# Controller II with the preview under the paper's ramp fault on both actuators.
name: preview-random
description: ISO class C at 72 km/h, rear delayed; comfort controller with and without wheelbase preview; ramp fault 0 -> 4 -> 0 units
vehicle: ../config/vehicle-preview.yaml
duration_s: 12
rate_hz: 1000
seed: 7
road: {type: random, speed_kmh: 72, iso_class: C, rear: delayed}
fault:
  unit: paper
  events:
    - {t: 5.0, actuator: both, kind: ramp, value: 2}
    - {t: 7.0, actuator: both, kind: ramp, value: -2}
    - {t: 9.0, actuator: both, kind: offset, value: 0}
preview: {speed_uncertainty: 0.1}   # the believed speed is the road's; the delay is also measured
cases:
  - {name: passive, controller: passive}
  - {name: comfort, controller: I, preview: false}
  - {name: preview, controller: I}
  - {name: II_nofault, controller: II}
  - {name: II_fault, controller: II, fault: true}
