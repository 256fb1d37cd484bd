# Class C random road at 72 km/h with the rear wheel seeing the front profile (a+b)/v later
# (0.135 s), as on a real car; the paper's ramp fault on both actuators.
name: rear-delay-random
description: ISO class C at 72 km/h, rear wheel delayed by (a+b)/v; ramp fault 0 -> 4 -> 0 units
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 7
road: {type: random, speed_kmh: 72, iso_class: C, rear: delayed}
fault:
  unit: paper
  events:
    - {t: 1.0, actuator: both, kind: ramp, value: 2}
    - {t: 3.0, actuator: both, kind: ramp, value: -2}
    - {t: 5.0, actuator: both, kind: offset, value: 0}
