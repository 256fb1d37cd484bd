# stuck-rear with the single-actuator takeover: while the rear actuator is stuck, the design's
# front-only controller (gains file section single_actuator) drives the front actuator, with the
# stuck force, estimated by the isolation, as a known input. Compare with stuck-rear (the front
# keeps Controller I's part): docs/results.md.
name: stuck-rear-takeover
description: Class C at 20 km/h; rear actuator stuck from 2 s to 8 s; front taken over by the front-only controller
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 17
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events:
    - {t: 2.0, actuator: rear, kind: stuck}
    - {t: 8.0, actuator: rear, kind: clear}
isolation: {stuck_response: takeover}
