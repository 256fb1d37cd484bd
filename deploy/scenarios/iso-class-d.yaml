# A poor road (ISO 8608 class D, Gd(n0) = 1024e-6 m^3) at 72 km/h, rear delayed; the rear
# actuator drifts (ramp 100 N/s from 1 s to 4 s, then holds 300 N).
name: iso-class-d
description: ISO class D at 72 km/h, rear delayed; rear actuator drifting to a 300 N offset
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 13
road: {type: random, speed_kmh: 72, iso_class: D, rear: delayed}
fault:
  unit: newton
  events:
    - {t: 1.0, actuator: rear, kind: ramp, value: 100}
    - {t: 4.0, actuator: rear, kind: ramp, value: 0}
