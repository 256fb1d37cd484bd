# The front actuator sticks at 2 s (holds the force it had) on the class C road at 20 km/h and
# is freed at 8 s. Controller II isolates the stuck actuator, stops compensating it (no
# wind-up) and returns bumplessly after the release.
name: stuck-front
description: Class C at 20 km/h; front actuator stuck from 2 s to 8 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 23
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events:
    - {t: 2.0, actuator: front, kind: stuck}
    - {t: 8.0, actuator: front, kind: clear}
