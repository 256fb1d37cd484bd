# An additive ramp on the rear actuator (100 N/s from 1 s, held at 100 N from 2 s), then the
# actuator sticks at 3 s and is freed at 8 s: the isolation goes additive -> stuck -> none.
name: ramp-then-stuck
description: Class C at 20 km/h; rear offset ramp 0 -> 100 N (1-2 s), stuck 3-8 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 31
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events:
    - {t: 1.0, actuator: rear, kind: ramp, value: 100}
    - {t: 2.0, actuator: rear, kind: ramp, value: 0}
    - {t: 3.0, actuator: rear, kind: stuck}
    - {t: 8.0, actuator: rear, kind: clear}
