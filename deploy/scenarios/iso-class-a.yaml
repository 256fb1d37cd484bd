# A smooth road (ISO 8608 class A, Gd(n0) = 16e-6 m^3) at 72 km/h, rear delayed; a step offset
# of 200 N on the front actuator at 2 s, cleared at 7 s.
name: iso-class-a
description: ISO class A at 72 km/h, rear delayed; 200 N front offset from 2 s to 7 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 11
road: {type: random, speed_kmh: 72, iso_class: A, rear: delayed}
fault:
  unit: newton
  events:
    - {t: 2.0, actuator: front, kind: offset, value: 200}
    - {t: 7.0, actuator: front, kind: clear}
